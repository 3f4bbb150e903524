"""Orbit knowledge from GPS fixes: hold the last fix and propagate two-body motion from it (RK4).

    r'' = -mu r / |r|^3,   mu = G M_E = 6.67e-11 * 5.97e24 = 3.98199e14 m^3/s^2 (thesis; ~3.982e14)

`position_velocity(t_ns)` integrates from the last fix epoch to t with fixed RK4 steps of at most
`step_s` (forward or backward in time). Queries moving forward from the previous query continue from
the cached state, so the 0.1 s control-step queries cost one short RK4 step each. No fix yet, or the
last fix older than `max_age_s`, makes the knowledge invalid (position_velocity returns None).
A fix is not filtered (the 10 m GPS noise is far below what the dipole field model can resolve).

**Consistency gate.** A fix farther from the propagated orbit than

    g(Δt) = gate_m + gate_velocity_mps Δt + ½ gate_accel_mps2 Δt²     (Δt: age of the held fix)

is rejected (`rejections`, `last_rejection`): position noise of both fixes, the held fix's velocity
error, and the acceleration two-body leaves out (J2 at 1000 km: 3/2 J2 μ R²/r⁴ = 8.9e-3 m/s²; against
the J2 truth the propagation was 3873 m off after a 660 s gap, ½at² with a = 0.0178 m/s²). After
`max_rejections` consecutive rejections the fix is taken anyway: the receiver is believed against a
propagation that may itself have started from a bad fix.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def _accel(r: FloatArray, mu: float) -> FloatArray:
    n2 = float(r @ r)
    return -mu / (n2 * math.sqrt(n2)) * r


def rk4_two_body(
    r: FloatArray, v: FloatArray, dt: float, mu: float, step_s: float
) -> tuple[FloatArray, FloatArray]:
    """Propagate (r, v) by dt (s, either sign) with RK4 steps of at most step_s."""
    if dt == 0.0:
        return r.copy(), v.copy()
    n = max(1, math.ceil(abs(dt) / step_s))
    h = dt / n
    for _ in range(n):
        a1 = _accel(r, mu)
        r2, v2 = r + 0.5 * h * v, v + 0.5 * h * a1
        a2 = _accel(r2, mu)
        r3, v3 = r + 0.5 * h * v2, v + 0.5 * h * a2
        a3 = _accel(r3, mu)
        r4, v4 = r + h * v3, v + h * a3
        a4 = _accel(r4, mu)
        r = r + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
        v = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return r, v


class OrbitKnowledge:
    def __init__(
        self,
        mu: float = 3.98199e14,
        step_s: float = 5.0,
        max_age_s: float = 86400.0,
        gate_m: float = 0.0,
        gate_velocity_mps: float = 0.0,
        gate_accel_mps2: float = 0.0,
        max_rejections: int = 0,
    ) -> None:
        """gate_m = 0: no consistency gate."""
        self.mu = float(mu)
        self.step_s = float(step_s)
        self.max_age_ns = round(1e9 * float(max_age_s))
        self.gate = (float(gate_m), float(gate_velocity_mps), float(gate_accel_mps2))
        self.max_rejections = int(max_rejections)
        self.rejections = 0  # fixes rejected so far
        self.consecutive_rejections = 0
        self.last_rejection = ""  # why the newest fix was rejected ("" if it was accepted)
        self._fix: tuple[int, FloatArray, FloatArray] | None = None
        self._cache: tuple[int, FloatArray, FloatArray] | None = None

    @property
    def valid(self) -> bool:
        return self._fix is not None

    @property
    def last_fix_ns(self) -> int | None:
        return None if self._fix is None else self._fix[0]

    def gps(self, t_ns: int, r_eci: ArrayLike, v_eci: ArrayLike, fix: bool) -> None:
        """Take a fix (ignored when fix is False or not finite, or older than the held one)."""
        if not fix:
            return
        r = np.array(r_eci, dtype=float)
        v = np.array(v_eci, dtype=float)
        if r.shape != (3,) or v.shape != (3,) or not (np.all(np.isfinite(r)) and np.all(np.isfinite(v))):
            return
        if float(r @ r) <= 0.0 or (self._fix is not None and t_ns < self._fix[0]):
            return
        self.last_rejection = ""
        if self.gate[0] > 0.0 and self._fix is not None:
            predicted = self.position_velocity(int(t_ns))
            if predicted is not None:
                dt = 1e-9 * (t_ns - self._fix[0])
                bound = self.gate[0] + self.gate[1] * dt + 0.5 * self.gate[2] * dt * dt
                miss = float(np.linalg.norm(r - predicted[0]))
                if miss > bound and self.consecutive_rejections < self.max_rejections:
                    self.rejections += 1
                    self.consecutive_rejections += 1
                    self.last_rejection = (
                        f"fix rejected: {miss:.0f} m from the propagated orbit (gate {bound:.0f} m)"
                    )
                    return
        self.consecutive_rejections = 0
        self._fix = (int(t_ns), r, v)
        self._cache = self._fix

    def position_velocity(self, t_ns: int) -> tuple[FloatArray, FloatArray] | None:
        """(r, v) in eci at t, or None without valid knowledge."""
        if self._fix is None or abs(t_ns - self._fix[0]) > self.max_age_ns:
            return None
        t0, r0, v0 = self._fix
        c = self._cache
        if c is not None and t0 <= c[0] <= t_ns:
            t0, r0, v0 = c
        r, v = rk4_two_body(r0, v0, 1e-9 * (t_ns - t0), self.mu, self.step_s)
        self._cache = (int(t_ns), r, v)
        return r, v
