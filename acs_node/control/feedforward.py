"""§9.1 Earth-pointing feed-forward (thesis eqs 5-1..5-12), with a vibration-free torque split.

Constant inputs that cancel the torque of the inertial forces of a nadir-locked spinner (5-2), (5-3)
with the MTQ z dipole and the loop current (5-4), (5-5), matched on the cos i_o terms (5-7), (5-8):

    m_bz = n_o ω_s (I_S − κ 2 Σ m x²) / (B0 cos i_o)          (5-9)  for κ = 1
    I    = κ 2 n_o ω_s Σ m x² / (B0 A_w cos i_o)              (5-10) for κ = 1

m_bx = m_by = 0. n_o, i_o and r come from orbit knowledge (position/velocity), B0 = μ0 |m_E| / (4π r³)
from the on-board field model's axial dipole m_z (estimation/field_model.py: the dipole itself, or
IGRF's g10 term), and so does the sign (thesis: m_E along +z_in, m_z > 0).

κ (`loop_share`) is the fraction of the membrane's torque share 2 Σ m x² that the loops carry; the
MTQ carries the rest through the hub, so the total torque n_o ω_s I_S is the same for every κ. The
thesis's κ = 1 loads the membrane at the loop perimeter (the outer edge; the inner cross cancels for a
common current) while its inertial load is spread over the mass ∝ r: that mismatch, fixed in the
orbit frame and so rotating at ω_s in the body frame, just below the ua modes at 0.110 / 0.117 rad/s,
bends the membrane (0.22 m forced corner amplitude). Hub torque (κ < 1) bends it the other way.
`vibration_free_loop_share` picks κ from the FSW's own linear model: the κ that minimises the forced
out-of-plane response of the camera nodes (docs/control.md, NOMINAL).
The feedback term (the pseudo-inverse PID toward nadir) is added by the façade (`controller.py`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.frames import orbit_elements
from acs_node.control.membrane_model import MembraneModel

FloatArray = NDArray[np.float64]
FieldAt = Callable[[FloatArray, float], FloatArray]  # B (T, eci) at (r m eci, on-board time s)
MU0 = 4.0e-7 * math.pi  # H/m
THESIS_AXIAL_DIPOLE_A_M2 = 7.72e22  # m_z of the thesis's dipole, +|m_E| z_in (Table 4-1, (3-28))


@dataclass(frozen=True)
class FeedForward:
    mtq_z_am2: float
    current_a: float  # common loop current
    n_o: float
    inclination_rad: float
    b0_t: float


@dataclass(frozen=True)
class SplitAnalysis:
    """Forced (orbit-frame-fixed) response of the linear model to the Earth-pointing loads."""

    loop_share: float  # κ minimising the response of the chosen nodes
    amplitude_thesis_m: float  # max out-of-plane amplitude of those nodes at κ = 1, per (n_o ω_s) = 1e-4
    amplitude_split_m: float  # ... at the chosen κ


def vibration_free_loop_share(
    model: MembraneModel, node_indices: ArrayLike, n_o: float = 1.0e-3
) -> SplitAnalysis:
    """κ of the vibration-free split, from the linear model (no truth, computed once at start-up).

    In the spinning body frame the orbit normal ν/|ν| = h rotates at −ω_s (h = Re[(1, i, 0) e^{iω_s t}]);
    the field at i_o = 0 is B = β h. With u_m = torque-balancing MTQ-only input and u_w = the zero-torque
    exchange "unit loop current minus its torque-equivalent MTQ dipole", the load is
    Q(I) = Q_in + Q_m + I Q_w, the steady response X(I) = X_0 + I X_1 (`harmonic_response` at ω_s), and
    I* = argmin Σ_k |z_k(I)|² over the nodes' out-of-plane displacements (relative to the hub frame,
    `measurement_matrix`). κ = I* / I(5-10). The result is independent of n_o and B0 (all loads scale
    with n_o ω_s), and of the dipole sign (κ is a ratio).
    """
    w = model.spin_rate
    h = np.array([1.0, 1.0j, 0.0])
    beta = 1.0e-5  # T; any value (cancels)

    def cplx(fun: Callable[[FloatArray], FloatArray]) -> NDArray[np.complex128]:
        """A real-linear map of the in-plane direction h applied to the complex amplitude."""
        return np.asarray(fun(h.real), dtype=complex) + 1j * np.asarray(fun(h.imag), dtype=complex)

    q_in = cplx(lambda v: model.precession_load_q(n_o * v))
    q_mz = cplx(lambda v: model.dipole_force_q(np.array([0.0, 0.0, 1.0]), beta * v))
    loops = sum(model.loop_force_map_q(k) for k in range(len(model.loops)))
    q_i = cplx(lambda v: loops @ (beta * v))
    rot = model.rigid_rotation_map().T  # total torque
    t_in, t_mz, t_i = ((rot @ q)[0:2] for q in (q_in, q_mz, q_i))
    # the in-plane torques are parallel (all ∝ ẑ × h); take the ratio on the larger component
    k = int(np.argmax(np.abs(t_mz)))
    q0 = q_in - (t_in[k] / t_mz[k]) * q_mz  # torque-balanced, all on the MTQ
    q1 = q_i - (t_i[k] / t_mz[k]) * q_mz  # torque-free exchange per A
    x0, x1 = model.harmonic_response(np.column_stack([q0, q1]), w).T
    z_rows = model.measurement_matrix(np.asarray(node_indices, dtype=np.int64))[2::3]
    a, b = z_rows @ x0, z_rows @ x1
    i_star = -float(np.real(np.vdot(b, a)) / np.real(np.vdot(b, b)))
    # (5-10): the loops carry the membrane share 2 Σ m x² / I_S of the torque the load needs
    i_thesis = float(np.real(-t_in[k] / t_i[k])) * 2.0 * model.sum_m_x2 / model.inertia_spin
    kappa = i_star / i_thesis
    scale = 1.0e-4 / (n_o * w)
    amp1 = float(np.max(np.abs(a + i_thesis * b))) * scale
    amp_k = float(np.max(np.abs(a + i_star * b))) * scale
    return SplitAnalysis(kappa, amp1, amp_k)


class EarthPointingFeedForward:
    def __init__(
        self,
        model: MembraneModel,
        max_cos_floor: float = 0.05,
        loop_share: float = 1.0,
        axial_dipole_a_m2: float = THESIS_AXIAL_DIPOLE_A_M2,
        field_eci: FieldAt | None = None,
    ) -> None:
        """`axial_dipole_a_m2`: the on-board field model's signed axial dipole m_z (eci; + for the
        thesis's sign, estimation/field_model.py): the aligned dipole the laws (5-9)/(5-10) assume.
        `field_eci(r, t)`: the on-board field model itself, for a field that is not an aligned dipole
        (IGRF): the laws then take the field's orbit-normal component where they take -B0 cos i."""
        if not (math.isfinite(axial_dipole_a_m2) and axial_dipole_a_m2 != 0.0):
            raise ValueError(f"feed-forward needs a finite, non-zero axial dipole, got {axial_dipole_a_m2!r}")
        self.mu0 = MU0
        self.m_e = abs(float(axial_dipole_a_m2))
        self.sign = math.copysign(1.0, axial_dipole_a_m2)
        self.spin = model.spin_rate
        self.i_s = model.inertia_spin
        self.smx2 = model.sum_m_x2
        self.a_w = model.total_loop_area_m2
        self.cos_floor = max_cos_floor  # |cos i| floor: the law diverges near polar orbits
        self.loop_share = float(loop_share)  # κ: 1 = thesis (5-9)/(5-10)
        self.field_eci = field_eci

    def b0(self, r_norm_m: float) -> float:
        return self.mu0 * self.m_e / (4.0 * np.pi * r_norm_m**3)

    def compute(self, r_eci: ArrayLike, v_eci: ArrayLike, t_s: float = 0.0) -> FeedForward:
        """The constant inputs at orbit knowledge (r, v) and on-board time t.

        The torque a nadir-locked spinner needs, n_o ω_s I_S along h × s (s the spin axis, h the orbit
        normal), is what m_z s × B gives through the field's orbit-normal component B_h = B . h:
        m_z = n_o ω_s I_S / (-B_h). For the aligned dipole, B_h = -s_E B0 cos i along the whole orbit
        (s_E the dipole sign), which is (5-9)/(5-10); with `field_eci` B_h is the model's at (r, t)."""
        n_o, inc, _ = orbit_elements(r_eci, v_eci)
        b0 = self.b0(float(np.linalg.norm(np.asarray(r_eci, dtype=float))))
        kw = self.loop_share * 2.0 * self.smx2  # the loops' share of I_S
        if self.field_eci is None:
            c = float(np.cos(inc))
            c = np.copysign(max(abs(c), self.cos_floor), c)
            m_bz = self.sign * n_o * self.spin * (self.i_s - kw) / (b0 * c)
            cur = self.sign * n_o * self.spin * kw / (b0 * self.a_w * c)
            return FeedForward(float(m_bz), float(cur), float(n_o), inc, b0)
        r, v = np.asarray(r_eci, dtype=float), np.asarray(v_eci, dtype=float)
        h = np.cross(r, v)
        h /= float(np.linalg.norm(h))
        b = self.field_eci(r, t_s)
        minus_b_h = -float(b @ h)
        floor = self.cos_floor * float(np.linalg.norm(b))  # as the |cos i| floor of (5-9)
        minus_b_h = math.copysign(max(abs(minus_b_h), floor), minus_b_h)
        m_bz = n_o * self.spin * (self.i_s - kw) / minus_b_h
        cur = n_o * self.spin * kw / (self.a_w * minus_b_h)
        return FeedForward(float(m_bz), float(cur), float(n_o), inc, float(np.linalg.norm(b)))
