"""Spinning equilibrium by Newton-Raphson (thesis §3.4.4, (3-56)-(3-64)).

In the body frame spinning at omega_0 = [0, 0, omega_s] with gravity, EM force and all
perturbations off, every free particle satisfies (3-61):

    f(r) = F_stre(r) + m omega_s^2 [x, y, 0] = 0.

The flat configuration is a solution in z (all forces in-plane), so the unknowns are the in-plane
coordinates of the free particles. The hub-attached particles are held at their rest positions,
which removes the rigid in-plane translation / rotation null space of J (§6.4 recommendation).
The Jacobian is analytic for the axial springs (membrane branch-wise, incl. the buckling plateau,
and wire); the ~1e-2 N m/rad bending springs are omitted from J only (quasi-Newton; their
relative weight is ~1e-6, so convergence stays fast).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from sim_node.plant.forces import KernelModel, structural_forces
from sim_node.plant.geometry import PlantGeometry

FloatArray = NDArray[np.float64]


class EquilibriumError(RuntimeError):
    """Newton-Raphson did not converge to the spinning equilibrium."""


@dataclass(frozen=True)
class SpinningEquilibrium:
    positions_body: FloatArray  # (n_p, 3), hub box centre at origin
    spin_rate_radps: float
    iterations: int
    last_step_m: float  # max |delta r| of the final Newton step
    residual_n: float  # max |f| over free particles at the solution
    strain_min: float  # (l - l0) / l0 over membrane elements
    strain_max: float
    slack_element_count: int  # membrane elements on the buckling plateau


def _axial_jacobian_2d(
    pos: FloatArray,
    nodes: NDArray[np.int64],
    k: FloatArray,
    l0: FloatArray,
    lcr: FloatArray | None,
    dof: NDArray[np.int64],
    jac: FloatArray,
) -> None:
    """Add d(force)/d(position) of axial springs (A-1) to the 2-D free-DOF Jacobian (in place)."""
    for e in range(nodes.shape[0]):
        i, j = int(nodes[e, 0]), int(nodes[e, 1])
        dx = pos[j, :2] - pos[i, :2]
        length = float(np.hypot(dx[0], dx[1]))
        d = dx / length
        stretch = length - l0[e]
        if lcr is None or stretch > -lcr[e]:
            tension, dtension = k[e] * stretch, k[e]
        else:
            tension, dtension = -k[e] * lcr[e], 0.0
        block = dtension * np.outer(d, d) + tension / length * (np.eye(2) - np.outer(d, d))
        # force on i is +tension d: d f_i / d r_j = block, d f_i / d r_i = -block
        for a, sa in ((i, -1.0), (j, 1.0)):
            if dof[a] < 0:
                continue
            ra = 2 * dof[a]
            for b, sb in ((i, -1.0), (j, 1.0)):
                if dof[b] < 0:
                    continue
                rb = 2 * dof[b]
                # f_i = +T d, f_j = -T d
                sign = (-sa) * sb
                jac[ra : ra + 2, rb : rb + 2] += sign * block


def solve_spinning_equilibrium(
    geometry: PlantGeometry,
    model: KernelModel,
    spin_rate_radps: float,
    tolerance_m: float,
    max_iterations: int,
) -> SpinningEquilibrium:
    """Newton-Raphson (3-62)-(3-64) on the free particles' in-plane coordinates."""
    pos = geometry.rest_positions_body.copy()
    vel = np.zeros_like(pos)
    free = geometry.free
    mass = geometry.free_mass_kg
    dof = np.full(geometry.particle_count, -1, dtype=np.int64)
    dof[free] = np.arange(free.size)
    n_dof = 2 * free.size
    omega2 = spin_rate_radps**2

    def residual(p: FloatArray) -> FloatArray:
        frc = np.zeros_like(p)
        structural_forces(p, vel, model, frc, False)
        res = frc[free, :2] + (mass * omega2)[:, None] * p[free, :2]
        out: FloatArray = res.reshape(-1)
        return out

    step = np.inf
    iterations = 0
    for iteration in range(1, max_iterations + 1):
        iterations = iteration
        f = residual(pos)
        jac = np.zeros((n_dof, n_dof))
        _axial_jacobian_2d(
            pos,
            geometry.element_nodes,
            geometry.element_stiffness_n_m,
            geometry.element_rest_length_m,
            geometry.element_buckling_length_m,
            dof,
            jac,
        )
        _axial_jacobian_2d(
            pos, geometry.wire_nodes, geometry.wire_stiffness_n_m, geometry.wire_rest_length_m, None, dof, jac
        )
        jac[np.diag_indices(n_dof)] += np.repeat(mass * omega2, 2)
        delta = np.linalg.solve(jac, -f).reshape(-1, 2)
        pos[free, :2] += delta
        step = float(np.abs(delta).max())
        if step < tolerance_m:
            break
    else:
        raise EquilibriumError(
            f"Newton-Raphson did not converge in {max_iterations} iterations (last step {step:.3e} m)"
        )
    f = residual(pos)
    ends = geometry.element_nodes
    length = np.linalg.norm(pos[ends[:, 1]] - pos[ends[:, 0]], axis=1)
    l0 = geometry.element_rest_length_m
    strain = (length - l0) / l0
    slack = int(np.count_nonzero(length - l0 <= -geometry.element_buckling_length_m))
    return SpinningEquilibrium(
        positions_body=pos,
        spin_rate_radps=spin_rate_radps,
        iterations=iterations,
        last_step_m=step,
        residual_n=float(np.abs(f).max()),
        strain_min=float(strain.min()),
        strain_max=float(strain.max()),
        slack_element_count=slack,
    )
