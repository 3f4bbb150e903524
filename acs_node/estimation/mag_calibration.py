"""In-flight magnetometer calibration against the star-tracker attitude, and the spacecraft-field model.

Measurement model (sensor errors of sensors_node: hard iron + thermal drift c, scale factor and triad
misalignment in E, both body-fixed; ε white noise + quantisation):

    b_m = (I + E) b + c + ε,    b = R(q̂)ᵀ B_model(r_gps)   (predicted body field)

Per sensor axis j the unknowns x_j = [E_j1, E_j2, E_j3, c_j] enter linearly with the regressor
h = [b; 1], the same for all three axes. With identical priors and noise the three axes share one 4×4
covariance P_c, so the estimator is a Kalman filter on X = [x_1 x_2 x_3] (4×3) with one P_c:

    time update   P_c[3,3] += σ_w² Δt                       (c: the drift's random walk)
    measurement   s = hᵀ P_c h + r,  k = P_c h / s,  X ← X + k (y − Xᵀ h)ᵀ,  P_c ← P_c − k hᵀ P_c,
                  y = b_m − b,  r = σ_c² + |b|² σ_att²       (σ_att: the filter's attitude 1σ)

Learning only while the star tracker is active (an accepted tracker update within the estimator's
`star_tracker_timeout_s`) and the attitude 1σ is below `max_attitude_sigma_rad`: the calibration is
relative to the tracker frame, which is what the filter estimates. While the magnetometer carries the
attitude alone its own residual would be absorbed (at i = 0 a body-z bias and a tilt about the
along-track axis are the same signal), so it is frozen. Model `bias` estimates c only (E = 0, the
earlier low-pass bias), `off` nothing. Parts of E that the geometry never excites (the response to a
body-z field when the field stays in the spin plane) keep their prior: `error_variance` stays honest.

Corrected sample for the filter: b_c = (I + E)⁻¹ (b_m − c). Its remaining calibration error for the
predicted field b has the per-axis variance hᵀ P_c h (`error_variance`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
MODELS = ("affine", "bias", "off")


class MagCalibration:
    def __init__(
        self,
        model: str,
        prior_linear_sigma: float,
        prior_bias_sigma_t: float,
        noise_t: float,
        bias_random_walk_t_rts: float,
        max_attitude_sigma_rad: float,
    ) -> None:
        if model not in MODELS:
            raise ValueError(f"estimator.mag_calibration must be one of {', '.join(MODELS)}, got {model!r}")
        self.model = model
        self.enabled = model != "off"
        self.r0 = float(noise_t) ** 2
        self.q_c = float(bias_random_walk_t_rts) ** 2
        self.max_sigma = float(max_attitude_sigma_rad)
        s_e = float(prior_linear_sigma) if model == "affine" else 0.0
        self.P = np.diag([s_e**2, s_e**2, s_e**2, float(prior_bias_sigma_t) ** 2])
        self.X = np.zeros((4, 3))
        self.samples = 0
        self._last_ns: int | None = None
        self._inv: FloatArray | None = None

    @property
    def bias(self) -> FloatArray:
        """c (T, sensor axes ≈ body)."""
        return np.asarray(self.X[3].copy(), dtype=float)

    @property
    def matrix(self) -> FloatArray:
        """I + E (body field -> measured)."""
        return np.asarray(np.eye(3) + self.X[0:3].T, dtype=float)

    def hold(self) -> None:
        """Not learning now: the drift's time update restarts from the next learned sample."""
        self._last_ns = None

    def learn(self, t_ns: int, b_meas: FloatArray, b_pred: FloatArray, attitude_sigma_rad: float) -> None:
        if not self.enabled or attitude_sigma_rad > self.max_sigma:
            self.hold()
            return
        if self._last_ns is not None and t_ns > self._last_ns:
            self.P[3, 3] += self.q_c * 1e-9 * (t_ns - self._last_ns)
        h = np.append(b_pred, 1.0)
        Ph = self.P @ h
        s = float(h @ Ph) + self.r0 + float(b_pred @ b_pred) * attitude_sigma_rad**2
        k = Ph / s
        y = b_meas - b_pred - self.X.T @ h
        self.X += np.outer(k, y)
        p = self.P - np.outer(k, Ph)
        self.P = 0.5 * (p + p.T)
        self.samples += 1
        self._last_ns = int(t_ns)
        self._inv = None

    def correct(self, b_meas: FloatArray) -> FloatArray:
        """(I + E)⁻¹ (b_m − c)."""
        if self._inv is None:
            self._inv = np.asarray(np.linalg.inv(self.matrix), dtype=np.float64)
        return np.asarray(self._inv @ (np.asarray(b_meas, dtype=float) - self.X[3]), dtype=float)

    def error_variance(self, b_pred: FloatArray) -> float:
        """Per-axis variance (T²) of the calibration error of a corrected sample of the field b_pred."""
        h = np.append(b_pred, 1.0)
        return float(h @ self.P @ h)

    def state(self) -> dict[str, Any]:
        return {
            "matrix": self.matrix,
            "bias_t": self.bias,
            "covariance": self.P.copy(),
            "samples": self.samples,
        }


def own_field(compensation: dict[str, Any], mtq_dipole: ArrayLike, loop_currents: ArrayLike) -> FloatArray:
    """Field of our own MTQ (dipole at its position) and wire loops at the magnetometer, T, body, for
    the command applied while the sample was taken (the `magnetometer_coupling` of the flight
    configuration, vehicle.yaml, with acs.yaml's `magnetometer_compensation.enabled`; the flight
    software subtracts it before the estimator sees a sample). `mtq_field_scale` (default 1) is the
    calibrated gain on the point-dipole field."""
    c = compensation
    if not c.get("enabled", False):
        return np.zeros(3)
    r = np.asarray(c["magnetometer_position_body_m"], float) - np.asarray(c["mtq_position_body_m"], float)
    d = float(np.linalg.norm(r))
    u = r / d
    m = np.asarray(mtq_dipole, dtype=float)
    b = float(c.get("mtq_field_scale", 1.0)) * (1e-7 * (3.0 * u * float(u @ m) - m) / d**3)  # mu0/4pi = 1e-7
    loops = np.asarray(c["loop_coefficients_t_per_a"], float).reshape(-1, 3)
    return np.asarray(b + np.asarray(loop_currents, dtype=float)[: len(loops)] @ loops, dtype=float)
