"""Numerically propagated J2 orbit of the reference point (truth, `environment.orbit_model: j2`).

    r'' = -GM r / |r|^3 + a_J2(r),
    a_J2 = -(3/2) J2 GM R^2 / |r|^5 [x (1 - 5 z^2/|r|^2), y (1 - 5 z^2/|r|^2), z (3 - 5 z^2/|r|^2)]

(Vallado 4th ed., eq. 8-31), z along the eci pole (the mean pole of date, docs/environment.md).
Classical fixed-step RK4 on the environment grid (0.1 s): the local error (n h)^5 a / 120 is
~1e-13 m, far below anything the plant resolves. The scenario's orbit elements are osculating
at t = 0 (a circular state: |v| = sqrt(GM / a) along-track); J2 then makes the radius oscillate by
~10 km twice per orbit and turns the node at dOmega/dt = -(3/2) n J2 (R/a)^2 cos i.
Deterministic: the same grid step and initial state give the same floats.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from sim_node.environment.constants import GM_EARTH_M3PS2, J2_EARTH, J2_REFERENCE_RADIUS_M

FloatArray = NDArray[np.float64]


def j2_acceleration(
    r: FloatArray, gm: float = GM_EARTH_M3PS2, j2: float = J2_EARTH, radius_m: float = J2_REFERENCE_RADIUS_M
) -> FloatArray:
    """Point mass + J2 gravitational acceleration (m/s^2, eci) at r (m, eci)."""
    x, y, z = float(r[0]), float(r[1]), float(r[2])
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    k = gm / (r2 * rn)
    z2 = 5.0 * z * z / r2
    c = 1.5 * j2 * gm * radius_m * radius_m / (r2 * r2 * rn)
    return np.array([-k * x - c * x * (1.0 - z2), -k * y - c * y * (1.0 - z2), -k * z - c * z * (3.0 - z2)])


class J2Orbit:
    """The reference orbit point on a fixed grid t_k = k h, extended on demand (RK4 on the grid)."""

    def __init__(
        self, r0_eci: FloatArray, v0_eci: FloatArray, step_s: float, gm: float = GM_EARTH_M3PS2
    ) -> None:
        if not step_s > 0.0:
            raise ValueError(f"orbit grid step must be > 0, got {step_s}")
        self.step_s = float(step_s)
        self.gm = float(gm)
        self._states = np.empty((1024, 6))  # row k: r, v at t_k (grown by doubling)
        self._states[0, :3] = np.asarray(r0_eci, dtype=float)
        self._states[0, 3:] = np.asarray(v0_eci, dtype=float)
        self._count = 1

    def _acceleration(self, r: FloatArray) -> FloatArray:
        return j2_acceleration(r, self.gm)

    def _extend_to(self, k: int) -> None:
        h = self.step_s
        if k >= self._states.shape[0]:
            grown = np.empty((max(2 * self._states.shape[0], k + 1), 6))
            grown[: self._count] = self._states[: self._count]
            self._states = grown
        while self._count <= k:
            r, v = self._states[self._count - 1, :3], self._states[self._count - 1, 3:]
            a1 = self._acceleration(r)
            r2, v2 = r + 0.5 * h * v, v + 0.5 * h * a1
            a2 = self._acceleration(r2)
            r3, v3 = r + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = self._acceleration(r3)
            r4, v4 = r + h * v3, v + h * a3
            a4 = self._acceleration(r4)
            self._states[self._count, :3] = r + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4)
            self._states[self._count, 3:] = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            self._count += 1

    def state_at_grid(self, k: int) -> tuple[FloatArray, FloatArray]:
        """(r, v) at t = k h (m, m/s, eci)."""
        if k < 0:
            raise ValueError(f"grid index must be >= 0, got {k}")
        self._extend_to(k)
        row = self._states[k]
        return row[:3].copy(), row[3:].copy()
