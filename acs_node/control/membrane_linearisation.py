"""Linearised body-frame model of the spinning membrane + hub (thesis §3.5), and its
generalised forces and measurement map.

Orbit-plane variant (n_o = 0, §6.10), about the spinning equilibrium (membrane_equilibrium.py):

    M q̈ + G q̇ + K q = Q,      q = [θ (3), t (3), u (3 per free particle)]

θ the hub's small rotation from the reference frame spinning at ω_s about z (right perturbation,
= δα_ob of 3-1-2 to first order), t the hub-CM translation, u the free particles' displacements, all in
the spinning frame. Node displacements are J q (hub nodes: t + θ × ρ). The hub is represented by 6
virtual point masses (±a_k e_k) that reproduce its mass and inertia.

* K = Jᵀ K_s J − ω_s² Σ m Jᵀ diag(1, 1, 0) J + K_θθ: the membrane / wire geometric and axial stiffness
  (A-1) with the stiffness sign −∂F/∂r (erratum to (3-103)), the centrifugal softening A_rr0in, and the
  second-order rigid-rotation (geometric) term of the hub's equilibrium preload,
  K_θθ = Σ −sym(f ρᵀ) + (f·ρ) I over the hub nodes and virtual points;
* G = 2 Σ m Jᵀ [Ω]× J (Coriolis, with the erratum factor 2 of (3-97));
* M = Σ m Jᵀ J; M and K are symmetrised.

Generalised forces Q (q coordinates): the hub MTQ torque m × B on the θ rows; a unit loop current's
Lorentz force (I/2) Δr × B on each undeformed wire element, half to each end node ((A-92)–(A-95)
without the δα, y terms; uniform field); the inertial load of turning the spinning reference frame
(5-1)–(5-3). The measurement map gives the body-axes displacements the camera sees.

Assumptions: small displacements and rotations about the equilibrium, undamped, uniform field over
the craft, undeformed wires for the Lorentz force.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acs_node.control.membrane_equilibrium import SpinningEquilibrium
from acs_node.control.membrane_geometry import MembraneGeometry, skew

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class LinearModel:
    M: FloatArray  # (n_q, n_q) mass
    G: FloatArray  # (n_q, n_q) gyroscopic (skew)
    K: FloatArray  # (n_q, n_q) stiffness
    J_nodes: FloatArray  # (3 * 221, n_q): node displacements = J q
    hub_preload: FloatArray  # (n_hub_nodes, 3) element forces on the hub nodes at equilibrium, N


def n_q(geometry: MembraneGeometry) -> int:
    """Number of generalised coordinates: θ (3), t (3), u (3 per free particle)."""
    return 6 + 3 * len(geometry.free_nodes)


def hub_virtual_points(hub_inertia: FloatArray, hub_mass: float) -> tuple[FloatArray, FloatArray]:
    """6 point masses (±a_k e_k about the hub CM) with the hub's mass and inertia."""
    i1, i2, i3 = hub_inertia
    s = np.array([0.5 * (i2 + i3 - i1), 0.5 * (i1 + i3 - i2), 0.5 * (i1 + i2 - i3)])  # Σ m ρ_k²
    mu = hub_mass / 6.0
    pts = []
    for k in range(3):
        a = np.sqrt(s[k] / (2.0 * mu))
        for sg in (1.0, -1.0):
            v = np.zeros(3)
            v[k] = sg * a
            pts.append(v)
    return np.array(pts), np.full(6, mu)


def hub_map(rho: FloatArray, nq: int) -> FloatArray:
    """3 x n_q block: displacement of a hub-fixed point ρ = t + θ × ρ."""
    blk = np.zeros((3, nq))
    blk[:, 0:3] = -skew(rho)
    blk[:, 3:6] = np.eye(3)
    return blk


