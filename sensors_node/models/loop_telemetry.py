"""Loop-current telemetry: the current each membrane loop driver actually drives, from its current sense.

    i_meas = q round( i_applied + n / q ),  n ~ N(0, sigma^2 I)

i_applied is what the plant applied (TruthState.loop_currents_applied), so an open loop (zero current)
or a driver stuck at a value shows up here while the command says otherwise: what lets the flight
software's FDIR detect a loop fault (acs_node/fdir.py `loop`). Saturates at `range_a`.

value: {"current": (n_loops,) A, "variance": sigma^2}.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sensors_node.models.base import SensorModel
from sensors_node.models.errors import quantize
from sensors_node.types import TruthSample


class LoopTelemetryModel(SensorModel):
    name = "loop_telemetry"

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma = self.num("noise_std_a")
        self.q = self.num("quantization_a")
        self.range = self.num("range_a")

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        applied = np.asarray(truth.loop_currents_applied, dtype=float)
        noise = self.sigma * self.noise_factor * self.rng.standard_normal(applied.size)
        i = np.clip(applied + noise, -self.range, self.range)
        return {"current": quantize(i, self.q), "variance": self.sigma**2}

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        return value | {"current": value["current"] + np.asarray(params["value"], dtype=float)}
