"""The flight software's per-step cycle, ROS-free: measurements of one control step in,
actuator command, status and estimate out. Runs unchanged in acs_node and in `sil replay --acs`.

Per step: feed the step's measurements to the attitude estimator (multiplicative EKF, on-board
field and orbit models: acs_node/estimation, docs/estimator.md) in stamp order, equal stamps in the
estimator ranks of the channel table (membrane_sil/sensor_channels.py); run FDIR; execute
due time-tagged commands; compute the target; run the mode's control law (acs_node/control,
docs/control.md); respect the actuator limits.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acs_node.control.config import DEFAULT_VEHICLE_YAML, control_params
from acs_node.control.controller import Controllers
from acs_node.control.law import ControlInput
from acs_node.estimation.estimator import AttitudeEstimator
from acs_node.estimation.mag_calibration import own_field
from acs_node.fdir import AttitudeCheckInput, Fdir, UnitChecks
from acs_node.mode_manager import Ack, ModeManager
from acs_node.vehicle import load_vehicle, magnetometer_compensation, model_params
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
from membrane_sil.sensor_channels import CHANNELS, ESTIMATOR_CHANNELS
from membrane_sil.vec3 import cross as cross3

FloatArray = NDArray[np.float64]


def _no_samples() -> dict[str, list[tuple[Any, ...]]]:
    return {c.sensor: [] for c in CHANNELS}


@dataclass
class SensorFrame:
    """Everything the sensors delivered for one control step: for each sensor of the channel table
    (membrane_sil/sensor_channels.py), its inputs in arrival order, each `(stamp_ns, *values)` with the
    values of the row's `from_message`."""

    time_ns: int
    step: int
    samples: dict[str, list[tuple[Any, ...]]] = field(default_factory=_no_samples)

    def add(self, sensor: str, t_ns: int, values: tuple[Any, ...]) -> None:
        self.samples[sensor].append((t_ns, *values))

    @property
    def star_tracker_explained(self) -> list[int]:
        """Stamps of star-tracker samples without a solution for a reason the tracker reports as nominal
        (Sun/Earth exclusion, capture rate, re-acquisition): predictable outages, not a lost sensor."""
        return [t for t, _, _, _, explained in self.samples["star_tracker"] if explained]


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
    gyro_bias: FloatArray
    covariance: FloatArray
    nis: float
    acks: list[Ack]
    # estimator events that are not faults (star-tracker re-acquisition after an outage): count, last text
    estimator_reacquisitions: int = 0
    estimator_event: str = ""
    # FDIR level-1 warnings (a unit's data isolated, the mode kept): count, the newest, the active ones
    fdir_warnings: int = 0
    last_fdir_warning: str = ""
    active_faults: list[str] = field(default_factory=list)  # monitor names, faults and warnings


