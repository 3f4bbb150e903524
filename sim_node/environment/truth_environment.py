"""The truth environment of a run: which orbit and field models the plant integrates in.

`environment.field_model`:
  dipole_thesis  the thesis's centred aligned dipole (3-28), m_E along +z_in (the thesis's sign)
  dipole         the same dipole with the physical sign (m_E along -z_in: the north magnetic pole
                 of the Earth is a south pole of its dipole)
  igrf           IGRF-14 to degree `igrf_max_degree` (igrf_field.py), Earth-fixed, rotating
`environment.orbit_model`:
  kepler         the thesis's analytic circular orbit with the plant's constants (G M_E, 6371 km)
  j2             point mass + J2 propagated numerically (orbit_j2.py), EGM2008 constants,
                 altitude above the WGS-84 equatorial radius

The dipole models and the Kepler orbit are evaluated analytically inside the compiled plant (the
thesis world, bit for bit as before). IGRF and J2 are tabulated on a grid of GRID_STEP_S and handed to
the plant one grid interval at a time: the orbit as a cubic Hermite segment through the grid
states (error ~ h^4 r'''' / 384 ~ 2e-12 m), the field linear in time between its grid values
(error ~ h^2 B'' / 8 ~ 0.01 nT), evaluated at the reference orbit point (the CM is metres from it:
the field gradient over that is ~1e-6 of B). docs/environment.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from sim_node.environment.igrf_field import MAX_DEGREE, IgrfField, check_validity
from sim_node.environment.orbit_j2 import J2Orbit

FloatArray = NDArray[np.float64]
FIELD_MODELS = ("dipole_thesis", "dipole", "igrf")
ORBIT_MODELS = ("kepler", "j2")
GRID_STEP_S = 0.1
FIELD_CHUNK_STEPS = 1000  # IGRF values computed 100 s ahead in one vectorised call (~0.1 s)


@dataclass(frozen=True)
class EnvironmentSpec:
    field_model: str = "dipole_thesis"
    orbit_model: str = "kepler"
    epoch_utc: str = "2026-03-20T12:00:00"
    igrf_max_degree: int = MAX_DEGREE

    def __post_init__(self) -> None:
        if self.field_model not in FIELD_MODELS:
            raise ValueError(
                f"environment.field_model must be one of {', '.join(FIELD_MODELS)}, got {self.field_model!r}"
            )
        if self.orbit_model not in ORBIT_MODELS:
            raise ValueError(
                f"environment.orbit_model must be one of {', '.join(ORBIT_MODELS)}, got {self.orbit_model!r}"
            )

    @property
    def dipole_sign(self) -> str:
        """The plant's `field.dipole_sign` for the dipole models."""
        return "physical" if self.field_model == "dipole" else "thesis"

    @property
    def tabulated(self) -> bool:
        return self.field_model == "igrf" or self.orbit_model == "j2"


def hermite(
    t: float, t0: float, h: float, r0: FloatArray, v0: FloatArray, r1: FloatArray, v1: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Cubic Hermite position and its derivative through (r0, v0) at t0 and (r1, v1) at t0 + h."""
    s = (t - t0) / h
    s2, s3 = s * s, s * s * s
    r = (2 * s3 - 3 * s2 + 1) * r0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * r1 + (s3 - s2) * h * v1
    v = (
        (6 * s2 - 6 * s) * r0
        + (3 * s2 - 4 * s + 1) * h * v0
        + (-6 * s2 + 6 * s) * r1
        + (3 * s2 - 2 * s) * h * v1
    ) / h
    return r, v


class TruthEnvironment:
    """Grid tables of the reference orbit (J2) and the field (IGRF) for the plant.

    `kepler_orbit(t) -> (r, v)` is the analytic orbit (used for the IGRF positions on a Kepler
    orbit); `r0, v0` start the J2 propagation.
    """

    def __init__(
        self,
        spec: EnvironmentSpec,
        duration_s: float | None,
        kepler_orbit: Callable[[float], tuple[FloatArray, FloatArray]],
        r0_eci: FloatArray,
        v0_eci: FloatArray,
    ) -> None:
        self.spec = spec
        self.step_s = GRID_STEP_S
        self._kepler = kepler_orbit
        self.j2: J2Orbit | None = None
        if spec.orbit_model == "j2":
            self.j2 = J2Orbit(r0_eci, v0_eci, self.step_s)
        self.igrf: IgrfField | None = None
        if spec.field_model == "igrf":
            if duration_s is not None:
                check_validity(spec.epoch_utc, duration_s)
            self.igrf = IgrfField(spec.epoch_utc, spec.igrf_max_degree)
        self._field_chunk = -1
        self._field_values = np.empty((0, 3))

    def grid_index(self, t: float) -> int:
        """k with t_k <= t < t_k+1 (t on the grid within 1e-9 steps counts as t_k)."""
        return math.floor(t / self.step_s + 1e-9)

    def orbit_at_grid(self, k: int) -> tuple[FloatArray, FloatArray]:
        if self.j2 is not None:
            return self.j2.state_at_grid(k)
        r, v = self._kepler(k * self.step_s)
        return np.asarray(r, dtype=float), np.asarray(v, dtype=float)

    def reference_orbit(self, t: float) -> tuple[FloatArray, FloatArray]:
        """Reference orbit point (m, m/s, eci) at any t >= 0 (Hermite between J2 grid states)."""
        if self.j2 is None:
            r, v = self._kepler(t)
            return np.asarray(r, dtype=float), np.asarray(v, dtype=float)
        k = self.grid_index(t)
        r0, v0 = self.j2.state_at_grid(k)
        r1, v1 = self.j2.state_at_grid(k + 1)
        return hermite(t, k * self.step_s, self.step_s, r0, v0, r1, v1)

    def field_at_grid(self, k: int) -> FloatArray:
        """IGRF B (T, eci) at the reference orbit point at t_k."""
        if self.igrf is None:
            raise ValueError("the field is tabulated only for field_model igrf")
        chunk = k // FIELD_CHUNK_STEPS
        if chunk != self._field_chunk:
            ks = np.arange(chunk * FIELD_CHUNK_STEPS, (chunk + 1) * FIELD_CHUNK_STEPS + 1)
            positions = np.array([self.orbit_at_grid(int(j))[0] for j in ks])
            self._field_values = self.igrf.field_eci(ks.astype(float) * self.step_s, positions)
            self._field_chunk = chunk
        out: FloatArray = self._field_values[k - chunk * FIELD_CHUNK_STEPS].copy()
        return out

    def orbit_segment(self, k: int, out: FloatArray) -> None:
        """out[:] = t_k, h, r_k, v_k, r_k+1, v_k+1 (the plant kernel's Hermite segment)."""
        r0, v0 = self.orbit_at_grid(k)
        r1, v1 = self.orbit_at_grid(k + 1)
        out[0], out[1] = k * self.step_s, self.step_s
        out[2:5], out[5:8], out[8:11], out[11:14] = r0, v0, r1, v1

    def field_segment(self, k: int, out: FloatArray) -> None:
        """out[:] = t_k, h, B_k, B_k+1 (the plant kernel's linear field segment)."""
        out[0], out[1] = k * self.step_s, self.step_s
        out[2:5] = self.field_at_grid(k)
        out[5:8] = self.field_at_grid(k + 1)
