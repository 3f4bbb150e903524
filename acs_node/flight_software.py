"""The flight software's per-step cycle, ROS-free: measurements of one control step in,
actuator command, status and estimate out. Runs unchanged in acs_node and in replay."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acs_node import standin_control as C
from acs_node.mode_manager import Ack, ModeManager
from membrane_sil import astro
from membrane_sil import quaternion as Q
from membrane_sil.commands import (
    MANEUVER,
    NOMINAL,
    SAFE,
    TARGET_ECI,
    TARGET_GROUND_POINT,
    TARGET_LVLH,
    TARGET_ORBIT,
    ModeRequest,
)

FloatArray = NDArray[np.float64]


@dataclass
class SensorFrame:
    """Everything the sensors delivered for one control step (each item stamped)."""

    time_ns: int
    step: int
    gyro: list[tuple[int, FloatArray]] = field(default_factory=list)
    star_tracker: list[tuple[int, FloatArray, bool]] = field(default_factory=list)
    magnetometer: list[tuple[int, FloatArray]] = field(default_factory=list)
    gps: list[tuple[int, FloatArray, FloatArray, bool]] = field(default_factory=list)
    membrane_camera: list[tuple[int, FloatArray, FloatArray, bool]] = field(default_factory=list)
    sun_sensor: list[tuple[int, FloatArray, bool]] = field(default_factory=list)


@dataclass
class ControlOutput:
    step: int
    time_ns: int
    mtq_dipole: FloatArray
    loop_currents: FloatArray
    mode: int
    mode_reason: str
    mode_changes: int
    estimator_valid: bool
    pointing_error_deg: float
    target_spin_axis_eci: FloatArray
    saturation_time_s: float
    fdir_events: int
    last_fdir_event: str
    rejected_commands: int
    attitude_eci: FloatArray
    rate_body: FloatArray
    acks: list[Ack]


class FlightSoftware:
    def __init__(self, params: dict[str, Any], period_s: float) -> None:
        self.p = params
        self.period_s = period_s
        self.modes = ModeManager()
        self.estimator = C.StandinEstimator()
        self.loop_count = int(params["loop_count"])
        self.b_prev: FloatArray | None = None
        self.b_last: FloatArray | None = None
        self.b_prev_t = 0
        self.b_last_t = 0
        self.orbit_r: FloatArray | None = None
        self.orbit_v: FloatArray | None = None
        self.last_gyro_ns: int | None = None
        self.saturation_time_s = 0.0
        self.epoch_jd = astro.parse_epoch(str(params.get("epoch_utc", "2026-03-20T12:00:00")))
        self.now_s = 0.0

    def command(self, req: ModeRequest, now_ns: int) -> list[Ack]:
        """A ground command arrived at sim time `now_ns`; returns its acknowledgement(s)."""
        return self.modes.receive(req, now_ns * 1e-9)

    def _target_eci(self) -> FloatArray | None:
        mode, req = self.modes.mode, self.modes.active
        if mode == SAFE or self.orbit_r is None or self.orbit_v is None:
            return None
        r, v = self.orbit_r, self.orbit_v
        nadir = -r / np.linalg.norm(r)
        if mode == NOMINAL:
            return nadir
        if req is None or req.mode != MANEUVER:
            return None
        d = np.asarray(req.target_direction, dtype=float)
        h = np.cross(r, v)
        normal = h / np.linalg.norm(h)
        if req.target_frame == TARGET_ECI:
            return d
        if req.target_frame == TARGET_ORBIT:  # x to the ascending node, z the orbit normal (thesis §3.1)
            node = np.cross([0.0, 0.0, 1.0], normal)
            n = float(np.linalg.norm(node))
            x = node / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])
            return np.column_stack([x, np.cross(normal, x), normal]) @ d
        if req.target_frame == TARGET_LVLH:  # thesis order: x orbit normal, z nadir, y = z x x
            return np.column_stack([normal, np.cross(nadir, normal), nadir]) @ d
        if req.target_frame == TARGET_GROUND_POINT:  # membrane normal = Sun-target bisector
            jd = self.epoch_jd + self.now_s / 86400.0
            point = astro.ecef_to_eci(
                astro.geodetic_to_ecef(
                    req.target_latitude_deg, req.target_longitude_deg, req.target_altitude_m
                ),
                jd,
            )
            return astro.reflection_normal(astro.sun_direction_eci(jd), r, point)
        return None

    def step(self, frame: SensorFrame) -> ControlOutput:
        now_s = self.now_s = frame.time_ns * 1e-9
        acks = self.modes.due(now_s)
        for t, rate in frame.gyro:
            self.estimator.gyro(t, rate)
            self.last_gyro_ns = t
        for t, q_measured, valid in frame.star_tracker:
            if valid:
                self.estimator.star_tracker(t, q_measured)
        for t, b in frame.magnetometer:
            self.b_prev, self.b_prev_t = self.b_last, self.b_last_t
            self.b_last, self.b_last_t = b, t
        for _t, r, v, fix in frame.gps:
            if fix:
                self.orbit_r, self.orbit_v = r, v

        rate = self.estimator.rate
        fdir = self.p["fdir"]
        if float(np.linalg.norm(rate)) > float(fdir["max_rate_radps"]):
            self.modes.fdir(f"body rate {np.linalg.norm(rate):.3f} rad/s above {fdir['max_rate_radps']}")
        gyro_age = now_s - (self.last_gyro_ns or 0) * 1e-9
        if frame.step > 0 and gyro_age > float(fdir["sensor_timeout_s"]):
            self.modes.fdir(f"gyro silent for {gyro_age:.1f} s")

        target = self._target_eci()
        limit = float(self.p["limits"]["mtq_dipole_am2"])
        dipole: FloatArray = np.zeros(3)
        if self.modes.mode == SAFE:
            if self.b_last is not None and self.b_prev is not None:
                dt = (self.b_last_t - self.b_prev_t) * 1e-9
                dipole = C.bdot(self.b_last, self.b_prev, dt, float(self.p["safe"]["bdot_gain"]))
        elif target is not None and self.estimator.q is not None and self.b_last is not None:
            g = self.p["pointing"]
            dipole = C.spin_axis_pd(
                self.estimator.q, rate, target, self.b_last, float(g["kp"]), float(g["kd"])
            )
        loop_currents = np.zeros(self.loop_count)
        open_loop = self.p.get("open_loop", {})
        if open_loop.get("enabled", False):
            dipole = np.asarray(open_loop["mtq_dipole_am2"], dtype=float)
            loop_currents = np.full(self.loop_count, float(open_loop["loop_current_a"]))
        if not np.all(np.isfinite(dipole)):
            self.modes.fdir("non-finite actuator command")
            dipole = np.zeros(3)
        dipole, saturated = C.saturate(dipole, limit)
        current_limit = float(self.p["limits"]["loop_current_a"])
        if loop_currents.size and np.max(np.abs(loop_currents)) > current_limit:
            loop_currents = np.clip(loop_currents, -current_limit, current_limit)
            saturated = True
        if saturated:
            self.saturation_time_s += self.period_s
        err = -1.0
        q = self.estimator.q
        if target is not None and q is not None:
            axis = Q.rotate(q, [0.0, 0.0, 1.0])
            err = math.degrees(math.acos(max(-1.0, min(1.0, float(axis @ target)))))
        return ControlOutput(
            step=frame.step,
            time_ns=frame.time_ns,
            mtq_dipole=dipole,
            loop_currents=loop_currents,
            mode=self.modes.mode,
            mode_reason=self.modes.reason,
            mode_changes=self.modes.mode_changes,
            estimator_valid=self.estimator.valid,
            pointing_error_deg=err,
            target_spin_axis_eci=target if target is not None else np.zeros(3),
            saturation_time_s=self.saturation_time_s,
            fdir_events=self.modes.fdir_events,
            last_fdir_event=self.modes.last_fdir_event,
            rejected_commands=self.modes.rejected,
            attitude_eci=q if q is not None else np.array([0.0, 0.0, 0.0, 1.0]),
            rate_body=rate,
            acks=acks,
        )
