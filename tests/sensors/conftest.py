"""Helpers for the sensor-model tests: default parameters and truth samples."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from membrane_sil import params as P
from sensors_node.models import design_positions
from sensors_node.types import TruthSample

ROOT = Path(__file__).resolve().parents[2]
PARAM_FILE = ROOT / "sensors_node" / "params" / "sensors.yaml"
_DEFAULTS = P.load_ros_params(PARAM_FILE, "sensors_node")
R_ORBIT = 7371e3
IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
DESIGN = design_positions()
DESIGN.setflags(write=False)


def default_params() -> dict[str, Any]:
    return copy.deepcopy(_DEFAULTS)


@pytest.fixture
def params() -> dict[str, Any]:
    return default_params()


def truth(
    t_s: float = 0.0,
    q: Any = IDENTITY,
    w: Any = (0.0, 0.0, 0.0),
    r: Any = (R_ORBIT, 0.0, 0.0),
    v: Any = (0.0, 7350.0, 0.0),
    b: Any = (2.0e-5, 0.0, -3.0e-5),
    positions: Any = None,
    sun: Any = (1.0, 0.0, 0.0),
    eclipse: bool = False,
    mtq: Any = (0.0, 0.0, 0.0),
    loops: Any = (0.0, 0.0, 0.0, 0.0),
) -> TruthSample:
    return TruthSample(
        time_ns=round(t_s * 1e9),
        hub_attitude_eci=np.asarray(q, dtype=float),
        hub_angular_velocity_body=np.asarray(w, dtype=float),
        position_eci=np.asarray(r, dtype=float),
        velocity_eci=np.asarray(v, dtype=float),
        magnetic_field_body=np.asarray(b, dtype=float),
        membrane_positions_body=DESIGN if positions is None else np.asarray(positions, float),
        sun_direction_eci=np.asarray(sun, dtype=float),
        in_eclipse=eclipse,
        mtq_dipole_applied=np.asarray(mtq, dtype=float),
        loop_currents_applied=np.asarray(loops, dtype=float),
    )


def samples(model: Any, n: int, period_s: float, **kw: Any) -> list[Any]:
    """n consecutive samples of one model (bypassing the suite schedule); None where nothing came out."""
    return [model.sample(truth(k * period_s, **kw)) for k in range(n)]


def rng(i: int = 0, seed: int = 7) -> np.random.Generator:
    return np.random.default_rng([seed, i])
