"""STAND-IN sensor suite: truth plus seeded white noise at each sensor's rate.

Marked stand-in for the foundation (issue 2); issue 3 replaces it with the full models.
ROS-free: takes a `TruthSample`, returns the measurements due at that step.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from membrane_sil import quaternion as Q
from sensors_node.types import Measurement, TruthSample

FloatArray = NDArray[np.float64]
SENSORS = ("gyro", "star_tracker", "magnetometer", "gps", "membrane_camera")


class StandinSensorSuite:
    def __init__(self, params: dict[str, Any], seed: int) -> None:
        self.p = params
        # One generator per sensor, derived from the run seed (same seed => same samples).
        self.rng = {name: np.random.default_rng([seed, i]) for i, name in enumerate(SENSORS)}
        self.period_ns = {name: round(1e9 / float(params[name]["rate_hz"])) for name in SENSORS}
        self.next_ns = dict.fromkeys(SENSORS, 0)
        self.rest_positions: FloatArray | None = None

    def _due(self, name: str, t_ns: int) -> bool:
        if t_ns >= self.next_ns[name]:
            while self.next_ns[name] <= t_ns:
                self.next_ns[name] += self.period_ns[name]
            return True
        return False

    def sample(self, truth: TruthSample) -> list[Measurement]:
        t = truth.time_ns
        out: list[Measurement] = []
        if self.rest_positions is None:
            self.rest_positions = truth.membrane_positions_body.copy()
        if self._due("gyro", t):
            s = float(self.p["gyro"]["noise_std_radps"])
            w = truth.hub_angular_velocity_body + self.rng["gyro"].normal(0.0, s, 3)
            out.append(Measurement("gyro", t, {"angular_velocity": w, "variance": s * s}))
        if self._due("star_tracker", t):
            s = float(self.p["star_tracker"]["noise_std_rad"])
            dq = Q.from_rotation_vector(self.rng["star_tracker"].normal(0.0, s, 3))
            q = Q.multiply(truth.hub_attitude_eci, dq)
            out.append(
                Measurement("star_tracker", t, {"orientation": q, "valid": True, "sigma": np.full(3, s)})
            )
        if self._due("magnetometer", t):
            s = float(self.p["magnetometer"]["noise_std_t"])
            b = truth.magnetic_field_body + self.rng["magnetometer"].normal(0.0, s, 3)
            out.append(Measurement("magnetometer", t, {"field": b, "variance": s * s}))
        if self._due("gps", t):
            g = self.p["gps"]
            r = truth.position_eci + self.rng["gps"].normal(0.0, g["position_noise_std_m"], 3)
            v = truth.velocity_eci + self.rng["gps"].normal(0.0, g["velocity_noise_std_mps"], 3)
            out.append(
                Measurement(
                    "gps",
                    t,
                    {
                        "position": r,
                        "velocity": v,
                        "fix": True,
                        "position_sigma_m": g["position_noise_std_m"],
                        "velocity_sigma_mps": g["velocity_noise_std_mps"],
                    },
                )
            )
        if self._due("membrane_camera", t):
            c = self.p["membrane_camera"]
            idx = np.asarray(c["particle_indices"], dtype=int)
            d = truth.membrane_positions_body[idx] - self.rest_positions[idx]
            d = d + self.rng["membrane_camera"].normal(0.0, c["noise_std_m"], d.shape)
            out.append(Measurement("membrane_camera", t, {"indices": idx, "displacement": d, "valid": True}))
        return out