class FlightSoftware:
    def __init__(self, params: dict[str, Any], period_s: float) -> None:
        self.p = params
        self.period_s = period_s
        self.modes = ModeManager()
        epoch_utc = str(params.get("epoch_utc", "2026-03-20T12:00:00"))
        # the flight configuration: what the flight software knows of the vehicle (never the plant's file)
        self.vehicle = load_vehicle(params.get("vehicle_file") or DEFAULT_VEHICLE_YAML)
        alignment_sigma = self.vehicle["star_tracker"]["alignment_sigma_rad"]
        self.estimator = AttitudeEstimator(
            params["estimator"] | {"star_tracker_alignment_sigma_rad": alignment_sigma}, epoch_utc
        )
        control = control_params(params)
        # the linear model from the flight configuration; B0 of the feed-forward from the on-board field model
        onboard = self.estimator.field
        self.controllers = Controllers(
            control,
            model_params(self.vehicle),
            axial_dipole_a_m2=onboard.axial_dipole_a_m2,
            field_eci=None if onboard.aligned_dipole else onboard.field_eci,
        )
        self.compensation = magnetometer_compensation(
            self.vehicle, params.get("magnetometer_compensation", {}).get("enabled", False)
        )
        alignment = self.vehicle["star_tracker"]["alignment_rad"]
        # q_m (x) exp(alignment)^-1: the tracker's attitude through the believed mounting (none when 0)
        self._tracker_correction: FloatArray | None = (
            Q.conjugate(Q.from_rotation_vector(alignment))
            if any(float(a) != 0.0 for a in alignment)
            else None
        )
        self.loop_count = self.controllers.n_loops
        self.fdir = Fdir(params["fdir"])
        self.b_last: FloatArray | None = None
        self.b_raw_last: FloatArray | None = None
        self.b_raw_stamp: int | None = None
        self.camera: tuple[FloatArray, FloatArray] | None = None
        # On-board actuation timing (lockstep.actuation_delay_steps d): the command computed in cycle k
        # acts over [t_k+d, t_k+d+1]. The command in force over the step that just ended is the one
        # issued d cycles before the newest: what the MTQ telemetry shows and the magnetometer sees.
        self.actuation_delay_steps = int(params.get("actuation_delay_steps", 0))
        self._issued: deque[tuple[FloatArray, FloatArray]] = deque(
            [(np.zeros(3), np.zeros(self.loop_count))] * (self.actuation_delay_steps + 1),
            maxlen=self.actuation_delay_steps + 1,
        )
        self.saturation_time_s = 0.0
        self.epoch_jd = astro.parse_epoch(epoch_utc)
        self.now_s = 0.0

    @property
    def mtq_in_force(self) -> FloatArray:
        """MTQ dipole commanded for the step that just ended, A m^2 (body)."""
        return self._issued[0][0]

    @property
    def currents_in_force(self) -> FloatArray:
        """Loop currents commanded for the step that just ended, A."""
        return self._issued[0][1]

    def command(self, req: ModeRequest, now_ns: int) -> list[Ack]:
        """A ground command arrived at sim time `now_ns`; returns its acknowledgement(s)."""
        return self.modes.receive(req, now_ns * 1e-9)

    # -- estimation -----------------------------------------------------------------------------
    def _feed(self, frame: SensorFrame) -> None:
        own = self._own_field()
        # what the flight software does to an input before the estimator's method of the same name sees
        # it; the other sensors' inputs are passed as they are
        prepare: dict[str, Callable[..., tuple[Any, ...]]] = {
            "star_tracker": lambda q, valid, sigma, _explained: (
                self._aligned(q),
                valid,
                sigma,
            ),  # `explained`: FDIR's
            "magnetometer": lambda b: (b - own,),  # without our own MTQ and loop fields
        }
        items: list[tuple[int, int, str, tuple[Any, ...]]] = []
        for channel in ESTIMATOR_CHANNELS:  # in estimator rank order (membrane_sil/sensor_channels.py)
            rank, kind = int(channel.estimator_rank or 0), channel.sensor
            prep = prepare.get(kind)
            for t, *values in frame.samples[kind]:
                items.append((t, rank, kind, prep(*values) if prep else tuple(values)))
        est = self.estimator
        for t, _, kind, args in sorted(items, key=lambda i: (i[0], i[1])):
            getattr(est, kind)(t, *args)
        magnetometer = frame.samples["magnetometer"]
        if magnetometer:
            self.b_last = magnetometer[-1][1] - own
        self.b_raw_last = self.b_last if magnetometer else None  # this step's sample only
        self.b_raw_stamp = int(magnetometer[-1][0]) if magnetometer else None
        for _, indices, displacement, valid in frame.samples["membrane_camera"]:
            if valid:
                self.camera = (np.asarray(indices), np.asarray(displacement))

    def _own_field(self) -> FloatArray:
        """Field of our own MTQ and wire loops at the magnetometer for the command in force."""
        return own_field(self.compensation, self.mtq_in_force, self.currents_in_force)

    def _aligned(self, q: Any) -> Any:
        """A star-tracker quaternion through the believed mounting (vehicle.yaml star_tracker)."""
        if self._tracker_correction is None:
            return q
        return Q.multiply(q, self._tracker_correction)

    def _camera_for_model(self) -> FloatArray | None:
        """The camera's displacements of the particles the modal estimate uses (None if not all seen)."""
        if self.camera is None:
            return None
        indices, displacement = self.camera
        where = {int(i): k for k, i in enumerate(indices)}
        wanted = self.controllers.camera_indices
        if not all(int(i) in where for i in wanted):
            return None
        return displacement[[where[int(i)] for i in wanted]]

    def _attitude_check_input(self, q: FloatArray | None, r: FloatArray | None) -> AttitudeCheckInput:
        """The magnetometer (own fields removed) and the on-board field at the estimated position seen
        through the estimate: an attitude measurement the star tracker does not enter."""
        ref = self.estimator.last_field_reference  # the estimator's own evaluation at this sample
        if q is None or r is None or self.b_raw_last is None or ref is None or ref[0] != self.b_raw_stamp:
            return AttitudeCheckInput(None, None)
        predicted = Q.rotate(Q.conjugate(q), ref[1])
        return AttitudeCheckInput(self.b_raw_last, np.asarray(predicted, dtype=float))

    # -- targets --------------------------------------------------------------------------------
    def _target_eci(self, r: FloatArray | None, v: FloatArray | None) -> FloatArray | None:
        mode, req = self.modes.mode, self.modes.active
        if mode == SAFE or r is None or v is None:
            return None
        nadir = -r / np.linalg.norm(r)
        if mode == NOMINAL:
            return nadir
        if req is None or req.mode != MANEUVER:
            return None
        d = np.asarray(req.target_direction, dtype=float)
        h = cross3(r, v)
        normal = h / np.linalg.norm(h)
        if req.target_frame == TARGET_ECI:
            return d
        if req.target_frame == TARGET_ORBIT:  # x to the ascending node, z the orbit normal (thesis §3.1)
            node = cross3([0.0, 0.0, 1.0], normal)
            n = float(np.linalg.norm(node))
            x = node / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])
            return np.column_stack([x, cross3(normal, x), normal]) @ d
        if req.target_frame == TARGET_LVLH:  # thesis order: x orbit normal, z nadir, y = z x x
            return np.column_stack([normal, cross3(nadir, normal), nadir]) @ d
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

    # -- one step -------------------------------------------------------------------------------
    def step(self, frame: SensorFrame) -> ControlOutput:
        now_s = self.now_s = frame.time_ns * 1e-9
        acks = self.modes.due(now_s)
        est = self.estimator
        gps_rejected, mag_rejected = est.orbit.rejections, est.magnetometer_rejections
        self._feed(frame)
        valid = bool(est.valid)
        q = est.attitude_eci if valid else None
        gyro = frame.samples["gyro"]
        rate = est.rate_body if valid else (gyro[-1][1] if gyro else np.zeros(3))
        orbit = est.orbit_position_velocity(frame.time_ns)
        r, v = orbit if orbit is not None else (None, None)
        stars = frame.samples["star_tracker"]
        for event in self.fdir.check(
            frame.time_ns,
            rate,
            [(t, w) for t, w in gyro],
            [t for t, _, ok, _, _ in stars if ok] + frame.star_tracker_explained,
            [t for t, _, ok, _, _ in stars if ok],
            [m for _, m in frame.samples["mtq_telemetry"]],
            self.mtq_in_force,
            estimator_diverged=bool(est.diverged),
            attitude=self._attitude_check_input(q, r),
            units=UnitChecks(
                gps_fix_age_s=None
                if est.orbit.last_fix_ns is None
                else 1e-9 * (frame.time_ns - est.orbit.last_fix_ns),
                gps_rejection=est.orbit.last_rejection if est.orbit.rejections > gps_rejected else "",
                magnetometer_rejection=est.magnetometer_rejection
                if est.magnetometer_rejections > mag_rejected
                else "",
            ),
            loop_telemetry=[i for _, i in frame.samples["loop_telemetry"]],
            loop_command_in_force=self.currents_in_force,
        ):
            acks += self.modes.fdir(event, now_s)
        acks += self.modes.hold(self.fdir.active, now_s)

        target = self._target_eci(r, v)
        dipole: FloatArray = np.zeros(3)
        currents: FloatArray = np.zeros(self.loop_count)
        saturated = False
        open_loop = self.p.get("open_loop", {})
        b = self.b_last
        if open_loop.get("enabled", False):
            dipole = np.asarray(open_loop["mtq_dipole_am2"], dtype=float)
            currents = np.full(self.loop_count, float(open_loop["loop_current_a"]))
        elif self.modes.mode == SAFE or q is None or b is None or r is None or v is None:
            if b is not None:  # SAFE damps with rate and field only: attitude and orbit may be unknown
                unknown = np.zeros(3)
                cmd = self.controllers.command(
                    SAFE,
                    ControlInput(
                        attitude_body_to_eci=q if q is not None else np.array([0.0, 0.0, 0.0, 1.0]),
                        rate_body_radps=rate,
                        field_body_t=b,
                        position_eci_m=r if r is not None else unknown,
                        velocity_eci_mps=v if v is not None else unknown,
                        time_s=now_s,
                    ),
                )
                dipole, currents, saturated = cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated
        else:
            modal = self.controllers.estimate(q, rate, r, v, self._camera_for_model(), now_s, target)
            cmd = self.controllers.command(
                self.modes.mode,
                ControlInput(
                    attitude_body_to_eci=q,
                    rate_body_radps=rate,
                    field_body_t=b,
                    position_eci_m=r,
                    velocity_eci_mps=v,
                    time_s=now_s,
                    modal_estimate=modal,
                    target_spin_axis_eci=target,
                ),
            )
            dipole, currents, saturated = cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated
        dipole = np.asarray(dipole, dtype=float)
        currents = np.asarray(currents, dtype=float)
        if not (np.all(np.isfinite(dipole)) and np.all(np.isfinite(currents))):
            acks += self.modes.fdir("non-finite actuator command", now_s)
            dipole, currents = np.zeros(3), np.zeros(self.loop_count)
        dipole, currents, clipped = self._limit(dipole, currents)
        if saturated or clipped:
            self.saturation_time_s += self.period_s
        self._issued.append((dipole, currents))
        err = -1.0
        if target is not None and q is not None:
            axis = Q.rotate(q, [0.0, 0.0, 1.0])
            err = math.degrees(math.acos(max(-1.0, min(1.0, float(axis @ target)))))
        nis = est.last_nis.get("star_tracker", -1.0)
        return ControlOutput(
            step=frame.step,
            time_ns=frame.time_ns,
            mtq_dipole=dipole,
            loop_currents=currents,
            mode=self.modes.mode,
            mode_reason=self.modes.reason,
            mode_changes=self.modes.mode_changes,
            estimator_valid=valid,
            pointing_error_deg=err,
            target_spin_axis_eci=target if target is not None else np.zeros(3),
            saturation_time_s=self.saturation_time_s,
            fdir_events=self.modes.fdir_events,
            last_fdir_event=self.modes.last_fdir_event,
            rejected_commands=self.modes.rejected,
            attitude_eci=q if q is not None else np.array([0.0, 0.0, 0.0, 1.0]),
            rate_body=np.asarray(rate, dtype=float),
            gyro_bias=np.asarray(est.gyro_bias, dtype=float),
            covariance=np.asarray(est.covariance, dtype=float),
            nis=float(nis),
            acks=acks,
            estimator_reacquisitions=int(est.reacquisitions),
            estimator_event=est.last_event,
            fdir_warnings=self.fdir.warning_count,
            last_fdir_warning=self.fdir.last_warning,
            active_faults=sorted(self.fdir.active) + sorted(self.fdir.active_warnings),
        )

    def _limit(self, dipole: FloatArray, currents: FloatArray) -> tuple[FloatArray, FloatArray, bool]:
        """Last line of defence: never command beyond the limits, whatever a law asked for."""
        m_max = float(self.p["limits"]["mtq_dipole_am2"])
        i_max = float(self.p["limits"]["loop_current_a"])
        clipped = bool(
            np.any(np.abs(dipole) > m_max * (1 + 1e-12)) or np.any(np.abs(currents) > i_max * (1 + 1e-12))
        )
        peak = float(np.max(np.abs(dipole))) if dipole.size else 0.0
        if peak > m_max:
            dipole = dipole * (m_max / peak)  # keep the torque direction
        return dipole, np.clip(currents, -i_max, i_max), clipped
