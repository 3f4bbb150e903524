"""3-vector helpers for the per-step paths.

`cross(a, b)` is numpy's `np.cross` for two 3-vectors, bit for bit (the same products and
differences, each rounded once: a1 b2 − a2 b1, a2 b0 − a0 b2, a0 b1 − a1 b0), at a tenth of its
cost: `np.cross` spends ~8 µs per call on axis handling, which on the lockstep chain and in the
stand-in plant's RK4 (four torque evaluations per sub-step) added up (docs/benchmarks.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray


def cross(a: Any, b: Any) -> NDArray[np.float64]:
    """a × b of two 3-vectors (sequences or arrays of 3 numbers) as a float64 array."""
    a0, a1, a2 = a.tolist() if isinstance(a, np.ndarray) else map(float, a)
    b0, b1, b2 = b.tolist() if isinstance(b, np.ndarray) else map(float, b)
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
