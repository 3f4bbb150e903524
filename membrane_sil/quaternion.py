"""Quaternions in ROS order (x, y, z, w), Hamilton product, active rotation.

`q` describing frame B relative to frame A maps B-vectors into A: v_A = q v_B q*.
The Shuster (JPL, scalar-last, passive) convention of the attitude text is converted
at the boundary by `from_shuster`: q_shuster(A->B) is the conjugate of ours.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def multiply(p: ArrayLike, q: ArrayLike) -> FloatArray:
    """Hamilton product p ⊗ q (apply q first, then p)."""
    px, py, pz, pw = np.asarray(p, dtype=float)
    qx, qy, qz, qw = np.asarray(q, dtype=float)
    return np.array(
        [
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz,
        ]
    )


def conjugate(q: ArrayLike) -> FloatArray:
    x, y, z, w = np.asarray(q, dtype=float)
    return np.array([-x, -y, -z, w])


def normalize(q: ArrayLike) -> FloatArray:
    q = np.asarray(q, dtype=float)
    n = float(np.linalg.norm(q))
    if not np.isfinite(n) or n == 0.0:
        raise ValueError(f"cannot normalise quaternion {q}")
    return q / n


def to_matrix(q: ArrayLike) -> FloatArray:
    """Rotation matrix R with v_A = R v_B for q = B relative to A."""
    x, y, z, w = normalize(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def from_matrix(r: ArrayLike) -> FloatArray:
    """Inverse of `to_matrix` (Shepperd's method), w >= 0."""
    m = np.asarray(r, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    out = normalize(q)
    return out if out[3] >= 0 else -out


def rotate(q: ArrayLike, v: ArrayLike) -> FloatArray:
    """v_A = q v_B q* for q = B relative to A."""
    return to_matrix(q) @ np.asarray(v, dtype=float)


def rotate_inverse(q: ArrayLike, v: ArrayLike) -> FloatArray:
    """v_B = q* v_A q."""
    return to_matrix(q).T @ np.asarray(v, dtype=float)


def from_axis_angle(axis: ArrayLike, angle_rad: float) -> FloatArray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    s = np.sin(0.5 * angle_rad)
    return np.array([a[0] * s, a[1] * s, a[2] * s, np.cos(0.5 * angle_rad)])


def from_rotation_vector(phi: ArrayLike) -> FloatArray:
    """Exp map: rotation by |phi| about phi/|phi| (series near zero)."""
    phi = np.asarray(phi, dtype=float)
    angle = float(np.linalg.norm(phi))
    if angle < 1e-8:
        q = np.array([0.5 * phi[0], 0.5 * phi[1], 0.5 * phi[2], 1.0 - angle * angle / 8.0])
        return normalize(q)
    return from_axis_angle(phi / angle, angle)


def to_rotation_vector(q: ArrayLike) -> FloatArray:
    """Log map, angle in [0, pi]."""
    x, y, z, w = normalize(q)
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = np.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return 2.0 * np.array([x, y, z])
    angle = 2.0 * np.arctan2(s, w)
    return angle / s * np.array([x, y, z])


def angle_between(p: ArrayLike, q: ArrayLike) -> float:
    """Smallest rotation angle (rad) taking p to q."""
    d = abs(float(np.dot(normalize(p), normalize(q))))
    return 2.0 * float(np.arccos(min(1.0, d)))


def from_shuster(q_shuster: ArrayLike) -> FloatArray:
    """Shuster/JPL scalar-last passive q(A->B) -> ours (B relative to A)."""
    return conjugate(q_shuster)
