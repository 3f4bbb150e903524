"""The three mode laws behind the `ControlLaw` interface (law.py), on top of the thesis laws.

* `SafeLaw` (SAFE): nutation damping + spin hold with the MTQ, loops off (safe.py);
* `SpinAxisManeuverLaw` (MANEUVER): §9.2 pseudo-inverse PID toward a fixed spin-axis target
  (pseudo_inverse_pid.py; target None = the orbit normal);
* `EarthPointingLaw` (NOMINAL): §9.1 feed-forward (5-9)/(5-10) (feedforward.py) + the pseudo-inverse PID
  on the residual to nadir.

The MANEUVER and NOMINAL laws use `inp.modal_estimate` when given, else estimate from the attitude only.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.allocation import ActuatorLimits, clip_to_limits, split_command
from acs_node.control.feedforward import EarthPointingFeedForward
from acs_node.control.frames import orbit_elements
from acs_node.control.law import ControlCommand, ControlInput
from acs_node.control.modal_estimate import ModalEstimate, ModalEstimator
from acs_node.control.pseudo_inverse_pid import PseudoInversePID
from acs_node.control.safe import SafeController

FloatArray = NDArray[np.float64]


def nadir(r_eci: ArrayLike) -> FloatArray:
    r = np.asarray(r_eci, dtype=float)
    return -r / np.linalg.norm(r)


def estimate_toward(
    estimator: ModalEstimator,
    q_body_eci: ArrayLike,
    rate_body: ArrayLike,
    r_eci: ArrayLike,
    v_eci: ArrayLike,
    camera_displacement_body: ArrayLike | None,
    time_s: float,
    target_eci: ArrayLike | None = None,
) -> ModalEstimate:
    """Modal estimate relative to `target_eci` (None: nadir, rotating at the orbit rate)."""
    if target_eci is None:
        n_o, _, h = orbit_elements(r_eci, v_eci)
        return estimator.estimate(
            q_body_eci, rate_body, nadir(r_eci), camera_displacement_body, time_s, n_o * h
        )
    return estimator.estimate(q_body_eci, rate_body, target_eci, camera_displacement_body, time_s)


def _command(u: FloatArray, saturated: bool, n_loops: int, diagnostics: dict[str, Any]) -> ControlCommand:
    m, cur = split_command(u, n_loops)
    return ControlCommand(m, cur, saturated, diagnostics)


@dataclass
class SafeLaw:
    controller: SafeController
    limits: ActuatorLimits
    n_loops: int

    def command(self, inp: ControlInput) -> ControlCommand:
        m, sat, diag = self.controller.command(inp.rate_body_radps, inp.field_body_t, inp.time_s, self.limits)
        return ControlCommand(m, np.zeros(self.n_loops), sat, {"mode": "safe", **diag})

    def reset(self) -> None:
        self.controller.reset()


@dataclass
class SpinAxisManeuverLaw:
    """§9.2 pseudo-inverse PID toward a fixed spin-axis target (eci; None = orbit normal)."""

    pid: PseudoInversePID
    estimator: ModalEstimator
    limits: ActuatorLimits
    n_loops: int

    def command(self, inp: ControlInput) -> ControlCommand:
        target_eci = inp.target_spin_axis_eci
        if target_eci is None:
            target_eci = orbit_elements(inp.position_eci_m, inp.velocity_eci_mps)[2]
        est = inp.modal_estimate or estimate_toward(
            self.estimator,
            inp.attitude_body_to_eci,
            inp.rate_body_radps,
            inp.position_eci_m,
            inp.velocity_eci_mps,
            None,
            inp.time_s,
            target_eci,
        )
        res, force = self.pid.step(est.z, est.z_dot, inp.field_body_t, inp.time_s, self.limits)
        return _command(
            res.u,
            res.saturated,
            self.n_loops,
            {
                "mode": "maneuver",
                "error_deg": float(np.degrees(est.tilt_rad)),
                "modal_force": force,
                "residual": res.residual,
                "z": est.z,
            },
        )

    def reset(self) -> None:
        self.pid.reset()


@dataclass
class EarthPointingLaw:
    """§9.1 Earth pointing: feed-forward (5-9)/(5-10) + pseudo-inverse PID on the residual to nadir.

    The target is always nadir (`inp.target_spin_axis_eci` is not used)."""

    pid: PseudoInversePID
    feedforward: EarthPointingFeedForward
    estimator: ModalEstimator
    limits: ActuatorLimits
    n_loops: int
    use_feedforward: bool = True
    use_feedback: bool = True

    def command(self, inp: ControlInput) -> ControlCommand:
        n_in = 4 if self.pid.current_mode == "common" else 3 + self.n_loops
        off = np.zeros(n_in)
        ff = self.feedforward.compute(inp.position_eci_m, inp.velocity_eci_mps, inp.time_s)
        if self.use_feedforward:
            off[2], off[3:] = ff.mtq_z_am2, ff.current_a
        est = inp.modal_estimate or estimate_toward(
            self.estimator,
            inp.attitude_body_to_eci,
            inp.rate_body_radps,
            inp.position_eci_m,
            inp.velocity_eci_mps,
            None,
            inp.time_s,
            None,
        )
        diag: dict[str, Any] = {
            "mode": "nominal",
            "error_deg": float(np.degrees(est.tilt_rad)),
            "ff_mtq_z_am2": ff.mtq_z_am2,
            "ff_current_a": ff.current_a,
            "ff_loop_share": self.feedforward.loop_share,
        }
        if self.use_feedback:
            res, _ = self.pid.step(est.z, est.z_dot, inp.field_body_t, inp.time_s, self.limits, offset=off)
            u, sat = res.u, res.saturated
        else:
            u, sat = clip_to_limits(off, self.limits)
        return _command(u, sat, self.n_loops, diag)

    def reset(self) -> None:
        self.pid.reset()
