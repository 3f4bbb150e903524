"""Coarse sun sensor (AeroAstro CSS): Sun unit vector in body axes, ±5° accuracy, 120° field of view.

    s_b = R_biᵀ s_eci                                        (true Sun direction, body)
    u = (I + S) C(θ) ( s_b + σ (n1 e1 + n2 e2) ),  n ~ N(0, 1)  (e1, e2 ⟂ s_b: angular noise σ per axis)
    s_m = normalise( q round(u / q) )                       (12-bit ADC on each component)

θ (misalignment) is the sensor's constant angular bias (mounting plus an average Earth-albedo offset);
S distorts the direction like unequal cell gains. σ = 5°/3 per axis puts the ±5° of the data sheet at
≈ 99 % of the radial error. valid = False in eclipse (`in_eclipse`), when the Sun is more than
`fov_half_angle_rad` from the boresight, or while 'off'; an invalid sample publishes direction (0, 0, 0).
Earth albedo as a varying signal is not modelled.

value: {"direction": (3,) unit vector body, "valid": bool}.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane_sil import quaternion as Q
from membrane_sil.vec3 import cross as cross3
from sensors_node.models.base import FloatArray, SensorModel
from sensors_node.models.errors import quantize, rotation_matrix
from sensors_node.types import TruthSample


def perpendicular_basis(s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Two unit vectors e1, e2 with (e1, e2, s) right-handed and orthonormal."""
    a = np.eye(3)[int(np.argmin(np.abs(s)))]
    e1 = cross3(s, a)
    e1 /= np.linalg.norm(e1)
    return e1, cross3(s, e1)


class SunSensorModel(SensorModel):
    name = "sun_sensor"
    vector_key = "direction"
    has_validity = True

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma = self.num("noise_std_rad")
        b = self.vec("boresight_body")
        self.boresight = b / np.linalg.norm(b)
        self.half_fov = self.num("fov_half_angle_rad")
        self.lin = self.linear_errors()
        self.q = self.num("quantization")

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        z = self.rng.standard_normal(2)
        s_b = Q.rotate_inverse(truth.hub_attitude_eci, truth.sun_direction_eci)
        s_b = s_b / np.linalg.norm(s_b)
        angle = math.acos(max(-1.0, min(1.0, float(s_b @ self.boresight))))
        if self.is_off or truth.in_eclipse or angle > self.half_fov:
            return self.invalid({})
        e1, e2 = perpendicular_basis(s_b)
        u = self.lin.apply(s_b + self.sigma * self.noise_factor * (z[0] * e1 + z[1] * e2))
        u = quantize(u, self.q)
        return {"direction": u / np.linalg.norm(u), "valid": True}

    def invalid(self, value: dict[str, Any]) -> dict[str, Any]:
        return {"direction": np.zeros(3), "valid": False}

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        return value | {"direction": rotation_matrix(np.asarray(params["value"], float)) @ value["direction"]}
