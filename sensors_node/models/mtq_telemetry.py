"""MTQ current telemetry: the dipole each torquer coil actually produces, from its driver's current
sense (housekeeping every flight MTQ driver has), in body axes.

    m_meas = q round( m_applied + n / q ),  n ~ N(0, sigma^2 I)

m_applied is what the plant applied (TruthState.mtq_dipole_applied), so a stuck or dead coil shows
up here while the command says otherwise: that is what lets the flight software's FDIR detect an
actuator fault. Saturates at `range_am2`.

value: {"dipole": (3,) A m^2 body, "variance": sigma^2}.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from sensors_node.models.base import SensorModel
from sensors_node.models.errors import quantize
from sensors_node.types import TruthSample


class MtqTelemetryModel(SensorModel):
    name = "mtq_telemetry"
    vector_key = "dipole"

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        self.sigma = self.num("noise_std_am2")
        self.q = self.num("quantization_am2")
        self.range = self.num("range_am2")

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        noise = self.sigma * self.noise_factor * self.rng.standard_normal(3)
        m = np.clip(np.asarray(truth.mtq_dipole_applied, dtype=float) + noise, -self.range, self.range)
        return {"dipole": quantize(m, self.q), "variance": self.sigma**2}

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        return value | {"dipole": value["dipole"] + np.asarray(params["value"], dtype=float)}
