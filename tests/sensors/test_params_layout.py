"""Parameter file conventions, the value dicts the adapter reads, and the membrane layout."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sensors_node.models import SENSORS, SensorSuite, design_positions
from tests.sensors.conftest import PARAM_FILE, default_params, truth


def _leaves(tree: object, prefix: str = "") -> list[tuple[str, object]]:
    if isinstance(tree, dict):
        return [kv for k, v in tree.items() for kv in _leaves(v, f"{prefix}.{k}" if prefix else k)]
    return [(prefix, tree)]


def test_every_block_and_key_is_documented() -> None:
    p = default_params()
    assert set(p) == {*SENSORS, "faults"} and p["faults"] == []
    text = PARAM_FILE.read_text()
    for line in text.splitlines():
        m = re.match(r"^\s+([a-z_0-9]+):\s*(\S.*)?$", line)
        if m and m.group(1) != "ros__parameters":
            assert "#" in line, f"no comment (unit, source) on: {line}"
    for key, value in _leaves(p):
        if key != "faults":
            assert value != [] and value is not None, key
    docs = (PARAM_FILE.parents[2] / "docs" / "sensors.md").read_text()
    for key, _ in _leaves(p):
        assert f"`{key.split('.')[-1]}`" in docs, f"docs/sensors.md does not describe {key}"


def test_missing_key_is_named() -> None:
    p = default_params()
    del p["gyro"]["arw_deg_rthr"]
    with pytest.raises(ValueError, match=r"gyro\.arw_deg_rthr"):
        SensorSuite(p, 1)


EXPECTED_KEYS = {  # what sensors_node/node.py turns into messages
    "gyro": {"angular_velocity": (3,), "variance": ()},
    "star_tracker": {"orientation": (4,), "valid": (), "sigma": (3,)},
    "magnetometer": {"field": (3,), "variance": ()},
    "gps": {"position": (3,), "velocity": (3,), "fix": (), "position_sigma_m": (), "velocity_sigma_mps": ()},
    "sun_sensor": {"direction": (3,), "valid": ()},
}


def test_value_keys_match_the_adapter() -> None:
    suite = SensorSuite(default_params(), 1)
    sun = [np.sin(0.7), 0.0, np.cos(0.7)]
    got = {}
    for k in range(30):
        for m in suite.sample(truth(60.0 + k * 0.1, sun=sun)):
            got[m.sensor] = m.value
    assert set(got) == set(SENSORS)
    for sensor, keys in EXPECTED_KEYS.items():
        assert set(keys) <= set(got[sensor]), sensor
        for key, shape in keys.items():
            assert np.shape(got[sensor][key]) == shape, (sensor, key)
    assert {"indices", "displacement", "valid"} <= set(got["membrane_camera"])
    assert isinstance(got["gyro"]["variance"], float) and isinstance(got["star_tracker"]["valid"], bool)


def test_design_layout() -> None:
    d = design_positions()
    assert d.shape == (221, 3) and np.all(d[:, 2] == 0.0)
    assert np.allclose(d[0], [-7.5, -7.5, 0]) and np.allclose(d[10], [7.5, -7.5, 0])
    assert np.allclose(d[110], [-7.5, 7.5, 0]) and np.allclose(d[120], [7.5, 7.5, 0])
    assert np.allclose(d[1], [-6.0, -7.5, 0])  # index i*11 + j: x from j, y from i (as the plant)
    assert np.allclose(d[121], [-6.75, -6.75, 0]) and np.allclose(d[122], [-5.25, -6.75, 0])


def test_design_layout_matches_the_plant() -> None:
    geometry = pytest.importorskip("sim_node.plant.geometry")
    parameters = pytest.importorskip("sim_node.plant.parameters")
    try:
        plant = parameters.load_parameters()
    except Exception as e:  # the plant package is developed in parallel
        pytest.skip(f"plant parameters not loadable: {e}")
    rest = geometry.build_geometry(plant).rest_positions_body
    assert np.allclose(rest, design_positions())
