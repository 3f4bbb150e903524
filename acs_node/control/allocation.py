"""Actuator limits and allocation: u = A⁺ F with the limits always respected (§9.4 defaults).

Input vector: [m_bx, m_by, m_bz, I] (current_mode "common") or [m_bx, m_by, m_bz, I_1..I_4]
("per_loop"). Limits are per-axis MTQ dipole and per-loop current; None = unlimited (the thesis case).
Saturation strategies:
* "resolve" (default): solve the pseudo-inverse, fix every component that violates its bound at the
  bound, re-solve the remaining ones for the residual force, repeat (graceful degradation);
* "scale": scale the unconstrained solution down uniformly so that all bounds hold (keeps direction).
An `offset` (e.g. the feed-forward) is added first; the bounds apply to offset + u.
`row_weights` (optional, one per force row) make it a weighted least squares, min |W (F − A u)|: a row
with a large weight (the spin hold, mode 4) is served first when the inputs cannot serve every row.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ActuatorLimits:
    mtq_dipole_am2: float | None = 1000.0
    loop_current_a: float | None = 5.0
    strategy: str = "resolve"
    rcond: float = 1e-6  # relative singular-value cut-off of the pseudo-inverse

    def bounds(self, n_inputs: int) -> FloatArray:
        b = np.full(n_inputs, np.inf)
        if self.mtq_dipole_am2 is not None:
            b[:3] = float(self.mtq_dipole_am2)
        if self.loop_current_a is not None:
            b[3:] = float(self.loop_current_a)
        return b


@dataclass(frozen=True)
class AllocationResult:
    u: FloatArray  # total command (offset included)
    saturated: bool
    residual: float  # |F − A (u − offset)|


def pinv(a: FloatArray, rcond: float) -> FloatArray:
    """Moore-Penrose pseudo-inverse of a real 2-D `a`: numpy.linalg.pinv's operations in its order (the
    same bits, tests/acs_control/test_pinv.py) without its generality (stacks, complex, rtol), which
    costs more than the SVD itself at these sizes and runs every control step."""
    if not a.size:
        return np.zeros((a.shape[1], a.shape[0]))
    u, s, vt = np.linalg.svd(np.asarray(a, dtype=np.float64), full_matrices=False)
    large = s > rcond * np.max(s)
    s = np.divide(1.0, s, where=large, out=s)
    s[~large] = 0.0
    return vt.T @ (s[:, None] * u.T)


def clip_to_limits(u: ArrayLike, limits: ActuatorLimits) -> tuple[FloatArray, bool]:
    u = np.asarray(u, dtype=float)
    b = limits.bounds(u.size)
    out = np.clip(u, -b, b)
    return out, bool(np.any(np.abs(u) > b * (1 + 1e-12)))


def allocate(
    a: ArrayLike,
    force: ArrayLike,
    limits: ActuatorLimits,
    offset: ArrayLike | None = None,
    row_weights: ArrayLike | None = None,
) -> AllocationResult:
    A = np.asarray(a, dtype=float)
    F = np.asarray(force, dtype=float)
    if row_weights is not None:  # weighted least squares; the residual below is the weighted one
        w = np.asarray(row_weights, dtype=float)
        A, F = A * w[:, None], F * w
    n = A.shape[1]
    off = np.zeros(n) if offset is None else np.asarray(offset, dtype=float)
    off, sat = clip_to_limits(off, limits)
    b = limits.bounds(n)
    lo, hi = -b - off, b - off  # bounds on the feedback part
    du = pinv(A, limits.rcond) @ F
    if np.all(du >= lo - 1e-12) and np.all(du <= hi + 1e-12):
        return AllocationResult(off + du, sat, float(np.linalg.norm(F - A @ du)))
    sat = True
    if limits.strategy == "scale":
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(du > 0, hi / du, np.where(du < 0, lo / du, np.inf))
        s = float(np.clip(np.min(ratio), 0.0, 1.0))
        du = s * du
    else:
        fixed = np.zeros(n, dtype=bool)
        val = np.zeros(n)
        for _ in range(n):
            free = ~fixed
            resid = F - A[:, fixed] @ val[fixed]
            sol = np.zeros(n)
            sol[fixed] = val[fixed]
            sol[free] = pinv(A[:, free], limits.rcond) @ resid if free.any() else 0.0
            viol = free & ((sol < lo) | (sol > hi))
            if not viol.any():
                du = sol
                break
            val[viol] = np.clip(sol[viol], lo[viol], hi[viol])
            fixed |= viol
            du = np.clip(sol, lo, hi)
    du = np.clip(du, lo, hi)  # always respected
    return AllocationResult(off + du, sat, float(np.linalg.norm(F - A @ du)))


def split_command(u: ArrayLike, n_loops: int) -> tuple[FloatArray, FloatArray]:
    """(mtq_dipole_body[3], loop_currents[n_loops]) from the input vector (common or per-loop)."""
    u = np.asarray(u, dtype=float)
    cur = np.full(n_loops, u[3]) if u.size == 4 else u[3:].copy()
    return u[:3].copy(), cur
