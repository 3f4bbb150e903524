"""Frames from orbit knowledge (thesis §3.1–3.2): orbit plane, LVLH, and the 3-1-2 Euler angles."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from membrane_sil.vec3 import cross as cross3

FloatArray = NDArray[np.float64]


def orbit_elements(r_eci: ArrayLike, v_eci: ArrayLike) -> tuple[float, float, FloatArray]:
    """(mean motion n_o = |h|/r², inclination i_o, unit orbit normal) of the osculating circular orbit."""
    r, v = np.asarray(r_eci, dtype=float), np.asarray(v_eci, dtype=float)
    h = cross3(r, v)
    hn = float(np.linalg.norm(h))
    rn = float(np.linalg.norm(r))
    return hn / rn**2, float(np.arccos(np.clip(h[2] / hn, -1.0, 1.0))), h / hn


def orbit_plane_axes(r_eci: ArrayLike, v_eci: ArrayLike) -> FloatArray:
    """Rows = x_o (ascending node), y_o, z_o (orbit normal) in eci, i.e. C_io (3-1)."""
    _, _, z = orbit_elements(r_eci, v_eci)
    x = cross3([0.0, 0.0, 1.0], z)
    if np.linalg.norm(x) < 1e-9:  # equatorial: node undefined, use x_in
        x = np.array([1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    return np.vstack([x, cross3(z, x), z])


def lvlh_axes(r_eci: ArrayLike, v_eci: ArrayLike) -> FloatArray:
    """Rows = x_h (orbit normal), y_h, z_h (nadir) in eci, the thesis's LVLH order (3-2)."""
    r = np.asarray(r_eci, dtype=float)
    _, _, xh = orbit_elements(r_eci, v_eci)
    zh = -r / np.linalg.norm(r)
    return np.vstack([xh, cross3(zh, xh), zh])


def euler_312(c_ref_body: ArrayLike) -> FloatArray:
    """3-1-2 angles [α1, α2, α3] of C (ref -> body) = R2(α2) R1(α1) R3(α3) (thesis (3-41))."""
    c = np.asarray(c_ref_body, dtype=float)
    return np.array(
        [np.arcsin(np.clip(c[1, 2], -1.0, 1.0)), np.arctan2(-c[0, 2], c[2, 2]), np.arctan2(-c[1, 0], c[1, 1])]
    )
