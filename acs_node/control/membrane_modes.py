"""Unconstrained modal model of the FSW's linear membrane model (thesis §6.9, (3-127)–(3-135)).

* Modes: mass-normalised Φ from the generalised eigenproblem K Φ = M Φ λ (G ignored, as in the
  thesis's unconstrained modes). Modes 1–4 are the analytic rigid modes — in-plane translations x, y
  (λ = −ω_s², the centrifugal softening), out-of-plane translation, rotation about the spin axis —
  which replace the 4 numerical eigenvectors closest to them (largest M-projection); the flexible /
  attitude modes follow by eigenvalue, as in thesis Fig. 4-2.
* Groups (V3): uh (modes 1–2), ur (3–4), then ua if the mode tilts the hub (|θ_x, θ_y| > 1e-6),
  else um (out-of-plane) or ip (in-plane) by the larger particle displacement norm.
* Modal matrices of the first N modes: M_u = Φᵀ M Φ (= I), C_u0 = Φᵀ G Φ (skew), K_u0 = Φᵀ K Φ
  (diagonal); the state matrix (4-9), corrected: [[0, I], [−M_u⁻¹ K_u0, −M_u⁻¹ C_u0]].
* Input maps (thesis (5-13), (A-92)–(A-95)): the modal forces F_u of a unit MTQ dipole along body
  axis k and of a unit
  current in loop l are linear in the body field B (undeformed wires, uniform field;
  (A-92)–(A-95) without the δα, y terms).

Assumptions: the modes of the undamped, orbit-plane (n_o = 0) linear model; the numerical rigid
subspace is exactly 4-dimensional.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from acs_node.control.membrane_geometry import MembraneGeometry, skew
from acs_node.control.membrane_linearisation import LinearModel, loop_force_map_q, n_q

FloatArray = NDArray[np.float64]

GROUP_NAMES = (
    "uh",
    "ur",
    "ua",
    "um",
    "ip",
)  # in-plane transl., transl./spin rot., rot. vib., out-of-plane vib., in-plane flex


@dataclass(frozen=True)
class ModalModel:
    eigenvalues: FloatArray  # (n_modes,) λ, rad²/s²
    Phi: FloatArray  # (n_q, n_modes) mass-normalised
    groups: list[str]  # GROUP_NAMES of each mode


def rigid_modes(geo: MembraneGeometry, equilibrium: FloatArray) -> FloatArray:
    """Analytic rigid modes: translations x, y, z and rotation about z (columns, not normalised)."""
    nq = n_q(geo)
    out = np.zeros((nq, 4))
    for k in range(3):
        out[3 + k, k] = 1.0
        out[6 + k :: 3, k] = 1.0
    out[2, 3] = 1.0
    rz = np.cross(np.array([0.0, 0.0, 1.0]), equilibrium[geo.free_nodes])
    out[6:, 3] = rz.ravel()
    return out


def classify_mode(Phi: FloatArray, k: int) -> str:
    """Group (GROUP_NAMES) of mode k."""
    if k < 2:
        return "uh"
    if k < 4:
        return "ur"
    v = Phi[:, k]
    tilt = float(np.linalg.norm(v[0:2]))
    oop = float(np.linalg.norm(v[8::3]))
    inp = float(np.linalg.norm(np.concatenate([v[6::3], v[7::3]])))
    if tilt > 1e-6:
        return "ua"
    return "um" if oop > inp else "ip"


def modal_analysis(geo: MembraneGeometry, equilibrium: FloatArray, lin: LinearModel) -> ModalModel:
    """K Φ = M Φ λ with the 4 analytic rigid modes first (module docstring)."""
    lam, vec = sla.eigh(lin.K, lin.M)
    rig = rigid_modes(geo, equilibrium)
    # remove the rigid subspace, keep the 4 analytic rigid modes first
    rig_n = rig / np.sqrt(np.einsum("ij,ik,kj->j", rig, lin.M, rig))
    coeff = np.abs(rig_n.T @ lin.M @ vec)
    drop = set(np.argsort(-coeff.max(axis=0))[:4].tolist())
    keep = [k for k in range(len(lam)) if k not in drop]
    lam_r = np.array([float(r @ lin.K @ r) for r in rig_n.T])
    eigenvalues = np.concatenate([lam_r, lam[keep]])
    Phi = np.hstack([rig_n, vec[:, keep]])
    groups = [classify_mode(Phi, k) for k in range(Phi.shape[1])]
    return ModalModel(eigenvalues, Phi, groups)


def modal_matrices(
    lin: LinearModel, Phi: FloatArray, n_modes: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(M_u, C_u0, K_u0) of the first `n_modes` modes: M_u = I, C_u0 skew, K_u0 = diag(λ)."""
    P = Phi[:, :n_modes]
    return P.T @ lin.M @ P, P.T @ lin.G @ P, P.T @ lin.K @ P


def state_matrix(lin: LinearModel, Phi: FloatArray, modes: list[int]) -> FloatArray:
    """(4-9) corrected: [[0, I], [−M⁻¹K, −M⁻¹C]] of the selected (0-based) modes."""
    P = Phi[:, modes]
    m, c, k = P.T @ lin.M @ P, P.T @ lin.G @ P, P.T @ lin.K @ P
    n = len(modes)
    minv = np.linalg.inv(m)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])


def input_force_maps(
    geo: MembraneGeometry, equilibrium: FloatArray, lin: LinearModel, Phi: FloatArray, n_modes: int
) -> tuple[FloatArray, FloatArray]:
    """Linear maps from the body field B to the modal forces of unit inputs (thesis (5-13), (A-92)–(A-95)):

    mtq[k] (n_modes x 3): F_u of a unit dipole along body axis k is mtq[k] @ B;
    loop[l] (n_modes x 3): F_u of a unit current in loop l is loop[l] @ B
    (undeformed wires, uniform field; (A-92)–(A-95) without the δα, y terms).
    """
    P = Phi[:, :n_modes]
    mtq = np.zeros((3, n_modes, 3))
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1.0
        # torque e x B on θ: rows 0..2 of q
        mtq[k] = P[0:3, :].T @ skew(e)
    loop = np.zeros((len(geo.loops), n_modes, 3))
    for ell in range(len(geo.loops)):
        loop[ell] = P.T @ loop_force_map_q(geo, equilibrium, lin.J_nodes, ell)
    return mtq, loop
