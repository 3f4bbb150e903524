"""Same seed => bit-identical samples; different seed => different; sensors have independent streams."""

from __future__ import annotations

import numpy as np

from sensors_node.models import SensorSuite
from tests.sensors.conftest import truth

SUN = [np.sin(np.radians(40.0)), 0.0, np.cos(np.radians(40.0))]


def _run(params: dict, seed: int, n: int = 700) -> list:
    suite = SensorSuite(params, seed)
    out = []
    for k in range(n):
        out += suite.sample(truth(k * 0.1, w=[0.001, -0.002, 0.1], sun=SUN, mtq=[10.0 * np.sin(k), 0.0, 0.0]))
    return out


def _flat(ms: list) -> list:
    return [(m.sensor, m.time_ns, {k: np.asarray(v).tolist() for k, v in m.value.items()}) for m in ms]


def test_same_seed_identical(params: dict) -> None:
    a, b = _run(params, 11), _run(params, 11)
    assert _flat(a) == _flat(b)
    assert {m.sensor for m in a} == {
        "gyro",
        "star_tracker",
        "magnetometer",
        "gps",
        "membrane_camera",
        "sun_sensor",
        "mtq_telemetry",
        "loop_telemetry",
    }


def test_different_seed_differs(params: dict) -> None:
    a, b = _run(params, 11, 100), _run(params, 12, 100)
    for sensor, key in (
        ("gyro", "angular_velocity"),
        ("magnetometer", "field"),
        ("membrane_camera", "displacement"),
        ("sun_sensor", "direction"),
        ("mtq_telemetry", "dipole"),
        ("loop_telemetry", "current"),
    ):
        va = [m.value[key] for m in a if m.sensor == sensor]
        vb = [m.value[key] for m in b if m.sensor == sensor]
        assert not all(np.array_equal(x, y) for x, y in zip(va, vb, strict=True)), sensor


def test_one_sensor_does_not_shift_another(params: dict) -> None:
    """Changing the star tracker's rate (its number of draws) leaves the gyro stream unchanged."""
    a = _run(params, 11, 100)
    params["star_tracker"]["rate_hz"] = 8.0
    b = _run(params, 11, 100)
    ga = [m.value["angular_velocity"] for m in a if m.sensor == "gyro"]
    gb = [m.value["angular_velocity"] for m in b if m.sensor == "gyro"]
    assert all(np.array_equal(x, y) for x, y in zip(ga, gb, strict=True))


def test_generator_derivation(params: dict) -> None:
    suite = SensorSuite(params, 11)
    g = suite.models["gps"].rng
    ref = np.random.default_rng([11, 3])
    # the GPS model drew its stationary Gauss-Markov start (3 normals) at construction
    ref.standard_normal(3)
    assert g.standard_normal() == ref.standard_normal()
