"""Three-axis magnetometer (Honeywell HMR3000) with hard-iron bias, drift and actuator interference.

    B_m = q round( clip( (I + S) C(θ) (B_geo + B_sc) + b_hi + b_rw,k + σ N(0, I), ±range ) / q )
    b_rw,k = b_rw,k−1 + σ_w √Δt N(0, I)

B_geo: the truth's geomagnetic field in body axes; B_sc: the spacecraft's own field at the sensor, from the
applied MTQ dipole and the wire-loop currents (`interference.Interference`); b_hi: constant hard-iron
bias (the residual spacecraft field at the sensor, sensor axes); b_rw: slow thermal drift (random walk).
Saturation at the HMR3000 maximum range ±1e-4 T per axis, quantisation at its 1e-7 T resolution.

value: {"field": (3,) T body, "variance": float T², σ² + q²/12 (white noise plus quantisation)}.
`simulate` runs the chain vectorised for n samples (same numbers as n single calls).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sensors_node.models.base import FloatArray, SensorModel
from sensors_node.models.errors import quantize, random_walk, saturate
from sensors_node.models.interference import Interference
from sensors_node.types import TruthSample


class MagnetometerModel(SensorModel):
    name = "magnetometer"
    vector_key = "field"

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma = self.num("noise_std_t")
        self.hard_iron = self.vec("hard_iron_t")
        self.sigma_w = self.num("bias_random_walk_t_rts")
        self.lin = self.linear_errors()
        self.range = self.num("range_t")
        self.q = self.num("quantization_t")
        self.interference = Interference(
            self.vec("position_body_m"),
            self.vec("mtq_position_body_m"),
            bool(self.req("mtq_interference")),
            str(self.req("loop_model")),
            self.req("loops_m"),
            self.req("loop_coefficients_t_per_a"),
        )
        self.b_rw = np.zeros(3)

    def simulate(
        self, field_body: FloatArray, dt_s: FloatArray | float, noise_factor: float = 1.0
    ) -> FloatArray:
        """Outputs (n, 3) for the total field at the sensor (n, 3), T body; advances the drift."""
        b = np.atleast_2d(np.asarray(field_body, dtype=float))
        n = b.shape[0]
        dt = np.broadcast_to(np.asarray(dt_s, dtype=float), (n,))
        z = self.rng.standard_normal((n, 6))
        drift = random_walk(self.b_rw, self.sigma_w, dt, z[:, 3:6])
        self.b_rw = drift[-1].copy()
        out = self.lin.apply(b) + self.hard_iron + drift + self.sigma * noise_factor * z[:, 0:3]
        return quantize(saturate(out, self.range), self.q)

    def spacecraft_field(self, truth: TruthSample) -> FloatArray:
        return self.interference.field(truth.mtq_dipole_applied, truth.loop_currents_applied)

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        total = np.asarray(truth.magnetic_field_body, dtype=float) + self.spacecraft_field(truth)
        f = self.noise_factor
        b = self.simulate(total[None, :], dt_s, f)[0]
        return {"field": b, "variance": float((self.sigma * f) ** 2 + self.q**2 / 12.0)}

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        return value | {"field": value["field"] + np.asarray(params["value"], dtype=float)}
