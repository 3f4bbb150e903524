"""Divergence monitor: windowed NIS against a chi-square bound, plus a run of gated-out measurements.

Over the last N accepted updates of one measurement type (d dof each) the NIS sum is chi-square with
N d dof if the filter is consistent. It trips when the sum exceeds the `probability` quantile of
chi2(N d) (Wilson–Hilferty approximation, within 1 % of the exact quantile for N d >= 30), or when
`max_rejections` consecutive measurements were rejected by the single-measurement gate.
"""

from __future__ import annotations

import math
from collections import deque
from statistics import NormalDist


def chi2_quantile(p: float, dof: int) -> float:
    """Wilson–Hilferty approximation of the chi-square quantile."""
    z = NormalDist().inv_cdf(p)
    k = float(dof)
    return k * (1.0 - 2.0 / (9.0 * k) + z * math.sqrt(2.0 / (9.0 * k))) ** 3


class NisMonitor:
    def __init__(self, dof: int, window: int, probability: float, max_rejections: int) -> None:
        self.dof = int(dof)
        self.window = int(window)
        self.bound = chi2_quantile(probability, self.dof * self.window)
        self.max_rejections = int(max_rejections)
        self._nis: deque[float] = deque(maxlen=self.window)
        self._sum = 0.0
        self.rejections = 0

    def clear(self) -> None:
        self._nis.clear()
        self._sum = 0.0
        self.rejections = 0

    @property
    def window_sum(self) -> float:
        return self._sum

    def add(self, nis: float, accepted: bool) -> bool:
        """Record one update; True when the monitor trips."""
        if not accepted:
            self.rejections += 1
            return self.rejections >= self.max_rejections
        self.rejections = 0
        if len(self._nis) == self.window:
            self._sum -= self._nis[0]
        self._nis.append(nis)
        self._sum += nis
        return len(self._nis) == self.window and self._sum > self.bound
