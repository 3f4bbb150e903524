"""Spacecraft magnetic fields seen by the magnetometer: the MTQ dipole and the membrane wire loops.

* **MTQ** (point dipole m = `mtq_dipole_applied`, A m², at `mtq_position_body_m`), at the magnetometer
  position p (body axes), r = p − p_mtq:

      B_mtq = μ0/(4π) · (3 r̂ (r̂ · m) − m) / |r|³

* **Wire loops**, current I_ℓ (A, positive = counter-clockwise seen from +z_b = loop dipole along +z_b),
  one of three models (`loop_model`):
  * `biot_savart` (default): each loop is the rectangle (x_min, y_min, x_max, y_max) of `loops_m` in the
    membrane plane z_b = 0 (the plant's layout A, docs/plant.md), flat and undeformed; the field of each
    straight side from A to B at P (a = A − P, b = B − P) is exact:

        B = μ0 I/(4π) · (a × b) (|a| + |b|) / (|a| |b| (|a| |b| + a · b))

    Needed near the hub, where the magnetometer is within a loop size of the wires.
  * `dipole`: each loop is a point dipole I_ℓ A_ℓ ẑ_b at its rectangle's centre (valid only far away,
    |r| ≫ loop size; at the hub it is wrong by a factor of several — for comparison only).
  * `matrix`: B_loops = Σ_ℓ I_ℓ c_ℓ with c_ℓ the rows of `loop_coefficients_t_per_a` (T/A, body axes),
    e.g. measured in a ground calibration (the S2E style linear interference model).
  * `off`: no loop field.

The sum is linear in the actuator commands, so switching the MTQ and the loops off while the magnetometer
samples removes it exactly (the flight-software sampling strategy this model lets one test).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
MU0 = 4.0e-7 * math.pi  # H/m (the plant's vacuum_permeability)
LOOP_MODELS = ("biot_savart", "dipole", "matrix", "off")


def dipole_field(m: ArrayLike, r: ArrayLike) -> FloatArray:
    """Field (T) of a point dipole m (A m²) at offset r (m) from it."""
    m, r = np.asarray(m, dtype=float), np.asarray(r, dtype=float)
    d = float(np.linalg.norm(r))
    if d == 0.0:
        raise ValueError("dipole field evaluated at the dipole itself")
    u = r / d
    return MU0 / (4.0 * math.pi) * (3.0 * u * float(u @ m) - m) / d**3


def segment_field(a_pt: FloatArray, b_pt: FloatArray, p: FloatArray, current: float = 1.0) -> FloatArray:
    """Field (T) at p of a straight wire from a_pt to b_pt carrying `current` (A) (exact Biot–Savart)."""
    a, b = a_pt - p, b_pt - p
    na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
    den = na * nb * (na * nb + float(a @ b))
    if den <= 1e-30:
        raise ValueError("field evaluated on the wire")
    return MU0 * current / (4.0 * math.pi) * np.cross(a, b) * (na + nb) / den


def rectangle_corners(rect: ArrayLike) -> FloatArray:
    """Counter-clockwise (seen from +z) corners of (x_min, y_min, x_max, y_max) at z = 0: (4, 3)."""
    x0, y0, x1, y1 = (float(v) for v in np.asarray(rect, dtype=float).ravel())
    return np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])


def loop_field_per_amp(rect: ArrayLike, p: ArrayLike) -> FloatArray:
    """Field (T/A) at p of the rectangular loop `rect`, positive current counter-clockwise from +z."""
    c = rectangle_corners(rect)
    p = np.asarray(p, dtype=float)
    return sum((segment_field(c[k], c[(k + 1) % 4], p) for k in range(4)), np.zeros(3))


class Interference:
    """B_sc = B_mtq + B_loops at the magnetometer (body axes, T); linear in the commands."""

    def __init__(
        self,
        position_body_m: FloatArray,
        mtq_position_body_m: FloatArray,
        mtq_interference: bool,
        loop_model: str,
        loops_m: list[list[float]],
        loop_coefficients_t_per_a: list[list[float]],
    ) -> None:
        if loop_model not in LOOP_MODELS:
            raise ValueError(f"magnetometer.loop_model must be one of {', '.join(LOOP_MODELS)}")
        self.p = np.asarray(position_body_m, dtype=float)
        self.r_mtq = self.p - np.asarray(mtq_position_body_m, dtype=float)
        self.mtq = bool(mtq_interference)
        if self.mtq and float(np.linalg.norm(self.r_mtq)) == 0.0:
            raise ValueError("magnetometer.position_body_m coincides with mtq_position_body_m")
        rects = np.asarray(loops_m, dtype=float).reshape(-1, 4)
        if loop_model == "biot_savart":
            self.coeff = np.array([loop_field_per_amp(r, self.p) for r in rects])
        elif loop_model == "dipole":
            rows = []
            for x0, y0, x1, y1 in rects:
                area, centre = (x1 - x0) * (y1 - y0), np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0])
                rows.append(dipole_field([0.0, 0.0, area], self.p - centre))
            self.coeff = np.array(rows)
        elif loop_model == "matrix":
            self.coeff = np.asarray(loop_coefficients_t_per_a, dtype=float).reshape(-1, 3)
        else:
            self.coeff = np.zeros((len(rects), 3))
        self.model = loop_model

    def field(self, mtq_dipole_body: ArrayLike, loop_currents: ArrayLike) -> FloatArray:
        """Spacecraft field (T, body axes) at the magnetometer for the applied commands."""
        b = dipole_field(mtq_dipole_body, self.r_mtq) if self.mtq else np.zeros(3)
        i = np.asarray(loop_currents, dtype=float).ravel()
        if self.model != "off" and i.size:
            if i.size != self.coeff.shape[0]:
                n_model = self.coeff.shape[0]
                raise ValueError(
                    f"{i.size} loop currents but the magnetometer interference has {n_model} loops"
                )
            b = b + i @ self.coeff
        return b
