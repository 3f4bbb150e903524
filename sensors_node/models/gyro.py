"""Three-axis rate gyro (three Systron Donner QRS11 single-axis quartz rate sensors).

Continuous model (Farrenkopf; Crassidis & Junkins), per sensor axis:

    ω_m = (I + S) C(θ) ω + b + η_v,     b = b0 + b_rrw + b_bi,    ḃ_rrw = η_u,
    E[η_v η_vᵀ] = σ_v² δ(t) I   (σ_v: angle random walk N),   E[η_u η_uᵀ] = σ_u² δ(t) I   (σ_u: rate RW K)

b_bi is the bias instability (flicker floor B), a bank of Gauss–Markov states (`errors.FlickerBank`).
The output is the mean rate over the sample interval Δt (an integrating sensor). Discretised exactly,
with b_k the random-walk bias at the sample times:

    ω̃_k = (I + S) C(θ) ω_k + b0 + ½ (b_k−1 + b_k) + b_bi,k + √(σ_v²/Δt + σ_u² Δt/12) N(0, I)
    b_k = b_k−1 + σ_u √Δt N(0, I)

(the interval-mean of the walk about its start value b_k−1 has variance σ_u² Δt/3; about the mid-point
½(b_k−1 + b_k) it is σ_u² Δt/12). Then saturation at ± range and quantisation at the resolution:
ω_out = q round(clip(ω̃, ±range)/q). Allan deviation: N/√τ (slope −½, equal to N at τ = 1 s),
0.664 B flat floor, K √(τ/3) (slope +½).

value: {"angular_velocity": (3,) rad/s body, "variance": float (rad/s)², the per-sample white variance}.
`simulate` runs the same chain vectorised over n samples (used by the Allan-deviation tests); n single
calls and one call of n give identical numbers.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sensors_node.models.base import FloatArray, SensorModel
from sensors_node.models.errors import FlickerBank, quantize, random_walk, saturate
from sensors_node.types import TruthSample

DEG = math.pi / 180.0
ARW_UNIT = DEG / 60.0  # deg/sqrt(hr) -> rad/sqrt(s)
BI_UNIT = DEG / 3600.0  # deg/hr -> rad/s
RRW_UNIT = DEG / 3600.0 / 60.0  # deg/hr/sqrt(hr) -> rad/s/sqrt(s)


class GyroModel(SensorModel):
    name = "gyro"
    vector_key = "angular_velocity"

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma_v = self.num("arw_deg_rthr") * ARW_UNIT  # rad/s^0.5
        self.sigma_u = self.num("rrw_deg_hr_rthr") * RRW_UNIT  # rad/s^1.5
        self.lin = self.linear_errors()
        self.range = self.num("range_radps")
        self.q = self.num("quantization_radps")
        self.flicker = FlickerBank(
            self.num("bias_instability_deg_hr") * BI_UNIT,
            self.num("bias_instability_corr_time_min_s"),
            self.num("bias_instability_corr_time_max_s"),
            int(self.req("bias_instability_states_per_decade")),
        )
        # turn-on (run-to-run) bias: drawn once per run from this sensor's generator
        self.b0 = self.vec("bias_radps") + self.num("bias_turn_on_std_radps") * rng.standard_normal(3)
        self.flicker.initialise(rng.standard_normal(self.flicker.size))
        self.b_rw = np.zeros(3)
        self.n_normals = 9 + self.flicker.size  # per sample: white, walk, walk residual, flicker

    def white_variance(self, dt: float) -> float:
        """Per-sample variance of the white part, σ_v²/Δt + σ_u²Δt/12 (rad/s)²."""
        return self.sigma_v**2 / dt + self.sigma_u**2 * dt / 12.0

    def simulate(
        self, omega_body: FloatArray, dt_s: FloatArray | float, noise_factor: float = 1.0
    ) -> FloatArray:
        """Outputs (n, 3) for true rates (n, 3) at intervals dt_s (scalar or (n,)); advances the state."""
        w = np.atleast_2d(np.asarray(omega_body, dtype=float))
        n = w.shape[0]
        dt = np.broadcast_to(np.asarray(dt_s, dtype=float), (n,)).copy()
        z = self.rng.standard_normal((n, self.n_normals))
        walk = np.vstack([self.b_rw, random_walk(self.b_rw, self.sigma_u, dt, z[:, 3:6])])
        self.b_rw = walk[-1].copy()
        mid = 0.5 * (walk[:-1] + walk[1:])
        sig_white = np.sqrt(self.sigma_v**2 / dt) * noise_factor
        sig_resid = self.sigma_u * np.sqrt(dt / 12.0)
        noise = sig_white[:, None] * z[:, 0:3] + sig_resid[:, None] * z[:, 6:9]
        bias = self.b0 + mid + self.flicker.step(dt, z[:, 9:])
        out = self.lin.apply(w) + bias + noise
        return quantize(saturate(out, self.range), self.q)

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        f = self.noise_factor
        w = self.simulate(truth.hub_angular_velocity_body[None, :], dt_s, f)[0]
        var = (self.sigma_v * f) ** 2 / dt_s + self.sigma_u**2 * dt_s / 12.0 + self.q**2 / 12.0
        return {"angular_velocity": w, "variance": float(var)}

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        return value | {"angular_velocity": value["angular_velocity"] + np.asarray(params["value"], float)}
