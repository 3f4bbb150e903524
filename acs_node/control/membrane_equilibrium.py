"""Spinning equilibrium of the FSW's membrane model (thesis (3-56)–(3-64)).

In-plane linear solve (3-61) on the free particles, the hub nodes fixed:

    K_ip u = m ω_s² r + plateau forces

with a tension-only active set: an element whose elongation (r_j − r_i)·(u_j − u_i)/l0 is below
−l_cr is slack and carries the constant buckling plateau force k l_cr instead of its stiffness; the
set is iterated (at most 20 times) until it no longer changes. The positions are then referred to the
system CM (hub, incl. its lumped nodes, at the origin), and the element tensions evaluated there:
T = k (l − l0) for a taut element, −k l_cr for a slack one.

Assumptions: small in-plane displacements (linear in u, the stiffness of the design geometry), no
out-of-plane equilibrium deflection (z = 0), the spin ω_s about the design normal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acs_node.control.membrane_geometry import Element

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class SpinningEquilibrium:
    positions: FloatArray  # (221, 3) from the system CM, body axes
    tensions: FloatArray  # (n_elements,) N
    slack: NDArray[np.bool_]  # (n_elements,) on the buckling plateau


def solve_equilibrium(
    design: FloatArray,
    masses: FloatArray,
    free_nodes: IntArray,
    hub_mass: float,
    elements: list[Element],
    spin_rate: float,
) -> SpinningEquilibrium:
    """In-plane spinning equilibrium (3-61): K_ip u = m ω² r + plateau forces, active set on slack."""
    x0 = design.copy()
    free = free_nodes
    pos = {int(k): r for r, k in enumerate(free)}
    nf = len(free)
    w2 = spin_rate**2
    slack = np.zeros(len(elements), dtype=bool)
    u = np.zeros((len(x0), 2))
    for _ in range(20):
        kmat = np.zeros((2 * nf, 2 * nf))
        rhs = np.zeros(2 * nf)
        for r, k in enumerate(free):
            rhs[2 * r : 2 * r + 2] = masses[k] * w2 * x0[k, :2]
        for e, el in zip(range(len(elements)), elements, strict=True):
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
                for el in elements
            ]
        )
        if np.array_equal(new_slack, slack):
            break
        slack = new_slack
    eq = x0.copy()
    eq[:, :2] += u
    fm = masses[free_nodes]
    total = hub_mass + float(fm.sum())
    cm = (fm @ eq[free_nodes]) / total  # hub (incl. lumped nodes) centred at the origin
    equilibrium = eq - cm
    tens = np.zeros(len(elements))
    for e, el in enumerate(elements):
        le = float(np.linalg.norm(equilibrium[el.j] - equilibrium[el.i]))
        tens[e] = -el.k * el.l_cr if slack[e] else el.k * (le - el.l0)
    return SpinningEquilibrium(equilibrium, tens, slack)
