"""SAFE mode: MTQ nutation (transverse-rate) damping and spin-rate hold, loop currents off.

Rate law (default; nutation and spin-rate control as in JAXA-SP-05-025 §4.2, realised with the
standard cross-product law): desired torque
    τ = −k_n I_T [ω_x, ω_y, 0] − k_s I_S (ω_z − ω_s) ẑ
realised by the MTQ as m = B × τ / |B|² (τ ⊥ B part only), then limited (uniform scaling).
"bdot" law: m = −k_b (Ḃ_b + ω_s ẑ × B_b), the B-dot with the nominal-spin part removed, so it damps the
transverse rate and keeps the spin (a plain B-dot would despin a spinner).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.allocation import ActuatorLimits
from membrane_sil.vec3 import cross as cross3

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SafeGains:
    law: str = "rate"  # "rate" | "bdot"
    nutation_gain_per_s: float = 0.05  # k_n
    spin_gain_per_s: float = 2.0e-3  # k_s
    bdot_gain: float = 2.0e8  # A m² per (T/s), "bdot" law


class SafeController:
    def __init__(self, inertia_t: float, inertia_s: float, spin_rate: float, gains: SafeGains) -> None:
        self.i_t, self.i_s, self.spin, self.g = inertia_t, inertia_s, spin_rate, gains
        self._b_prev: FloatArray | None = None
        self._t_prev = 0.0

    def reset(self) -> None:
        self._b_prev = None

    def command(
        self, rate_body: ArrayLike, b_body: ArrayLike, time_s: float, limits: ActuatorLimits
    ) -> tuple[FloatArray, bool, dict[str, float]]:
        w = np.asarray(rate_body, dtype=float)
        b = np.asarray(b_body, dtype=float)
        b2 = float(b @ b)
        if self.g.law == "bdot":
            m = np.zeros(3)
            if self._b_prev is not None and time_s > self._t_prev:
                bdot = (b - self._b_prev) / (time_s - self._t_prev)
                m = -self.g.bdot_gain * (bdot + self.spin * cross3([0.0, 0.0, 1.0], b))
            self._b_prev, self._t_prev = b.copy(), time_s
        else:
            tau = -self.g.nutation_gain_per_s * self.i_t * np.array([w[0], w[1], 0.0])
            tau[2] = -self.g.spin_gain_per_s * self.i_s * (w[2] - self.spin)
            m = cross3(b, tau) / b2 if b2 > 0 else np.zeros(3)
        sat = False
        if limits.mtq_dipole_am2 is not None:
            peak = float(np.max(np.abs(m)))
            if peak > limits.mtq_dipole_am2:
                m *= limits.mtq_dipole_am2 / peak
                sat = True
        return m, sat, {"transverse_rate_radps": float(np.hypot(w[0], w[1]))}
