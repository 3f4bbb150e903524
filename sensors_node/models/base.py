"""Common sensor machinery: parameters, sample schedule, the per-sensor generator, faults on the output.

A model implements `measure(truth, dt_s)` (the fault-free error chain, honouring `noise_factor`) and, if
its output has a validity flag, `invalid(value)` (what it publishes when off) and `offset(value, params)`
(what `bias_step` / `spike` add). `SensorModel.sample` runs the chain at every sample, even while a fault
hides the result, so the generator stream, the bias walks and therefore every sample after a fault clears
are the same as in a run without the fault.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from sensors_node.models.errors import Fault, LinearErrors
from sensors_node.types import Measurement, TruthSample

FloatArray = NDArray[np.float64]


class SensorModel:
    name = "sensor"
    has_validity = False  # True: 'off' publishes valid=False instead of nothing
    vector_key = ""  # the value's main 3-vector (what a one-axis `stuck` fault holds); "" if none

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        self.p = params
        self.rng = rng
        self.rate_hz = self.num("rate_hz")
        if self.rate_hz <= 0.0:
            raise ValueError(f"{self.name}.rate_hz must be > 0")
        self.period_ns = round(1e9 / self.rate_hz)
        self.latency_ns = round(1e9 * self.num("latency_s"))
        if self.latency_ns < 0:
            raise ValueError(f"{self.name}.latency_s must be >= 0")
        self.next_ns: int | None = None
        self.last_sample_ns: int | None = None
        self.fault: Fault | None = None
        self.last_value: dict[str, Any] | None = None
        self.is_off = False

    # ---- parameters -------------------------------------------------------------------------------
    def req(self, key: str) -> Any:
        if key not in self.p:
            raise ValueError(f"sensors_node parameter '{self.name}.{key}' is missing")
        return self.p[key]

    def num(self, key: str) -> float:
        v = self.req(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"'{self.name}.{key}' must be a number, got {v!r}")
        return float(v)

    def vec(self, key: str, n: int = 3) -> FloatArray:
        v = np.asarray(self.req(key), dtype=float)
        if v.shape != (n,) or not np.all(np.isfinite(v)):
            raise ValueError(f"'{self.name}.{key}' must be {n} finite numbers, got {self.p[key]!r}")
        return v

    def linear_errors(self) -> LinearErrors:
        return LinearErrors(self.vec("scale_factor_ppm"), self.vec("misalignment_rad"))

    # ---- schedule ---------------------------------------------------------------------------------
    def due(self, t_ns: int) -> bool:
        """True at the first truth step at or after each multiple of the period (from the first step)."""
        if self.next_ns is None:
            self.next_ns = t_ns
        if t_ns < self.next_ns:
            return False
        while self.next_ns <= t_ns:
            self.next_ns += self.period_ns
        return True

    @property
    def noise_factor(self) -> float:
        return 1.0 if self.fault is None else self.fault.noise_factor

    # ---- to implement -----------------------------------------------------------------------------
    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        raise NotImplementedError

    def invalid(self, value: dict[str, Any]) -> dict[str, Any] | None:
        """What the sensor publishes while 'off' (None: nothing)."""
        return None

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        raise NotImplementedError

    # ---- one sample -------------------------------------------------------------------------------
    def sample(self, truth: TruthSample) -> Measurement | None:
        t = truth.time_ns
        if self.last_sample_ns is not None and t <= self.last_sample_ns:
            raise ValueError(
                f"{self.name}: sample time {t} ns is not after the previous {self.last_sample_ns} ns"
            )
        dt = self.period_ns * 1e-9 if self.last_sample_ns is None else (t - self.last_sample_ns) * 1e-9
        self.last_sample_ns = t
        f = self.fault
        self.is_off = f is not None and f.kind == "off"  # models that must re-acquire look at this
        measured = self.measure(truth, dt)
        value: dict[str, Any] | None = measured
        if f is not None:
            if f.kind == "off":
                value = self.invalid(measured)
            elif f.kind == "stuck":
                if self.last_value is not None and "axis" in f.params and self.vector_key:
                    k = "xyz".index(f.params["axis"])  # one component of the main vector held
                    value = _copy(measured)
                    value[self.vector_key][k] = self.last_value[self.vector_key][k]
                elif self.last_value is not None:
                    value = _copy(self.last_value)
            elif f.kind == "bias_step":
                value = self.offset(measured, f.params)
            elif f.kind == "spike":
                value = self.offset(measured, f.params)
                self.fault = None  # one sample only
        if value is None:
            return None
        self.last_value = _copy(value)
        return Measurement(self.name, t, value)


def _copy(value: dict[str, Any]) -> dict[str, Any]:
    return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in value.items()}
