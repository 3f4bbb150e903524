"""GPS receiver (SSTL SGR-05): ECI position and velocity, time to first fix, correlated position error.

    r_m = q_r round(r + e_k + σ_r N(0, I) + v δt, q_r),   v_m = q_v round(v + σ_v N(0, I), q_v)
    e_k = φ e_k−1 + σ_e √(1 − φ²) N(0, I),   φ = exp(−Δt/τ_e)     (slowly varying ephemeris/clock error)
    δt ~ N(0, σ_t²)                                                  (receiver time-tag error, 1 µs)

The bias of this sensor is the Gauss–Markov error e (zero mean, σ_e, τ_e); scale factor and misalignment do
not apply to an ECI fix. `position_sigma_m` reports √(σ_r² + σ_e²), `velocity_sigma_mps` σ_v.

**Fix.** No fix (fix = False, position and velocity zero) before `power_on_s` + the time to first fix
(`warm_start_s` or `cold_start_s` by `start`), after an 'off' fault (the receiver then re-acquires with a
warm start when it comes back), or above `max_velocity_mps` (the receiver's tracking range: this is the
sensor's saturation).

value: {"position": (3,) m eci, "velocity": (3,) m/s eci, "fix": bool, "position_sigma_m": float,
"velocity_sigma_mps": float}.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sensors_node.models.base import SensorModel
from sensors_node.models.errors import quantize
from sensors_node.types import TruthSample

START_MODES = ("warm", "cold")


class GpsModel(SensorModel):
    name = "gps"
    vector_key = "position"
    has_validity = True

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma_r = self.num("position_noise_std_m")
        self.sigma_v = self.num("velocity_noise_std_mps")
        self.sigma_e = self.num("position_markov_std_m")
        self.tau_e = self.num("position_markov_time_s")
        self.sigma_t = self.num("time_error_std_s")
        start = str(self.req("start"))
        if start not in START_MODES:
            raise ValueError(f"gps.start must be 'warm' or 'cold', got {start!r}")
        self.ttff_ns = round(1e9 * self.num("warm_start_s" if start == "warm" else "cold_start_s"))
        self.warm_ns = round(1e9 * self.num("warm_start_s"))
        self.power_on_ns = round(1e9 * self.num("power_on_s"))
        self.max_v = self.num("max_velocity_mps")
        self.q_r = self.num("position_quantization_m")
        self.q_v = self.num("velocity_quantization_mps")
        self.e = self.sigma_e * rng.standard_normal(3)  # stationary start
        self.fix_at_ns: int | None = None  # sim time of the first fix of the current acquisition

    @property
    def position_sigma(self) -> float:
        return math.hypot(self.sigma_r, self.sigma_e)

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        z = self.rng.standard_normal(10)
        phi = math.exp(-dt_s / self.tau_e) if self.tau_e > 0 else 0.0
        self.e = phi * self.e + self.sigma_e * math.sqrt(1.0 - phi * phi) * z[3:6]
        t = truth.time_ns
        if self.fix_at_ns is None:
            self.fix_at_ns = self.power_on_ns + self.ttff_ns
        if self.is_off:  # powered down: the next acquisition is a warm start from when it returns
            self.fix_at_ns = t + self.warm_ns
        v_true = np.asarray(truth.velocity_eci, dtype=float)
        fix = t >= self.fix_at_ns and float(np.linalg.norm(v_true)) <= self.max_v
        if not fix:
            return self.invalid({})
        f = self.noise_factor
        r = truth.position_eci + self.e + f * self.sigma_r * z[0:3] + v_true * (self.sigma_t * z[9])
        v = v_true + f * self.sigma_v * z[6:9]
        return {
            "position": quantize(r, self.q_r),
            "velocity": quantize(v, self.q_v),
            "fix": True,
            "position_sigma_m": self.position_sigma,
            "velocity_sigma_mps": self.sigma_v,
        }

    def invalid(self, value: dict[str, Any]) -> dict[str, Any]:
        return {
            "position": np.zeros(3),
            "velocity": np.zeros(3),
            "fix": False,
            "position_sigma_m": self.position_sigma,
            "velocity_sigma_mps": self.sigma_v,
        }

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        out = value | {"position": value["position"] + np.asarray(params["value"], dtype=float)}
        if "velocity" in params:
            out["velocity"] = value["velocity"] + np.asarray(params["velocity"], dtype=float)
        return out
