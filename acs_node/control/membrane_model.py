"""The flight software's own linear membrane + hub model (thesis §3.4–3.5), from membrane.yaml.

Built once at start-up from the plant PARAMETER FILE (plain YAML; no plant code is imported):

* geometry: 221 particles (`membrane_sil.membrane_layout`), 4 triangles per cell, grid edges and
  half-diagonals with Okuizumi spring constants (3-10)–(3-14), wire loops (layout from the YAML),
  triangle-third + half-wire-element mass lumping, the 13 nodes with |x|, |y| <= attach_half_width
  rigid on the hub (masses lumped, hub–hub elements dropped) — the same modelling decisions as the
  plant's docs/plant.md §3;
* spinning equilibrium (3-56)–(3-64): in-plane linear solve with a tension-only active set
  (slack elements carry the buckling plateau force k l_cr);
* linearised body-frame model in the orbit-plane variant (n_o = 0, §6.10):
  M q̈ + G q̇ + K q = Q with q = [θ (3), t (3), u (3 per free particle)]:
  θ the hub's small rotation from the spinning reference frame (right perturbation, = δα_ob of
  3-1-2 to first order), t the hub-CM translation, u the free particles' displacements, all in
  the reference frame spinning at ω_s about z. The hub is represented by 6 virtual point masses
  that reproduce its mass and inertia; the rigid-rotation second-order (geometric) terms of the
  hub's preload are included. K contains the membrane / wire geometric stiffness (A-1) and the
  centrifugal softening A_rr0in; G = 2 m [Ω]x (Coriolis, with the erratum factor 2).
* unconstrained modal model (§6.9): mass-normalised Φ_u from K Φ = M Φ λ. Modes 1–4 are the
  analytic rigid modes (in-plane translations x, y: λ = −ω_s²; out-of-plane translation; rotation
  about the spin axis), then the flexible / attitude modes by eigenvalue, as in thesis Fig. 4-2.

Wire bending springs are omitted (≤ 1e-6 of the axial stiffness, docs/plant.md §5).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from acs_node.control.config import DEFAULT_MEMBRANE_YAML, load_yaml
from membrane_sil import membrane_layout

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

GROUP_NAMES = (
    "uh",
    "ur",
    "ua",
    "um",
    "ip",
)  # in-plane transl., transl./spin rot., rot. vib., out-of-plane vib., in-plane flex


def skew(a: FloatArray) -> FloatArray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def okuizumi_constants(p: FloatArray, eh: float, nu: float) -> FloatArray:
    """Spring constants (3-10)–(3-11) of a triangle: k[α] on the edge opposite vertex α."""
    lengths = np.array([np.linalg.norm(p[(a + 1) % 3] - p[(a + 2) % 3]) for a in range(3)])
    area = 0.5 * abs(np.cross(p[1] - p[0], p[2] - p[0])[2])
    kmat = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            aab = 1.0 if a == b else 1.0 - 4.0 * (1.0 + nu) * area**2 / (lengths[a] ** 2 * lengths[b] ** 2)
            kmat[a, b] = aab**2 * lengths[b] ** 2 / (eh * area)
    return np.asarray(np.linalg.solve(kmat, np.ones(3)), dtype=float)


@dataclass(frozen=True)
class Element:
    i: int
    j: int
    k: float  # N/m
    l0: float  # m
    tension_only: bool  # membrane springs (buckling plateau) vs wire (linear)
    l_cr: float  # m, critical compressive displacement (membrane)


@dataclass
class MembraneModel:
    """Flight-software linear model. Build with `MembraneModel.from_yaml(path)`."""

    params: dict[str, Any]
    design: FloatArray  # (221, 3) flat design positions
    masses: FloatArray  # (221,) particle masses (membrane + wire)
    hub_nodes: IntArray  # attached particle indices
    free_nodes: IntArray
    elements: list[Element]
    loops: list[IntArray]  # node sequence of each wire loop (closed, counter-clockwise from +z)
    loop_areas_m2: FloatArray
    spin_rate: float
    hub_mass: float  # incl. lumped attached nodes
    hub_inertia: FloatArray  # (3,) about the hub CM, incl. lumped nodes
    hub_inertia_raw: FloatArray  # (3,) YAML value
    equilibrium: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))  # (221, 3) from system CM
    tensions: FloatArray = field(default_factory=lambda: np.zeros(0))
    slack: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))
    M: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    G: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    K: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    J_nodes: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))  # node displacements = J q
    eigenvalues: FloatArray = field(default_factory=lambda: np.zeros(0))
    Phi: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))  # (n_q, n_modes) mass-normalised
    groups: list[str] = field(default_factory=list)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path: str | Path = DEFAULT_MEMBRANE_YAML) -> MembraneModel:
        return cls.from_params(load_yaml(path))

    @classmethod
    def from_params(cls, p: dict[str, Any]) -> MembraneModel:
        mem, wire, hub = p["membrane"], p["wire"], p["hub"]
        cells, side = int(mem["cells_per_side"]), float(mem["side_m"])
        n = cells + 1
        design = membrane_layout.design_positions(cells, side)
        h = side / cells
        eh = float(mem["youngs_modulus_pa"]) * float(mem["thickness_m"])
        nu = float(mem["poisson_ratio"])
        areal = float(mem["density_kg_m3"]) * float(mem["thickness_m"])
        l_cr_coef = float(mem["buckling_coefficient_g"]) * np.pi**2 * float(mem["thickness_m"]) ** 2 / 12.0
        masses = np.zeros(len(design))
        ksum: dict[tuple[int, int], float] = {}
        for i in range(cells):
            for j in range(cells):
                n00, n01 = i * n + j, i * n + j + 1
                n10, n11 = (i + 1) * n + j, (i + 1) * n + j + 1
                c = n * n + i * cells + j
                for tri in ((n00, n01, c), (n01, n11, c), (n11, n10, c), (n10, n00, c)):
                    pts = design[list(tri)]
                    kk = okuizumi_constants(pts, eh, nu)
                    area = 0.5 * abs(np.cross(pts[1] - pts[0], pts[2] - pts[0])[2])
                    for v in tri:
                        masses[v] += areal * area / 3.0
                    for a in range(3):
                        lo, hi = sorted((int(tri[(a + 1) % 3]), int(tri[(a + 2) % 3])))
                        ksum[(lo, hi)] = ksum.get((lo, hi), 0.0) + float(kk[a])
        half = float(hub["attach_half_width_m"]) + 1e-9
        on_hub = (np.abs(design[:, 0]) <= half) & (np.abs(design[:, 1]) <= half)
        elements: list[Element] = []
        for (a, b), k in sorted(ksum.items()):
            if on_hub[a] and on_hub[b]:
                continue  # internal to the rigid hub (dropped, as in the plant)
            l0 = float(np.linalg.norm(design[b] - design[a]))
            elements.append(Element(a, b, k, l0, True, l_cr_coef / l0))
        # wires
        ew = float(wire["youngs_modulus_pa"]) * float(wire["thickness_m"]) * float(wire["width_m"])
        lin_density = float(wire["density_kg_m3"]) * float(wire["thickness_m"]) * float(wire["width_m"])
        loops: list[IntArray] = []
        areas = []
        wire_mass = np.zeros(len(design))

        def node(x: float, y: float) -> int:
            jj, ii = round((x + 0.5 * side) / h), round((y + 0.5 * side) / h)
            if abs(-0.5 * side + jj * h - x) > 1e-6 or abs(-0.5 * side + ii * h - y) > 1e-6:
                raise ValueError(f"wire loop corner ({x}, {y}) is not a grid node")
            return int(ii * n + jj)

        for x0, y0, x1, y1 in wire["loops_m"]:
            x0, x1 = min(x0, x1), max(x0, x1)
            y0, y1 = min(y0, y1), max(y0, y1)
            corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
            seq: list[int] = []
            for (xa, ya), (xb, yb) in itertools.pairwise(corners):
                steps = round(max(abs(xb - xa), abs(yb - ya)) / h)
                for s in range(steps):
                    seq.append(node(xa + (xb - xa) * s / steps, ya + (yb - ya) * s / steps))
            seq.append(seq[0])
            loop = np.array(seq, dtype=np.int64)
            loops.append(loop)
            areas.append((x1 - x0) * (y1 - y0))
            for a, b in itertools.pairwise(loop):
                l0 = float(np.linalg.norm(design[b] - design[a]))
                wire_mass[a] += 0.5 * lin_density * l0
                wire_mass[b] += 0.5 * lin_density * l0
                if not (on_hub[a] and on_hub[b]):
                    elements.append(Element(int(a), int(b), ew / l0, l0, False, 0.0))
        if wire.get("total_mass_kg") is not None:
            wire_mass *= float(wire["total_mass_kg"]) / wire_mass.sum()
        masses += wire_mass
        raw_i = np.asarray(hub["inertia_diag_kg_m2"], dtype=float)
        hub_idx = np.flatnonzero(on_hub).astype(np.int64)
        m_att = masses[hub_idx]
        hub_mass = float(hub["mass_kg"]) + float(m_att.sum())
        rho = design[hub_idx]
        hub_inertia = raw_i + np.array(
            [
                np.sum(m_att * (rho[:, 1] ** 2 + rho[:, 2] ** 2)),
                np.sum(m_att * (rho[:, 0] ** 2 + rho[:, 2] ** 2)),
                np.sum(m_att * (rho[:, 0] ** 2 + rho[:, 1] ** 2)),
            ]
        )
        model = cls(
            params=p,
            design=design,
            masses=masses,
            hub_nodes=hub_idx,
            free_nodes=np.flatnonzero(~on_hub).astype(np.int64),
            elements=elements,
            loops=loops,
            loop_areas_m2=np.array(areas),
            spin_rate=float(p["initial"]["spin_rate_rad_s"]),
            hub_mass=hub_mass,
            hub_inertia=hub_inertia,
            hub_inertia_raw=raw_i,
        )
        model._solve_equilibrium()
        model._assemble_linear_model()
        model._modal_analysis()
        return model

    # ------------------------------------------------------------------ derived quantities
    @property
    def n_q(self) -> int:
        return 6 + 3 * len(self.free_nodes)

    @property
    def total_loop_area_m2(self) -> float:
        """A_w of (5-5)/(5-10): total enclosed area of all loops."""
        return float(self.loop_areas_m2.sum())

    @property
    def sum_m_x2(self) -> float:
        """Σ m x_e² over all 221 particles (membrane + wire), the thesis's (5-9)/(5-10) sum."""
        return float(np.sum(self.masses * self.equilibrium[:, 0] ** 2))

    @property
    def sum_m_y2(self) -> float:
        return float(np.sum(self.masses * self.equilibrium[:, 1] ** 2))

    @property
    def inertia_spin(self) -> float:
        """I_S (3-81): hub (YAML value) + Σ m (x² + y²) of all particles."""
        return float(self.hub_inertia_raw[2] + self.sum_m_x2 + self.sum_m_y2)

    @property
    def inertia_transverse(self) -> float:
        """I_T (3-81): hub (YAML value) + Σ m (y² + z²)."""
        return float(
            self.hub_inertia_raw[0] + self.sum_m_y2 + np.sum(self.masses * self.equilibrium[:, 2] ** 2)
        )

    # ------------------------------------------------------------------ equilibrium
    def _solve_equilibrium(self) -> None:
        """In-plane spinning equilibrium (3-61): K_ip u = m ω² r + plateau forces, active set on slack."""
        x0 = self.design.copy()
        free = self.free_nodes
        pos = {int(k): r for r, k in enumerate(free)}
        nf = len(free)
        w2 = self.spin_rate**2
        slack = np.zeros(len(self.elements), dtype=bool)
        u = np.zeros((len(x0), 2))
        for _ in range(20):
            kmat = np.zeros((2 * nf, 2 * nf))
            rhs = np.zeros(2 * nf)
            for r, k in enumerate(free):
                rhs[2 * r : 2 * r + 2] = self.masses[k] * w2 * x0[k, :2]
            for e, el in zip(range(len(self.elements)), self.elements, strict=True):
                d = (x0[el.j, :2] - x0[el.i, :2]) / el.l0
                if slack[e]:
                    f = -el.k * el.l_cr * d  # on i (pushes i away from j); -f on j
                    for nd, sgn in ((el.i, 1.0), (el.j, -1.0)):
                        if nd in pos:
                            rhs[2 * pos[nd] : 2 * pos[nd] + 2] += sgn * f
                    continue
                blk = el.k * np.outer(d, d)
                for a, b, sgn in (
                    (el.i, el.i, 1.0),
                    (el.j, el.j, 1.0),
                    (el.i, el.j, -1.0),
                    (el.j, el.i, -1.0),
                ):
                    if a in pos and b in pos:
                        pa, pb = 2 * pos[a], 2 * pos[b]
                        kmat[pa : pa + 2, pb : pb + 2] += sgn * blk
            sol = np.linalg.solve(kmat, rhs)
            u = np.zeros((len(x0), 2))
            u[free] = sol.reshape(-1, 2)
            new_slack = np.array(
                [
                    el.tension_only
                    and float((x0[el.j, :2] - x0[el.i, :2]) @ (u[el.j] - u[el.i])) / el.l0 < -el.l_cr
                    for el in self.elements
                ]
            )
            if np.array_equal(new_slack, slack):
                break
            slack = new_slack
        eq = x0.copy()
        eq[:, :2] += u
        fm = self.masses[self.free_nodes]
        total = self.hub_mass + float(fm.sum())
        cm = (fm @ eq[self.free_nodes]) / total  # hub (incl. lumped nodes) centred at the origin
        self.equilibrium = eq - cm
        self.slack = slack
        tens = np.zeros(len(self.elements))
        for e, el in enumerate(self.elements):
            le = float(np.linalg.norm(self.equilibrium[el.j] - self.equilibrium[el.i]))
            tens[e] = -el.k * el.l_cr if slack[e] else el.k * (le - el.l0)
        self.tensions = tens

    # ------------------------------------------------------------------ linear model
    def hub_virtual_points(self) -> tuple[FloatArray, FloatArray]:
        """6 point masses (±a_k e_k about the hub CM) with the hub's mass and inertia."""
        i1, i2, i3 = self.hub_inertia
        s = np.array([0.5 * (i2 + i3 - i1), 0.5 * (i1 + i3 - i2), 0.5 * (i1 + i2 - i3)])  # Σ m ρ_k²
        mu = self.hub_mass / 6.0
        pts = []
        for k in range(3):
            a = np.sqrt(s[k] / (2.0 * mu))
            for sg in (1.0, -1.0):
                v = np.zeros(3)
                v[k] = sg * a
                pts.append(v)
        return np.array(pts), np.full(6, mu)

    def _hub_map(self, rho: FloatArray) -> FloatArray:
        """3 x n_q block: displacement of a hub-fixed point ρ = t + θ × ρ."""
        blk = np.zeros((3, self.n_q))
        blk[:, 0:3] = -skew(rho)
        blk[:, 3:6] = np.eye(3)
        return blk

    def _assemble_linear_model(self) -> None:
        n_p = len(self.design)
        nq = self.n_q
        col = {int(k): 6 + 3 * r for r, k in enumerate(self.free_nodes)}
        hub_cm = np.zeros(3)
        J = np.zeros((3 * n_p, nq))
        for k in range(n_p):
            if k in col:
                J[3 * k : 3 * k + 3, col[k] : col[k] + 3] = np.eye(3)
            else:
                J[3 * k : 3 * k + 3] = self._hub_map(self.equilibrium[k] - hub_cm)
        self.J_nodes = J
        vp, vm = self.hub_virtual_points()
        Jv = np.vstack([self._hub_map(r) for r in vp])
        # structural stiffness on node displacements (stiffness = −∂F/∂r)
        ks = np.zeros((3 * n_p, 3 * n_p))
        f0 = np.zeros((n_p, 3))
        for e, el in enumerate(self.elements):
            dvec = self.equilibrium[el.j] - self.equilibrium[el.i]
            le = float(np.linalg.norm(dvec))
            d = dvec / le
            if self.slack[e]:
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
        w = self.spin_rate
        P = np.diag([1.0, 1.0, 0.0])
        Om = skew(np.array([0.0, 0.0, w]))
        m_nodes = np.zeros(n_p)
        m_nodes[self.free_nodes] = self.masses[self.free_nodes]
        mdiag = np.repeat(m_nodes, 3)
        M = J.T @ (mdiag[:, None] * J) + Jv.T @ (np.repeat(vm, 3)[:, None] * Jv)
        K = J.T @ ks @ J
        K -= w**2 * (J.T @ (np.kron(np.diag(m_nodes), P)) @ J + Jv.T @ np.kron(np.diag(vm), P) @ Jv)
        G = 2.0 * (J.T @ np.kron(np.diag(m_nodes), Om) @ J + Jv.T @ np.kron(np.diag(vm), Om) @ Jv)
        # second-order rigid-rotation terms of the hub's equilibrium preload
        kth = np.zeros((3, 3))
        pre = [(self.equilibrium[k] - hub_cm, f0[k]) for k in self.hub_nodes]
        pre += [(r, m * w**2 * (P @ r)) for r, m in zip(vp, vm, strict=True)]
        for r, f in pre:
            kth += -0.5 * (np.outer(f, r) + np.outer(r, f)) + float(f @ r) * np.eye(3)
        K[0:3, 0:3] += kth
        self.M, self.K, self.G = 0.5 * (M + M.T), 0.5 * (K + K.T), G
        self.hub_preload = f0[self.hub_nodes]

    def rigid_modes(self) -> FloatArray:
        """Analytic rigid modes: translations x, y, z and rotation about z (columns, not normalised)."""
        nq = self.n_q
        out = np.zeros((nq, 4))
        for k in range(3):
            out[3 + k, k] = 1.0
            out[6 + k :: 3, k] = 1.0
        out[2, 3] = 1.0
        rz = np.cross(np.array([0.0, 0.0, 1.0]), self.equilibrium[self.free_nodes])
        out[6:, 3] = rz.ravel()
        return out

    def _modal_analysis(self) -> None:
        lam, vec = sla.eigh(self.K, self.M)
        rig = self.rigid_modes()
        # remove the rigid subspace, keep the 4 analytic rigid modes first
        rig_n = rig / np.sqrt(np.einsum("ij,ik,kj->j", rig, self.M, rig))
        coeff = np.abs(rig_n.T @ self.M @ vec)
        drop = set(np.argsort(-coeff.max(axis=0))[:4].tolist())
        keep = [k for k in range(len(lam)) if k not in drop]
        lam_r = np.array([float(r @ self.K @ r) for r in rig_n.T])
        self.eigenvalues = np.concatenate([lam_r, lam[keep]])
        self.Phi = np.hstack([rig_n, vec[:, keep]])
        self.groups = [self._classify(k) for k in range(self.Phi.shape[1])]

    def _classify(self, k: int) -> str:
        if k < 2:
            return "uh"
        if k < 4:
            return "ur"
        v = self.Phi[:, k]
        tilt = float(np.linalg.norm(v[0:2]))
        oop = float(np.linalg.norm(v[8::3]))
        inp = float(np.linalg.norm(np.concatenate([v[6::3], v[7::3]])))
        if tilt > 1e-6:
            return "ua"
        return "um" if oop > inp else "ip"

    # ------------------------------------------------------------------ modal model (§6.9)
    def modal_matrices(self, n_modes: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(M_u, C_u0, K_u0) of the first `n_modes` modes: M_u = I, C_u0 skew, K_u0 = diag(λ)."""
        P = self.Phi[:, :n_modes]
        return P.T @ self.M @ P, P.T @ self.G @ P, P.T @ self.K @ P

    def state_matrix(self, modes: list[int]) -> FloatArray:
        """(4-9) corrected: [[0, I], [−M⁻¹K, −M⁻¹C]] of the selected (0-based) modes."""
        P = self.Phi[:, modes]
        m, c, k = P.T @ self.M @ P, P.T @ self.G @ P, P.T @ self.K @ P
        n = len(modes)
        minv = np.linalg.inv(m)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])

    def group_indices(self, group: str, n_modes: int = 10) -> list[int]:
        return [k for k in range(n_modes) if self.groups[k] == group]

    # ------------------------------------------------------------------ input matrices (§8.3)
    def input_force_maps(self, n_modes: int) -> tuple[FloatArray, FloatArray]:
        """Linear maps from the body field B to the modal forces of unit inputs (thesis (5-13),
        (A-92)–(A-95)):

        mtq[k] (n_modes x 3): F_u of a unit dipole along body axis k is mtq[k] @ B;
        loop[l] (n_modes x 3): F_u of a unit current in loop l is loop[l] @ B
        (undeformed wires, uniform field; (A-92)–(A-95) without the δα, y terms).
        """
        P = self.Phi[:, :n_modes]
        mtq = np.zeros((3, n_modes, 3))
        for k in range(3):
            e = np.zeros(3)
            e[k] = 1.0
            # torque e x B on θ: rows 0..2 of q
            mtq[k] = P[0:3, :].T @ skew(e)
        loop = np.zeros((len(self.loops), n_modes, 3))
        for ell in range(len(self.loops)):
            loop[ell] = P.T @ self.loop_force_map_q(ell)
        return mtq, loop

    def loop_force_map_q(self, loop: int) -> FloatArray:
        """n_q x 3: generalised force (q coordinates) of a unit current in `loop` is this @ B_body
        (Lorentz force (I/2) Δr × B on each undeformed wire element, half to each end node)."""
        fmap = np.zeros((3 * len(self.design), 3))  # node forces = fmap @ B
        for a, b in itertools.pairwise(self.loops[loop]):
            blk = 0.5 * skew(self.equilibrium[b] - self.equilibrium[a])  # (I/2) dr x B
            fmap[3 * a : 3 * a + 3] += blk
            fmap[3 * b : 3 * b + 3] += blk
        return self.J_nodes.T @ fmap

    def dipole_force_q(self, dipole_body: FloatArray, b_body: FloatArray) -> FloatArray:
        """Generalised force of the hub MTQ: torque m × B on the θ rows."""
        out = np.zeros(self.n_q)
        out[0:3] = np.cross(dipole_body, b_body)
        return out

    def precession_load_q(self, axis_rate_body: FloatArray) -> FloatArray:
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
        w0 = skew(np.array([0.0, 0.0, self.spin_rate]))
        acc = skew(-w0 @ nu) + w0 @ skew(nu) + skew(nu) @ w0
        f = np.zeros(3 * len(self.design))
        for k in self.free_nodes:
            f[3 * k : 3 * k + 3] = -self.masses[k] * (acc @ self.equilibrium[k])
        out = self.J_nodes.T @ f
        vp, vm = self.hub_virtual_points()
        for r, m in zip(vp, vm, strict=True):
            out += self._hub_map(r).T @ (-m * (acc @ r))
        return out

    def rigid_rotation_map(self) -> FloatArray:
        """n_q x 3: q of a small rigid rotation φ of the whole craft about the system CM (columns φ_k);
        its transpose maps a generalised force to the total torque."""
        out = np.zeros((self.n_q, 3))
        for k in range(3):
            e = np.zeros(3)
            e[k] = 1.0
            out[0:3, k] = e
            out[6:, k] = np.cross(e, self.equilibrium[self.free_nodes]).ravel()
        return out

    def harmonic_response(self, load: NDArray[np.complex128], omega: float) -> NDArray[np.complex128]:
        """Steady state X of M q̈ + G q̇ + K q = Re[load e^{iωt}] (q = Re[X e^{iωt}], undamped, full model;
        `load` n_q or n_q x k).

        Least squares, so a load with no component on a mode resonant at ω (the rigid tilt at ω_s for
        a torque-free load) is solved."""
        dyn = self.K - omega**2 * self.M + 1j * omega * self.G
        sol = np.linalg.lstsq(dyn, load, rcond=1e-12)[0]
        return np.asarray(sol, dtype=np.complex128)

    def measurement_matrix(self, indices: IntArray) -> FloatArray:
        """Linear map q -> body-axes displacements of `indices` relative to the body frame at the system CM
        (what the camera sees, minus the equilibrium pre-strain): d_k = u_k − θ × r_k − δc."""
        nq = self.n_q
        total = self.hub_mass + float(self.masses[self.free_nodes].sum())
        dc = np.zeros((3, nq))
        dc[:, 3:6] = self.hub_mass / total * np.eye(3)
        for r, k in enumerate(self.free_nodes):
            dc[:, 6 + 3 * r : 9 + 3 * r] = self.masses[k] / total * np.eye(3)
        rows = []
        for k in indices:
            blk = self.J_nodes[3 * k : 3 * k + 3].copy()
            blk[:, 0:3] += skew(self.equilibrium[k])  # − θ × r = + [r]x θ
            rows.append(blk - dc)
        return np.vstack(rows)
