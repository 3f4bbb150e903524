"""STAND-IN estimator and controllers for the foundation (issue 2); issue 4 replaces them.

- estimate: the latest star-tracker quaternion propagated with the latest gyro rate (no filter);
- SAFE: B-dot, m = -k dB/dt (body), wire currents off;
- NOMINAL / MANEUVER: a PD law on the spin-axis error, realised by the MTQ alone through
  m = (B x tau) / |B|^2 (the component of tau along B cannot be produced).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from membrane_sil import quaternion as Q

FloatArray = NDArray[np.float64]


class StandinEstimator:
    def __init__(self) -> None:
        self.q: FloatArray | None = None
        self.t_ns = 0
        self.rate = np.zeros(3)

    @property
    def valid(self) -> bool:
        return self.q is not None

    def star_tracker(self, t_ns: int, q: FloatArray) -> None:
        self.q, self.t_ns = Q.normalize(q), t_ns

    def gyro(self, t_ns: int, rate: FloatArray) -> None:
        if self.q is not None and t_ns > self.t_ns:
            self.q = Q.normalize(
                Q.multiply(self.q, Q.from_rotation_vector(self.rate * (t_ns - self.t_ns) * 1e-9))
            )
            self.t_ns = t_ns
        self.rate = np.asarray(rate, dtype=float)


def bdot(b_now: FloatArray, b_prev: FloatArray | None, dt_s: float, gain: float) -> FloatArray:
    if b_prev is None or dt_s <= 0:
        return np.zeros(3)
    return -gain * (b_now - b_prev) / dt_s


def spin_axis_pd(
    q_body_eci: FloatArray,
    rate_body: FloatArray,
    target_eci: FloatArray,
    b_body: FloatArray,
    kp: float,
    kd: float,
) -> FloatArray:
    """MTQ dipole (body) moving the spin axis (body z) toward `target_eci`.

    For a spinner dH/dt = tau, so the torque points along the part of the target direction
    perpendicular to the spin axis (kp, N m); -kd * transverse rate damps nutation (N m s).
    """
    target_body = Q.rotate_inverse(q_body_eci, target_eci)
    z = np.array([0.0, 0.0, 1.0])
    target_perp = target_body - float(target_body @ z) * z
    transverse = np.array([rate_body[0], rate_body[1], 0.0])
    tau = kp * target_perp - kd * transverse
    b2 = float(b_body @ b_body)
    if b2 == 0.0:
        return np.zeros(3)
    return np.cross(b_body, tau) / b2


def saturate(v: FloatArray, limit: float) -> tuple[FloatArray, bool]:
    """Scale the vector so every component is within +-limit (keeps its direction)."""
    peak = float(np.max(np.abs(v))) if v.size else 0.0
    if peak <= limit:
        return v, False
    return v * (limit / peak), True
