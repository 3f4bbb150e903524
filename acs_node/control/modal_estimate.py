"""§9.3 modal-coordinate estimate (eq. 5-26, inverse map) from the attitude estimate and the camera.

Measured vector y = [θ; d] with
* θ: the hub tilt relative to the reference (target) frame, θ = (t_y, −t_x, 0) for the target axis t
  in body axes (= δα_ob1, δα_ob2 of 3-1-2 to first order); the spin phase is re-based every call
  (δα3 := 0; mode 4, the spin phase, is uncontrolled in Table 5-1);
* d: camera displacements of the chosen particles (body axes, relative to the flat design),
  minus the equilibrium pre-strain.
Least squares on the retained modes: z = (H Φ_r)⁺ W y (W weights θ by `attitude_weight_m`).
Rates: θ̇ from the gyro (ṫ_b = −ω × t_b + C_bi (ω_t × t_eci)), ḋ by a first-order filtered difference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.membrane_model import MembraneModel
from membrane_sil import quaternion as Q
from membrane_sil.vec3 import cross as cross3

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ModalEstimate:
    z: FloatArray
    z_dot: FloatArray
    tilt_rad: float  # angle between body z and the target axis


def tilt_and_rate(
    q_body_eci: ArrayLike,
    rate_body: ArrayLike,
    target_eci: ArrayLike,
    target_rate_eci: ArrayLike,
    spin_rate: float,
) -> tuple[FloatArray, FloatArray, float]:
    t_eci = np.asarray(target_eci, dtype=float)
    t_eci = t_eci / np.linalg.norm(t_eci)
    w = np.asarray(rate_body, dtype=float)
    t_b = Q.rotate_inverse(q_body_eci, t_eci)
    tdot_b = -cross3(w, t_b) + Q.rotate_inverse(q_body_eci, cross3(np.asarray(target_rate_eci, float), t_eci))
    theta = np.array([t_b[1], -t_b[0], 0.0])
    theta_dot = np.array([tdot_b[1], -tdot_b[0], w[2] - spin_rate])
    return theta, theta_dot, float(np.arccos(np.clip(t_b[2], -1.0, 1.0)))


class ModalEstimator:
    def __init__(
        self,
        model: MembraneModel,
        n_modes: int,
        camera_indices: ArrayLike,
        attitude_weight_m: float = 10.0,
        rate_filter_s: float = 2.0,
    ) -> None:
        self.n_modes = n_modes
        self.indices = np.asarray(camera_indices, dtype=np.int64)
        self.spin = model.spin_rate
        self.prestrain = (model.equilibrium - model.design)[self.indices]
        H = np.vstack([np.eye(3, model.n_q) * attitude_weight_m, model.measurement_matrix(self.indices)])
        self.weight = attitude_weight_m
        self.map = np.linalg.pinv(H @ model.Phi[:, :n_modes], rcond=1e-8)  # (n_modes, 3 + 3 n_cam)
        self.tau = rate_filter_s
        self._d_prev: FloatArray | None = None
        self._t_prev = 0.0
        self._d_dot = np.zeros(3 * len(self.indices))

    def reset(self) -> None:
        self._d_prev = None
        self._d_dot[:] = 0.0

    def estimate(
        self,
        q_body_eci: ArrayLike,
        rate_body: ArrayLike,
        target_eci: ArrayLike,
        camera_displacement_body: ArrayLike | None,
        time_s: float,
        target_rate_eci: ArrayLike = (0.0, 0.0, 0.0),
    ) -> ModalEstimate:
        theta, theta_dot, tilt = tilt_and_rate(q_body_eci, rate_body, target_eci, target_rate_eci, self.spin)
        if camera_displacement_body is None:
            d = np.zeros(3 * len(self.indices))
        else:
            d = (np.asarray(camera_displacement_body, dtype=float).reshape(-1, 3) - self.prestrain).ravel()
        if self._d_prev is not None and time_s > self._t_prev:
            dt = time_s - self._t_prev
            raw = (d - self._d_prev) / dt
            a = dt / (self.tau + dt)
            self._d_dot = (1 - a) * self._d_dot + a * raw
        self._d_prev, self._t_prev = d.copy(), time_s
        z = self.map @ np.concatenate([self.weight * theta, d])
        z_dot = self.map @ np.concatenate([self.weight * theta_dot, self._d_dot])
        return ModalEstimate(z, z_dot, tilt)