def assemble_linear_model(geo: MembraneGeometry, eq: SpinningEquilibrium) -> LinearModel:
    """M, G, K and J about the spinning equilibrium (module docstring)."""
    equilibrium = eq.positions
    n_p = len(geo.design)
    nq = n_q(geo)
    col = {int(k): 6 + 3 * r for r, k in enumerate(geo.free_nodes)}
    hub_cm = np.zeros(3)
    J = np.zeros((3 * n_p, nq))
    for k in range(n_p):
        if k in col:
            J[3 * k : 3 * k + 3, col[k] : col[k] + 3] = np.eye(3)
        else:
            J[3 * k : 3 * k + 3] = hub_map(equilibrium[k] - hub_cm, nq)
    vp, vm = hub_virtual_points(geo.hub_inertia, geo.hub_mass)
    Jv = np.vstack([hub_map(r, nq) for r in vp])
    # structural stiffness on node displacements (stiffness = −∂F/∂r)
    ks = np.zeros((3 * n_p, 3 * n_p))
    f0 = np.zeros((n_p, 3))
    for e, el in enumerate(geo.elements):
        dvec = equilibrium[el.j] - equilibrium[el.i]
        le = float(np.linalg.norm(dvec))
        d = dvec / le
        if eq.slack[e]:
            A = -(el.k * el.l_cr / le) * (np.eye(3) - np.outer(d, d))
            f = -el.k * el.l_cr * d
        else:
            A = (el.k / le) * ((le - el.l0) * np.eye(3) + el.l0 * np.outer(d, d))
            f = el.k * (le - el.l0) * d
        f0[el.i] += f
        f0[el.j] -= f
        a, b = 3 * el.i, 3 * el.j
        ks[a : a + 3, a : a + 3] += A
        ks[b : b + 3, b : b + 3] += A
        ks[a : a + 3, b : b + 3] -= A
        ks[b : b + 3, a : a + 3] -= A
    w = geo.spin_rate
    P = np.diag([1.0, 1.0, 0.0])
    Om = skew(np.array([0.0, 0.0, w]))
    m_nodes = np.zeros(n_p)
    m_nodes[geo.free_nodes] = geo.masses[geo.free_nodes]
    mdiag = np.repeat(m_nodes, 3)
    M = J.T @ (mdiag[:, None] * J) + Jv.T @ (np.repeat(vm, 3)[:, None] * Jv)
    K = J.T @ ks @ J
    K -= w**2 * (J.T @ (np.kron(np.diag(m_nodes), P)) @ J + Jv.T @ np.kron(np.diag(vm), P) @ Jv)
    G = 2.0 * (J.T @ np.kron(np.diag(m_nodes), Om) @ J + Jv.T @ np.kron(np.diag(vm), Om) @ Jv)
    # second-order rigid-rotation terms of the hub's equilibrium preload
    kth = np.zeros((3, 3))
    pre = [(equilibrium[k] - hub_cm, f0[k]) for k in geo.hub_nodes]
    pre += [(r, m * w**2 * (P @ r)) for r, m in zip(vp, vm, strict=True)]
    for r, f in pre:
        kth += -0.5 * (np.outer(f, r) + np.outer(r, f)) + float(f @ r) * np.eye(3)
    K[0:3, 0:3] += kth
    return LinearModel(0.5 * (M + M.T), G, 0.5 * (K + K.T), J, f0[geo.hub_nodes])


# ---------------------------------------------------------------------- generalised forces
def loop_force_map_q(
    geo: MembraneGeometry, equilibrium: FloatArray, J_nodes: FloatArray, loop: int
) -> FloatArray:
    """n_q x 3: generalised force (q coordinates) of a unit current in `loop` is this @ B_body
    (Lorentz force (I/2) Δr × B on each undeformed wire element, half to each end node)."""
    fmap = np.zeros((3 * len(geo.design), 3))  # node forces = fmap @ B
    for a, b in itertools.pairwise(geo.loops[loop]):
        blk = 0.5 * skew(equilibrium[b] - equilibrium[a])  # (I/2) dr x B
        fmap[3 * a : 3 * a + 3] += blk
        fmap[3 * b : 3 * b + 3] += blk
    return J_nodes.T @ fmap


