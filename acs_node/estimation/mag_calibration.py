"""In-flight magnetometer bias calibration: low-pass the body-frame residual while the attitude is known.

    b̂_mag ← b̂_mag + (Δt/τ) (r − b̂_mag),   r = b_m − R(q̂)ᵀ B_model(r_gps)

learned only while the attitude is star-tracker-quality (attitude 1σ below `max_attitude_sigma_rad`),
so the hard-iron bias, the mean spacecraft field and the mean field-model error are removed before the
magnetometer has to carry the attitude alone (star-tracker outage). With the 0.1 rad/s spin the
field turns about body z every 63 s, so the misalignment/scale-factor errors average out of b̂_mag
over τ >> 63 s and stay in the filter's magnetometer sigma.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class MagBiasCalibration:
    def __init__(self, time_constant_s: float, max_attitude_sigma_rad: float, enabled: bool = True) -> None:
        self.tau = float(time_constant_s)
        self.max_sigma = float(max_attitude_sigma_rad)
        self.enabled = bool(enabled)
        self.bias = np.zeros(3)
        self.samples = 0
        self._last_ns: int | None = None

    def learn(self, t_ns: int, residual: FloatArray, attitude_sigma_rad: float) -> None:
        if not self.enabled or attitude_sigma_rad > self.max_sigma:
            self._last_ns = None
            return
        dt = 0.0 if self._last_ns is None else 1e-9 * (t_ns - self._last_ns)
        gain = max(min(1.0, dt / self.tau), 1.0 / (self.samples + 1))  # running mean, then exponential
        self.bias += gain * (residual - self.bias)
        self.samples += 1
        self._last_ns = t_ns
