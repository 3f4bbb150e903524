"""Structured layout of the membrane line elements for the vectorised force kernel (docs/plant.md §10).

The membrane's 592 line elements are the sides of an n x n grid of cells and the four
centre-to-corner diagonals of every cell (geometry.py). In the particle numbering grid node (a, b)
is a (n + 1) + b and cell centre (a, b) is (n + 1)^2 + a n + b. On **planes** that pad each row of
centres to n + 1 entries, centre (a, b) sits at (n + 1)^2 + a (n + 1) + b, so every element family
is one run "i = i0 + t, j = j0 + t" with a constant offset:

    grid sides along b    i = g,          j = g + 1        g in [0, (n + 1)^2 - 1)
    grid sides along a    i = g,          j = g + n + 1    g in [0, n (n + 1))
    diagonals             i = g + o,      j = C0 + g       o in {0, 1, n + 1, n + 2}, g in [0, n (n + 1))

(C0 = (n + 1)^2.) Slots that are not elements (the row wrap-around, the padding column, elements
removed because both nodes are on the hub) get k = c = l_cr = 0, so their force is exactly zero;
the padding centres sit at a fixed point 1 km away so that no slot has zero length. A run is a
unit-stride loop without gathers or scatters, which the compiler vectorises; the force sums
differ from the per-element loop only in summation order (rounding).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

PADDING_POSITION_M = 1.0e3  # where the padding centres sit (any point away from the membrane)


@dataclass(frozen=True)
class MembraneStencil:
    plane_of: IntArray  # (n_p,) plane index of every particle
    plane_count: int
    runs: NDArray[np.uint64]  # (n_runs, 4): i0, j0, length, first slot (unsigned, see forces.py)
    stiffness: FloatArray  # (n_slots,) k of each slot, 0 where the slot is not an element
    damping: FloatArray
    rest_length: FloatArray
    buckling_length: FloatArray
    element_slot: IntArray  # (n_e,) slot of each element of element_nodes


def build_membrane_stencil(
    cells_per_side: int,
    particle_count: int,
    element_nodes: IntArray,
    stiffness: FloatArray,
    damping: FloatArray,
    rest_length: FloatArray,
    buckling_length: FloatArray,
) -> MembraneStencil:
    """Map the element list onto the runs; raises ValueError if an element is not on the stencil."""
    n = int(cells_per_side)
    n_grid = (n + 1) ** 2
    if particle_count != n_grid + n * n:
        raise ValueError(f"{particle_count} particles is not an {n} x {n} grid with centres")
    plane_of = np.arange(particle_count, dtype=np.int64)
    centre = np.arange(n * n)
    plane_of[n_grid:] = n_grid + (centre // n) * (n + 1) + centre % n
    plane_count = n_grid + n * (n + 1)
    row = n * (n + 1)
    run_defs = [(0, 1, n_grid - 1), (0, n + 1, row)]
    run_defs += [(o, n_grid, row) for o in (0, 1, n + 1, n + 2)]
    runs = np.zeros((len(run_defs), 4), dtype=np.int64)
    slot_of_pair: dict[tuple[int, int], int] = {}
    first = 0
    for r, (i0, j0, length) in enumerate(run_defs):
        runs[r] = (i0, j0, length, first)
        for t in range(length):
            slot_of_pair.setdefault((min(i0 + t, j0 + t), max(i0 + t, j0 + t)), first + t)
        first += length
    n_slots = first
    element_slot = np.empty(element_nodes.shape[0], dtype=np.int64)
    for e, (i, j) in enumerate(element_nodes):
        qi, qj = int(plane_of[i]), int(plane_of[j])
        slot = slot_of_pair.get((min(qi, qj), max(qi, qj)))
        if slot is None:
            raise ValueError(f"membrane element {e} ({i}, {j}) is not on the structured stencil")
        element_slot[e] = slot
    if np.unique(element_slot).size != element_slot.size:
        raise ValueError("two membrane elements share a stencil slot")
    out = {}
    for name, values in (
        ("stiffness", stiffness),
        ("damping", damping),
        ("rest_length", rest_length),
        ("buckling_length", buckling_length),
    ):
        arr = np.zeros(n_slots)
        arr[element_slot] = values
        out[name] = arr
    out["rest_length"][out["stiffness"] == 0.0] = 1.0  # any finite value: k = 0 there
    return MembraneStencil(
        plane_of=plane_of,
        plane_count=plane_count,
        runs=runs.astype(np.uint64),
        stiffness=out["stiffness"],
        damping=out["damping"],
        rest_length=out["rest_length"],
        buckling_length=out["buckling_length"],
        element_slot=element_slot,
    )


def work_planes(stencil: MembraneStencil) -> FloatArray:
    """Scratch (9, plane_count): x y z, vx vy vz, fx fy fz; padding centres at a fixed far point."""
    planes = np.zeros((9, stencil.plane_count))
    padding = np.setdiff1d(np.arange(stencil.plane_count), stencil.plane_of)
    planes[0:3, padding] = PADDING_POSITION_M
    return planes
