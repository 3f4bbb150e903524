"""§9.1 Earth-pointing feed-forward (thesis eqs 5-1..5-12) with a residual-error feedback.

Constant inputs that cancel the torque of the inertial forces of a nadir-locked spinner (5-2), (5-3)
with the MTQ z dipole and the loop current (5-4), (5-5), matched on the cos i_o terms (5-7), (5-8):

    m_bz = 4π n_o ω_s r³ (I_S − 2 Σ m x²) / (μ0 |m_E| cos i_o) = n_o ω_s (I_S − 2 Σ m x²) / (B0 cos i_o) (5-9)
    I    = 8π n_o ω_s r³ Σ m x² / (μ0 A_w |m_E| cos i_o)     = 2 n_o ω_s Σ m x² / (B0 A_w cos i_o)  (5-10)

m_bx = m_by = 0. n_o, i_o and r come from orbit knowledge (position/velocity), B0 = μ0 |m_E| / (4π r³)
from the dipole model. The sign follows the field model's dipole sign (thesis: m_E along +z_in).
The feedback term (the pseudo-inverse PID toward nadir) is added by the façade (`controller.py`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from acs_node.control.frames import orbit_elements
from acs_node.control.membrane_model import MembraneModel


@dataclass(frozen=True)
class FeedForward:
    mtq_z_am2: float
    current_a: float  # common loop current
    n_o: float
    inclination_rad: float
    b0_t: float


class EarthPointingFeedForward:
    def __init__(self, model: MembraneModel, max_cos_floor: float = 0.05) -> None:
        f = model.params["field"]
        self.mu0 = float(f["vacuum_permeability"])
        self.m_e = float(f["dipole_moment_a_m2"])
        self.sign = 1.0 if f.get("dipole_sign", "thesis") == "thesis" else -1.0
        self.spin = model.spin_rate
        self.i_s = model.inertia_spin
        self.smx2 = model.sum_m_x2
        self.a_w = model.total_loop_area_m2
        self.cos_floor = max_cos_floor  # |cos i| floor: the law diverges near polar orbits

    def b0(self, r_norm_m: float) -> float:
        return self.mu0 * self.m_e / (4.0 * np.pi * r_norm_m**3)

    def compute(self, r_eci: ArrayLike, v_eci: ArrayLike) -> FeedForward:
        n_o, inc, _ = orbit_elements(r_eci, v_eci)
        b0 = self.b0(float(np.linalg.norm(np.asarray(r_eci, dtype=float))))
        c = float(np.cos(inc))
        c = np.copysign(max(abs(c), self.cos_floor), c)
        m_bz = self.sign * n_o * self.spin * (self.i_s - 2.0 * self.smx2) / (b0 * c)
        cur = self.sign * 2.0 * n_o * self.spin * self.smx2 / (b0 * self.a_w * c)
        return FeedForward(float(m_bz), float(cur), float(n_o), inc, b0)
