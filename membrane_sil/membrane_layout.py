"""Particle order of the membrane, shared by the plant, the camera model and the analysis.

221 particles for a 10-cell grid (thesis §3.2):
* grid node (i, j), i, j = 0..n: index i (n + 1) + j at x = -L/2 + j h, y = -L/2 + i h
  (thesis P_{i+1,j+1}; index 0 is the membrane corner P_{1,1} at (-L/2, -L/2));
* cell centre (i, j), i, j = 0..n-1: index (n + 1)^2 + i n + j at the cell's centre.
Design positions lie in the body x-y plane (z = 0), body origin at the system CM.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def design_positions(cells: int = 10, size_m: float = 15.0) -> FloatArray:
    """(particle_count, 3) undeformed flat positions, body axes."""
    h = size_m / cells
    g = -0.5 * size_m + h * np.arange(cells + 1)
    c = 0.5 * (g[:-1] + g[1:])
    nodes = [(g[j], g[i], 0.0) for i in range(cells + 1) for j in range(cells + 1)]
    centres = [(c[j], c[i], 0.0) for i in range(cells) for j in range(cells)]
    return np.array(nodes + centres, dtype=float)


def particle_count(cells: int = 10) -> int:
    return (cells + 1) ** 2 + cells**2


def corner_indices(cells: int = 10) -> IntArray:
    """The four membrane corners: P_{1,1}, P_{1,n+1}, P_{n+1,1}, P_{n+1,n+1}."""
    n = cells + 1
    return np.array([0, n - 1, n * (n - 1), n * n - 1], dtype=np.int64)


def edge_indices(cells: int = 10) -> IntArray:
    """Grid nodes on the membrane's outer edge (what a hub camera sees), in index order."""
    n = cells + 1
    return np.array([i * n + j for i in range(n) for j in range(n) if i in (0, n - 1) or j in (0, n - 1)])
