"""Geometry, spring constants and mass lumping of the FSW's membrane model (thesis §3.4).

Built from the flight configuration's model blocks (acs_node/params/vehicle.yaml, in the plant
file's form; no plant code, no plant file), with the plant's modelling decisions (docs/plant.md §3):

* 221 particles on the flat design grid (`membrane_sil.membrane_layout`), 4 triangles per cell
  (the cell centre is a particle);
* Okuizumi spring constants (3-10)–(3-11) per triangle, k[α] on the edge opposite vertex α,
  summed over the triangles sharing an edge (3-12)–(3-14): grid edges and half-diagonals;
* membrane springs are tension-only with the buckling plateau at l_cr = g π² h² / (12 l0);
* wire loops (rectangles of grid nodes from `wire.loops_m`, closed, counter-clockwise from +z) with
  linear axial springs E_w A_w / l0; wire bending springs omitted (≤ 1e-6 of the axial stiffness,
  docs/plant.md §5);
* masses: a third of each triangle's membrane mass to each vertex, half of each wire element's mass to
  each end (optionally rescaled to `wire.total_mass_kg`);
* the nodes with |x|, |y| <= attach_half_width are rigid on the hub: their masses and inertia
  (about the hub CM, the origin) are lumped into the hub, elements between two hub nodes are dropped.

Assumptions: flat design geometry (z = 0), the hub CM at the design origin, loop corners on grid nodes.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from membrane_sil import membrane_layout

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def skew(a: FloatArray) -> FloatArray:
    """[a]×, so that skew(a) @ b = a × b."""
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


@dataclass(frozen=True)
class MembraneGeometry:
    """The undeformed craft: particles, springs, wire loops and the rigid hub with its lumped nodes."""

    design: FloatArray  # (221, 3) flat design positions
    masses: FloatArray  # (221,) particle masses (membrane + wire)
    hub_nodes: IntArray  # attached particle indices
    free_nodes: IntArray
    elements: list[Element]
    loops: list[IntArray]  # node sequence of each wire loop (closed, counter-clockwise from +z)
    loop_areas_m2: FloatArray
    spin_rate: float  # ω_s, rad/s (the nominal spin of the YAML's initial state)
    hub_mass: float  # incl. lumped attached nodes
    hub_inertia: FloatArray  # (3,) about the hub CM, incl. lumped nodes
    hub_inertia_raw: FloatArray  # (3,) YAML value


def build_geometry(p: dict[str, Any]) -> MembraneGeometry:
    """The geometry of the model blocks `p` (vehicle.yaml's, or a plant file's of the same form; the
    loop areas from `wire.loop_areas_m2` when given, else from the rectangles)."""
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
    if wire.get("loop_areas_m2") is not None:  # the configuration's calibrated areas (vehicle.yaml)
        if len(wire["loop_areas_m2"]) != len(loops):
            raise ValueError(f"wire.loop_areas_m2: {len(wire['loop_areas_m2'])} areas for {len(loops)} loops")
        areas = [float(a) for a in wire["loop_areas_m2"]]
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
    return MembraneGeometry(
        design=design,
        masses=masses,
        hub_nodes=hub_idx,
        free_nodes=np.flatnonzero(~on_hub).astype(np.int64),
        elements=elements,
        loops=loops,
        loop_areas_m2=np.array(areas),
        spin_rate=float(p["initial"]["spin_rate_radps"]),
        hub_mass=hub_mass,
        hub_inertia=hub_inertia,
        hub_inertia_raw=raw_i,
    )
