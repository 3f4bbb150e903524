"""§9.2 Moore–Penrose pseudo-inverse PID on unconstrained modal coordinates (eqs 5-13..5-25).

    F_eu = K_p (z_t − z) + K_d (ż_t − ż) + K_I ∫ (z_t − z) dτ          (5-24)
    [m_b; I] = A_euM⁺ F_eu                                                (5-25)

A_euM (N_z × 4, or N_z × 7 per loop) is built each call from the measured body field with the model's
unit-input modal forces (thesis (5-13), (A-92)–(A-95)). Default gains: Table 5-1 (modes 1–10,
"…" = the mode-5 values).
Anti-windup: the integral is frozen while the allocation saturates.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.allocation import ActuatorLimits, AllocationResult, allocate
from acs_node.control.membrane_model import MembraneModel

FloatArray = NDArray[np.float64]


def table_5_1(n_modes: int = 10) -> tuple[FloatArray, FloatArray, FloatArray]:
    kp = np.full(n_modes, 1.0e-4)
    kd = np.full(n_modes, 1.0e-2)
    ki = np.full(n_modes, 1.0e-7)
    kp[2], kd[2], ki[2] = 5.0e-2, 1.0e-1, 1.0e-5
    kp[3] = kd[3] = ki[3] = 0.0
    return kp, kd, ki


@dataclass
class PidGains:
    kp: FloatArray
    kd: FloatArray
    ki: FloatArray
    integral_limit: float = 1.0e3  # |∫z| clamp per mode

    @classmethod
    def thesis(cls, n_modes: int = 10) -> PidGains:
        return cls(*table_5_1(n_modes))


@dataclass(frozen=True)
class SpinHold:
    """Spin-rate hold on the rigid spin mode (mode 4, which Table 5-1 leaves at zero gain).

    The mode is mass-normalised, z4 = sqrt(I_S) alpha_3, so the demand F4 = -k_s sqrt(I_S) e is the torque
    -k_s I_S e with e = w_z - w_s beyond the tolerance `band_radps` (the SAFE law's spin term). Inside the
    band the spin row is an ordinary row (no demand, weight 1: the thesis's allocation, which lets the
    transverse demand borrow spin); beyond it the row weight ramps to `weight` over 0.2 band, so the
    allocation serves the spin first."""

    gain_per_s: float = 2.0e-3
    weight: float = 10.0
    band_radps: float = 0.0
    mode: int = 3

    def apply(self, force: FloatArray, z_dot: FloatArray, modal_per_radps: float) -> FloatArray:
        """Sets force[mode] in place; returns the allocation row weights."""
        err = float(z_dot[self.mode]) / modal_per_radps
        beyond = max(abs(err) - self.band_radps, 0.0)  # |e| beyond the tolerance band
        force[self.mode] = -self.gain_per_s * np.sign(err) * beyond * modal_per_radps
        ramp = 1.0 if self.band_radps <= 0 else min(beyond / (0.2 * self.band_radps), 1.0)
        w = np.ones(len(force))
        w[self.mode] = 1.0 + (self.weight - 1.0) * ramp
        return w


@dataclass
class PseudoInversePID:
    model: MembraneModel
    gains: PidGains
    current_mode: str = "common"  # "common" | "per_loop"
    spin_hold: SpinHold | None = None  # None: Table 5-1 as published (mode 4 free)
    integral: FloatArray = field(default_factory=lambda: np.zeros(0))
    _t_prev: float | None = None

    def __post_init__(self) -> None:
        self.n_modes = len(self.gains.kp)
        self.mtq_map, self.loop_map = self.model.input_force_maps(self.n_modes)
        self.integral = np.zeros(self.n_modes)
        # z_dot of the held mode per rad/s of spin about body z: 1 / (its theta_3 component) = sqrt(I_S)
        spin_mode = self.spin_hold.mode if self.spin_hold is not None else 3
        self.spin_modal_per_radps = (
            1.0 / float(self.model.Phi[2, spin_mode]) if self.n_modes > spin_mode else 1.0
        )

    def reset(self) -> None:
        self.integral[:] = 0.0
        self._t_prev = None

    def input_matrix(self, b_body: ArrayLike) -> FloatArray:
        b = np.asarray(b_body, dtype=float)
        cols = [self.mtq_map[k] @ b for k in range(3)]
        loops = [self.loop_map[ell] @ b for ell in range(len(self.loop_map))]
        cols += [np.sum(loops, axis=0)] if self.current_mode == "common" else loops
        return np.column_stack(cols)

    def step(
        self,
        z: ArrayLike,
        z_dot: ArrayLike,
        b_body: ArrayLike,
        time_s: float,
        limits: ActuatorLimits,
        offset: ArrayLike | None = None,
        z_target: ArrayLike | None = None,
    ) -> tuple[AllocationResult, FloatArray]:
        """(allocation, requested modal force F_eu)."""
        e = (np.zeros(self.n_modes) if z_target is None else np.asarray(z_target, float)) - np.asarray(
            z, float
        )
        dt = 0.0 if self._t_prev is None else max(0.0, time_s - self._t_prev)
        force = self.gains.kp * e - self.gains.kd * np.asarray(z_dot, float) + self.gains.ki * self.integral
        weights = None
        if self.spin_hold is not None and self.n_modes > self.spin_hold.mode:
            weights = self.spin_hold.apply(force, np.asarray(z_dot, float), self.spin_modal_per_radps)
        A = self.input_matrix(b_body)
        res = allocate(A, force, limits, offset, weights)
        if not res.saturated:
            lim = self.gains.integral_limit
            self.integral = np.clip(self.integral + e * dt, -lim, lim)
        self._t_prev = time_s
        return res, force
