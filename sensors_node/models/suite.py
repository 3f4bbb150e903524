"""The sensor suite: every model, its sample schedule, the latency queue and the fault timeline.

    suite = SensorSuite(params, seed)        # params: the sensors_node ros__parameters dict
    published = suite.sample(truth)          # Measurements *released* at truth.time_ns
    suite.set_fault("star_tracker", "off");  suite.clear_fault("star_tracker")

Each sensor draws from its own generator np.random.default_rng([seed, index]) (index = position in
`SENSORS`), so the same seed gives bit-identical samples and one sensor's draws never shift another's.
A sensor is sampled at the first truth step at or after each multiple of its period (rates above the
truth rate give one sample per step). Its measurement is queued and released `latency_s` later
(`latency.LatencyQueue`).

Fault timeline (parameter `faults`, a list of mappings):

    faults: [{t: 100.0, sensor: star_tracker, fault: off, duration_s: 600.0},
             {t: 50.0, sensor: gyro, fault: bias_step, value: [1.0e-4, 0.0, 0.0]},
             {t: 70.0, sensor: magnetometer, fault: noise_scale, factor: 10.0, duration_s: 30.0},
             {t: 80.0, sensor: gps, fault: spike, value: [500.0, 0.0, 0.0]}]

t: sim time (s) the fault starts (applied at the first step with time >= t); duration_s (optional):
cleared at t + duration_s, if it is still the active fault of that sensor (a later fault replaces an
earlier one on the same sensor). Other keys are the fault's parameters (see `errors.Fault`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from membrane_sil.params import decode_ros_value, is_number
from sensors_node.models.base import SensorModel
from sensors_node.models.errors import Fault
from sensors_node.models.gps import GpsModel
from sensors_node.models.gyro import GyroModel
from sensors_node.models.latency import LatencyQueue
from sensors_node.models.loop_telemetry import LoopTelemetryModel
from sensors_node.models.magnetometer import MagnetometerModel
from sensors_node.models.membrane_camera import MembraneCameraModel
from sensors_node.models.mtq_telemetry import MtqTelemetryModel
from sensors_node.models.star_tracker import StarTrackerModel
from sensors_node.models.sun_sensor import SunSensorModel
from sensors_node.types import Measurement, TruthSample

# Order fixes each sensor's generator index (the first five as in the stand-in).
SENSORS = (
    "gyro",
    "star_tracker",
    "magnetometer",
    "gps",
    "membrane_camera",
    "sun_sensor",
    "mtq_telemetry",
    "loop_telemetry",
)
MODEL_CLASSES: dict[str, type[SensorModel]] = {
    "gyro": GyroModel,
    "star_tracker": StarTrackerModel,
    "magnetometer": MagnetometerModel,
    "gps": GpsModel,
    "membrane_camera": MembraneCameraModel,
    "sun_sensor": SunSensorModel,
    "mtq_telemetry": MtqTelemetryModel,
    "loop_telemetry": LoopTelemetryModel,
}
_TIMELINE_KEYS = ("t", "sensor", "fault", "duration_s")


@dataclass(frozen=True)
class TimelineEntry:
    index: int
    start_ns: int
    end_ns: int | None
    sensor: str
    fault: Fault


def parse_faults(faults: Any) -> list[TimelineEntry]:
    """Validate the `faults` parameter (a list of mappings, or its 'yaml:' encoding)."""
    faults = decode_ros_value(faults)
    if faults is None:
        return []
    if not isinstance(faults, list):
        raise ValueError(f"sensors_node parameter 'faults' must be a list, got {type(faults).__name__}")
    out = []
    for k, e in enumerate(faults):
        if not isinstance(e, dict):
            raise ValueError(f"faults[{k}] must be a mapping")
        for key in ("t", "sensor", "fault"):
            if key not in e:
                raise ValueError(f"faults[{k}] needs '{key}'")
        if e["sensor"] not in SENSORS:
            raise ValueError(f"faults[{k}].sensor '{e['sensor']}' is not one of {', '.join(SENSORS)}")
        if not is_number(e["t"]) or e["t"] < 0:
            raise ValueError(f"faults[{k}].t must be a time >= 0 s, got {e['t']!r}")
        t0 = float(e["t"])
        dur = e.get("duration_s")
        if dur is not None and (not is_number(dur) or dur <= 0.0):
            raise ValueError(f"faults[{k}].duration_s must be > 0, got {dur!r}")
        params = {p: v for p, v in e.items() if p not in _TIMELINE_KEYS}
        if "axis" in params and not MODEL_CLASSES[str(e["sensor"])].vector_key:
            raise ValueError(f"faults[{k}].axis: sensor '{e['sensor']}' has no axes")
        kind = "off" if e["fault"] is False else str(e["fault"])  # YAML 1.1 reads a bare `off` as false
        try:
            fault = Fault(kind, params, tag=("timeline", k))
        except ValueError as err:
            raise ValueError(f"faults[{k}]: {err}") from err
        end = None if dur is None else round(1e9 * (t0 + float(dur)))
        out.append(TimelineEntry(k, round(1e9 * t0), end, str(e["sensor"]), fault))
    return out


class SensorSuite:
    """All sensor models of the spacecraft (ROS-free)."""

    def __init__(self, params: dict[str, Any], seed: int) -> None:
        self.params = params
        self.seed = int(seed)
        self.models: dict[str, SensorModel] = {}
        for i, name in enumerate(SENSORS):
            if name not in params:
                raise ValueError(f"sensors_node parameters have no '{name}' block")
            self.models[name] = MODEL_CLASSES[name](params[name], np.random.default_rng([self.seed, i]))
        self.timeline = parse_faults(params.get("faults", []))
        self._started: set[int] = set()
        self._ended: set[int] = set()
        self.queue = LatencyQueue()

    # ---- faults -----------------------------------------------------------------------------------
    def set_fault(self, sensor: str, kind: str, **params: Any) -> None:
        """Switch a fault on now: off | stuck | bias_step (value=[...]) | spike (value=[...]) |
        noise_scale (factor=k). Replaces the sensor's current fault."""
        self._model(sensor).fault = Fault(kind, dict(params), tag=("manual",))

    def clear_fault(self, sensor: str) -> None:
        self._model(sensor).fault = None

    def active_fault(self, sensor: str) -> Fault | None:
        return self._model(sensor).fault

    def _model(self, sensor: str) -> SensorModel:
        if sensor not in self.models:
            raise ValueError(f"unknown sensor '{sensor}', expected one of {', '.join(SENSORS)}")
        return self.models[sensor]

    def _apply_timeline(self, t_ns: int) -> None:
        for e in self.timeline:  # ends first, so a fault ending when another starts does not remove it
            if e.index in self._started and e.index not in self._ended and e.end_ns is not None:
                if t_ns >= e.end_ns:
                    self._ended.add(e.index)
                    if self.models[e.sensor].fault is e.fault:
                        self.models[e.sensor].fault = None
        for e in self.timeline:
            if e.index not in self._started and t_ns >= e.start_ns:
                self._started.add(e.index)
                if e.end_ns is None or t_ns < e.end_ns:
                    self.models[e.sensor].fault = e.fault
                else:
                    self._ended.add(e.index)

    # ---- sampling ---------------------------------------------------------------------------------
    def sample(self, truth: TruthSample) -> list[Measurement]:
        """Sample every sensor due at truth.time_ns; return the measurements released at this step."""
        t = truth.time_ns
        self._apply_timeline(t)
        for model in self.models.values():
            if model.due(t):
                m = model.sample(truth)
                if m is not None:
                    self.queue.push(m, model.latency_ns)
        return self.queue.pop_due(t)