def dipole_force_q(nq: int, dipole_body: FloatArray, b_body: FloatArray) -> FloatArray:
    """Generalised force of the hub MTQ: torque m × B on the θ rows."""
    out = np.zeros(nq)
    out[0:3] = np.cross(dipole_body, b_body)
    return out


def precession_load_q(
    geo: MembraneGeometry, equilibrium: FloatArray, J_nodes: FloatArray, axis_rate_body: FloatArray
) -> FloatArray:
    """Generalised inertial force (q coordinates) of turning the spinning reference frame.

    The reference of Earth pointing spins at ω_s about z_b while its spin axis turns at the
    rate vector ν (body axes, ν ⊥ z_b, fixed in the orbit frame, so ν̇_b = −ω_s ẑ × ν in the
    spinning frame): every mass point at r (equilibrium, body axes) needs, to first order in
    |ν|, the extra acceleration a = [S(ν̇) + S(ω_s ẑ) S(ν) + S(ν) S(ω_s ẑ)] r
    (thesis (5-1)–(5-3)); the returned load is −Σ m a mapped to q (free particles through J,
    the hub through its 6 virtual points). Its net torque is I_S ω_s ẑ × ν = −Ḣ of the
    nadir-locked spinner, (5-2) + (5-3).
    """
    nu = np.asarray(axis_rate_body, dtype=float)
    w0 = skew(np.array([0.0, 0.0, geo.spin_rate]))
    acc = skew(-w0 @ nu) + w0 @ skew(nu) + skew(nu) @ w0
    f = np.zeros(3 * len(geo.design))
    for k in geo.free_nodes:
        f[3 * k : 3 * k + 3] = -geo.masses[k] * (acc @ equilibrium[k])
    out = J_nodes.T @ f
    vp, vm = hub_virtual_points(geo.hub_inertia, geo.hub_mass)
    nq = n_q(geo)
    for r, m in zip(vp, vm, strict=True):
        out += hub_map(r, nq).T @ (-m * (acc @ r))
    return out


def rigid_rotation_map(geo: MembraneGeometry, equilibrium: FloatArray) -> FloatArray:
    """n_q x 3: q of a small rigid rotation φ of the whole craft about the system CM (columns φ_k);
    its transpose maps a generalised force to the total torque."""
    out = np.zeros((n_q(geo), 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1.0
        out[0:3, k] = e
        out[6:, k] = np.cross(e, equilibrium[geo.free_nodes]).ravel()
    return out


# ---------------------------------------------------------------------- response and measurement
def harmonic_response(lin: LinearModel, load: NDArray[np.complex128], omega: float) -> NDArray[np.complex128]:
    """Steady state X of M q̈ + G q̇ + K q = Re[load e^{iωt}] (q = Re[X e^{iωt}], undamped, full model;
    `load` n_q or n_q x k).

    Least squares, so a load with no component on a mode resonant at ω (the rigid tilt at ω_s for
    a torque-free load) is solved."""
    dyn = lin.K - omega**2 * lin.M + 1j * omega * lin.G
    sol = np.linalg.lstsq(dyn, load, rcond=1e-12)[0]
    return np.asarray(sol, dtype=np.complex128)


def measurement_matrix(
    geo: MembraneGeometry, equilibrium: FloatArray, J_nodes: FloatArray, indices: IntArray
) -> FloatArray:
    """Linear map q -> body-axes displacements of `indices` relative to the body frame at the system CM
    (what the camera sees, minus the equilibrium pre-strain): d_k = u_k − θ × r_k − δc."""
    nq = n_q(geo)
    total = geo.hub_mass + float(geo.masses[geo.free_nodes].sum())
    dc = np.zeros((3, nq))
    dc[:, 3:6] = geo.hub_mass / total * np.eye(3)
    for r, k in enumerate(geo.free_nodes):
        dc[:, 6 + 3 * r : 9 + 3 * r] = geo.masses[k] / total * np.eye(3)
    rows = []
    for k in indices:
        blk = J_nodes[3 * k : 3 * k + 3].copy()
        blk[:, 0:3] += skew(equilibrium[k])  # − θ × r = + [r]x θ
        rows.append(blk - dc)
    return np.vstack(rows)
