"""Membrane / wire / hub geometry of the multi-particle model (thesis §3.2, Figs. 3-3..3-6).

Particle order (221 particles for the 10-cell grid):
* grid node (i, j), i, j = 0..n: index i (n + 1) + j at x = -L/2 + j h, y = -L/2 + i h
  (thesis P_{i+1,j+1}; index 0 is the membrane corner P_{1,1} at (-7.5, -7.5) m);
* cell centre (i, j), i, j = 0..n-1: index (n + 1)^2 + i n + j at the cell's centre.

Every cell holds 4 node-node-centre triangles (Okuizumi et al.). Line elements are the grid
edges and the half-diagonals; their spring constants come from the triangle formula
(3-10)-(3-12) summed over the triangles sharing the edge (3-13)-(3-14).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from sim_node.plant.parameters import PlantParameters

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_COORD_TOL_M = 1e-9


@dataclass(frozen=True)
class PlantGeometry:
    """Everything the force kernels need that does not change during a run."""

    grid_nodes_per_side: int
    spacing_m: float
    rest_positions_body: FloatArray  # (n_p, 3) flat, undeformed, hub centre at origin
    triangles: IntArray  # (n_tri, 3), counter-clockwise seen from +z_b
    # particle masses (before lumping into the hub)
    membrane_mass_kg: FloatArray  # (n_p,)
    wire_mass_kg: FloatArray  # (n_p,)
    # line elements kept in the model (both-ends-on-hub elements dropped)
    element_nodes: IntArray  # (n_e, 2)
    element_stiffness_n_m: FloatArray  # k, (3-13)
    element_damping_n_s_m: FloatArray  # c, (3-14)
    element_rest_length_m: FloatArray  # l0
    element_buckling_length_m: FloatArray  # l_cr, (3-7) corrected
    dropped_element_count: int
    # wires
    wire_nodes: IntArray  # (n_w, 2) start -> end along the current direction
    wire_loop: IntArray  # (n_w,) loop index of each wire element
    wire_stiffness_n_m: FloatArray  # E_w A_w / l0, (3-17)
    wire_rest_length_m: FloatArray
    joint_nodes: IntArray  # (n_j, 3): previous, joint, next node along the loop
    joint_stiffness_n_m_rad: FloatArray  # E_w J_w / l0, (3-18)
    joint_rest_angle_rad: FloatArray  # phi_0: 0 on sides, pi/2 at corners
    loop_count: int
    loop_area_m2: FloatArray  # (n_loops,) signed area (positive: CCW)
    # hub
    attached: IntArray  # (n_a,) particle indices rigidly on the hub
    free: IntArray  # (n_f,) particle indices integrated as particles
    particle_slot: IntArray  # (n_p,): k >= 0 -> free[k]; k < 0 -> attached[-k - 1]
    hub_mass_kg: float  # hub + lumped attached particles
    hub_centre_of_mass_body: FloatArray  # (3,) combined CM relative to the hub box centre
    hub_inertia_kg_m2: FloatArray  # (3, 3) about the combined CM, body axes
    attached_offset_body: FloatArray  # (n_a, 3) from the combined hub CM

    @property
    def particle_count(self) -> int:
        return int(self.rest_positions_body.shape[0])

    @property
    def particle_mass_kg(self) -> FloatArray:
        return self.membrane_mass_kg + self.wire_mass_kg

    @property
    def free_mass_kg(self) -> FloatArray:
        return self.particle_mass_kg[self.free]


def okuizumi_spring_constants(
    vertices: FloatArray, youngs_modulus_pa: float, thickness_m: float, poisson_ratio: float
) -> FloatArray:
    """Spring constants (k_1, k_2, k_3) of a triangle, edge alpha opposite vertex alpha (3-10)-(3-11).

    k = K^-1 1 with K_ab = a_ab^2 l_b^2 / (E h A), a_ab = 1 - 4 (1 + nu) A^2 / (l_a^2 l_b^2) (a != b).
    """
    p1, p2, p3 = (np.asarray(v, dtype=float) for v in vertices)
    lengths = np.array([np.linalg.norm(p3 - p2), np.linalg.norm(p1 - p3), np.linalg.norm(p2 - p1)])
    area = 0.5 * float(np.linalg.norm(np.cross(p2 - p1, p3 - p1)))
    stiff = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            coeff = 1.0
            if a != b:
                coeff = 1.0 - 4.0 * (1.0 + poisson_ratio) * area**2 / (lengths[a] ** 2 * lengths[b] ** 2)
            stiff[a, b] = coeff**2 * lengths[b] ** 2 / (youngs_modulus_pa * thickness_m * area)
    result: FloatArray = np.asarray(np.linalg.solve(stiff, np.ones(3)), dtype=np.float64)
    return result


def _grid_index(n: int, i: int, j: int) -> int:
    return i * (n + 1) + j


def _centre_index(n: int, i: int, j: int) -> int:
    return (n + 1) ** 2 + i * n + j


def _node_at(x: float, y: float, n: int, half: float, h: float) -> int:
    fj, fi = (x + half) / h, (y + half) / h
    j, i = round(fj), round(fi)
    if abs(fj - j) * h > _COORD_TOL_M or abs(fi - i) * h > _COORD_TOL_M or not (0 <= i <= n and 0 <= j <= n):
        raise ValueError(f"wire loop corner ({x}, {y}) m is not a grid node (spacing {h} m)")
    return _grid_index(n, i, j)


def _loop_polygon(loop: tuple[float, float, float, float], n: int, half: float, h: float) -> list[int]:
    """Grid nodes of a rectangular loop, counter-clockwise seen from +z_b (positive current)."""
    x0, y0, x1, y1 = loop
    i0, j0 = divmod(_node_at(x0, y0, n, half, h), n + 1)
    i1, j1 = divmod(_node_at(x1, y1, n, half, h), n + 1)
    nodes = [_grid_index(n, i0, j) for j in range(j0, j1)]
    nodes += [_grid_index(n, i, j1) for i in range(i0, i1)]
    nodes += [_grid_index(n, i1, j) for j in range(j1, j0, -1)]
    nodes += [_grid_index(n, i, j0) for i in range(i1, i0, -1)]
    return nodes


def build_geometry(params: PlantParameters) -> PlantGeometry:
    """Grid, triangles, line elements, wires, masses, hub lumping and stiffness (thesis §3.2)."""
    mem, wire, hub = params.membrane, params.wire, params.hub
    n = mem.cells_per_side
    h = mem.side_m / n
    half = 0.5 * mem.side_m
    n_grid = (n + 1) ** 2
    n_p = n_grid + n * n

    pos = np.zeros((n_p, 3))
    for i in range(n + 1):
        for j in range(n + 1):
            pos[_grid_index(n, i, j), :2] = (-half + j * h, -half + i * h)
    for i in range(n):
        for j in range(n):
            pos[_centre_index(n, i, j), :2] = (-half + (j + 0.5) * h, -half + (i + 0.5) * h)

    # four triangles per cell: bottom, right, top, left (each: 2 corner nodes + centre), CCW
    tris = []
    for i in range(n):
        for j in range(n):
            c00, c01 = _grid_index(n, i, j), _grid_index(n, i, j + 1)
            c10, c11 = _grid_index(n, i + 1, j), _grid_index(n, i + 1, j + 1)
            cc = _centre_index(n, i, j)
            tris += [(c00, c01, cc), (c01, c11, cc), (c11, c10, cc), (c10, c00, cc)]
    triangles = np.array(tris, dtype=np.int64)

    # masses: 1/3 of each triangle per vertex (the thesis does not specify the masses)
    areal = mem.density_kg_m3 * mem.thickness_m
    membrane_mass = np.zeros(n_p)
    for tri in triangles:
        p = pos[tri]
        area = 0.5 * abs(float(np.cross(p[1] - p[0], p[2] - p[0])[2]))
        membrane_mass[tri] += areal * area / 3.0

    # wires: rectangular loops along grid lines, CCW = positive current (loop dipole +z_b)
    wire_area = wire.width_m * wire.thickness_m
    wire_lin_density = wire.density_kg_m3 * wire_area
    j_out = wire.width_m * wire.thickness_m**3 / 12.0  # bending out of the membrane plane
    j_in = wire.thickness_m * wire.width_m**3 / 12.0  # bending in the membrane plane
    w_nodes, w_loop, j_nodes, j_phi0, j_second_moment = [], [], [], [], []
    loop_area = []
    for k, loop in enumerate(wire.loops_m):
        poly = _loop_polygon(loop, n, half, h)
        m = len(poly)
        for a in range(m):
            w_nodes.append((poly[a], poly[(a + 1) % m]))
            w_loop.append(k)
        corners = {
            _node_at(loop[0], loop[1], n, half, h),
            _node_at(loop[2], loop[1], n, half, h),
            _node_at(loop[2], loop[3], n, half, h),
            _node_at(loop[0], loop[3], n, half, h),
        }
        for a in range(m):
            node = poly[a]
            is_corner = node in corners
            j_nodes.append((poly[a - 1], node, poly[(a + 1) % m]))
            j_phi0.append(wire.corner_rest_angle_rad if is_corner else 0.0)
            if wire.bending_inertia_mode == "by_joint":
                j_second_moment.append(j_in if is_corner else j_out)
            else:
                j_second_moment.append(j_in if wire.bending_inertia_mode == "in_plane" else j_out)
        loop_area.append((loop[2] - loop[0]) * (loop[3] - loop[1]))
    wire_nodes = np.array(w_nodes, dtype=np.int64).reshape(-1, 2)
    wire_rest = np.linalg.norm(pos[wire_nodes[:, 1]] - pos[wire_nodes[:, 0]], axis=1)
    wire_mass = np.zeros(n_p)
    scale = 1.0
    if wire.total_mass_kg is not None and wire_rest.size:
        scale = wire.total_mass_kg / (wire_lin_density * float(wire_rest.sum()))
    for (a, b), length in zip(wire_nodes, wire_rest, strict=True):
        wire_mass[a] += 0.5 * scale * wire_lin_density * length
        wire_mass[b] += 0.5 * scale * wire_lin_density * length
    joint_nodes = np.array(j_nodes, dtype=np.int64).reshape(-1, 3)
    joint_l0 = 0.5 * (
        np.linalg.norm(pos[joint_nodes[:, 1]] - pos[joint_nodes[:, 0]], axis=1)
        + np.linalg.norm(pos[joint_nodes[:, 2]] - pos[joint_nodes[:, 1]], axis=1)
    )
    joint_k = wire.youngs_modulus_pa * np.array(j_second_moment) / joint_l0 if len(j_nodes) else np.zeros(0)

    # hub attachment: every node with |x|, |y| <= half width (8 connection points + 5 inside)
    hw = hub.attach_half_width_m + _COORD_TOL_M
    on_hub = (np.abs(pos[:, 0]) <= hw) & (np.abs(pos[:, 1]) <= hw)
    attached = np.flatnonzero(on_hub).astype(np.int64)
    free = np.flatnonzero(~on_hub).astype(np.int64)
    slot = np.empty(n_p, dtype=np.int64)
    slot[free] = np.arange(free.size)
    slot[attached] = -np.arange(attached.size) - 1

    # line elements from the triangles, k and c summed over the sharing triangles (3-13)-(3-14)
    particle_mass = membrane_mass + wire_mass
    edges: dict[tuple[int, int], list[float]] = {}
    for tri in triangles:
        k_tri = okuizumi_spring_constants(pos[tri], mem.youngs_modulus_pa, mem.thickness_m, mem.poisson_ratio)
        for alpha in range(3):
            a, b = int(tri[(alpha + 1) % 3]), int(tri[(alpha + 2) % 3])  # edge opposite vertex alpha
            key = (min(a, b), max(a, b))
            m_bar = 0.5 * (particle_mass[a] + particle_mass[b])
            c_tri = 2.0 * mem.damping_ratio * math.sqrt(k_tri[alpha] * m_bar)  # (3-12)
            acc = edges.setdefault(key, [0.0, 0.0])
            acc[0] += k_tri[alpha]
            acc[1] += c_tri
    kept = [(key, kc) for key, kc in sorted(edges.items()) if not (on_hub[key[0]] and on_hub[key[1]])]
    element_nodes = np.array([key for key, _ in kept], dtype=np.int64)
    element_k = np.array([kc[0] for _, kc in kept])
    element_c = np.array([kc[1] for _, kc in kept])
    element_l0 = np.linalg.norm(pos[element_nodes[:, 1]] - pos[element_nodes[:, 0]], axis=1)
    element_lcr = mem.buckling_coefficient_g * math.pi**2 * mem.thickness_m**2 / (12.0 * element_l0)

    # hub rigid body = hub box + lumped attached particles, about the combined CM
    m_att = particle_mass[attached]
    hub_mass = hub.mass_kg + float(m_att.sum())
    cm = (m_att[:, None] * pos[attached]).sum(axis=0) / hub_mass
    inertia = np.diag(np.asarray(hub.inertia_diag_kg_m2, dtype=float))
    for mass, p in zip(m_att, pos[attached], strict=True):
        inertia += mass * (float(p @ p) * np.eye(3) - np.outer(p, p))
    inertia -= hub_mass * (float(cm @ cm) * np.eye(3) - np.outer(cm, cm))
    offsets = pos[attached] - cm

    return PlantGeometry(
        grid_nodes_per_side=n + 1,
        spacing_m=h,
        rest_positions_body=pos,
        triangles=triangles,
        membrane_mass_kg=membrane_mass,
        wire_mass_kg=wire_mass,
        element_nodes=element_nodes,
        element_stiffness_n_m=element_k,
        element_damping_n_s_m=element_c,
        element_rest_length_m=element_l0,
        element_buckling_length_m=element_lcr,
        dropped_element_count=len(edges) - len(kept),
        wire_nodes=wire_nodes,
        wire_loop=np.array(w_loop, dtype=np.int64),
        wire_stiffness_n_m=wire.youngs_modulus_pa * wire_area / wire_rest,
        wire_rest_length_m=wire_rest,
        joint_nodes=joint_nodes,
        joint_stiffness_n_m_rad=joint_k,
        joint_rest_angle_rad=np.array(j_phi0, dtype=float),
        loop_count=len(wire.loops_m),
        loop_area_m2=np.array(loop_area, dtype=float),
        attached=attached,
        free=free,
        particle_slot=slot,
        hub_mass_kg=hub_mass,
        hub_centre_of_mass_body=cm,
        hub_inertia_kg_m2=inertia,
        attached_offset_body=offsets,
    )
