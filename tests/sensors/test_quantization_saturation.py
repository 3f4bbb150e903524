"""Quantisation steps and range saturation are visible in the outputs."""

from __future__ import annotations

import numpy as np

from sensors_node.models.gyro import GyroModel
from sensors_node.models.magnetometer import MagnetometerModel
from tests.sensors.conftest import rng


def _on_grid(y: np.ndarray, q: float) -> bool:
    return bool(np.all(np.abs(y / q - np.round(y / q)) < 1e-6))


def test_gyro_quantisation_and_saturation(params: dict) -> None:
    p = params["gyro"]
    g = GyroModel(p, rng(0))
    q, lim = p["quantization_radps"], p["range_radps"]
    y = g.simulate(np.tile([0.01, -0.02, 0.1], (1000, 1)), 0.1)
    assert _on_grid(y, q)
    steps = np.diff(np.unique(y[:, 2]))
    assert np.allclose(steps.min(), q)  # adjacent output levels are one 0.004 deg/s step apart
    sat = g.simulate(np.tile([3.0, -5.0, 1.0], (10, 1)), 0.1)
    assert np.all(sat[:, 0] == q * np.round(lim / q)) and np.all(sat[:, 1] == -q * np.round(lim / q))
    assert np.all(np.abs(sat[:, 2] - 1.0) < 0.01)  # in range: not clipped


def test_magnetometer_quantisation_and_saturation(params: dict) -> None:
    p = params["magnetometer"]
    mag = MagnetometerModel(p, rng(2))
    q, lim = p["quantization_t"], p["range_t"]
    y = mag.simulate(np.tile([2.0e-5, -1.0e-5, 3.0e-5], (500, 1)), 0.1)
    assert _on_grid(y, q)
    assert len(np.unique(y[:, 0])) > 3  # noise of about one step dithers over several levels
    sat = mag.simulate(np.tile([2.0e-4, -3.0e-4, 5.0e-5], (10, 1)), 0.1)
    assert np.allclose(sat[:, 0], lim) and np.allclose(sat[:, 1], -lim)
    assert np.all(np.abs(sat[:, 2]) < lim)


def test_quantisation_off_gives_continuous_values(params: dict) -> None:
    g = GyroModel(dict(params["gyro"], quantization_radps=0.0), rng(0))
    y = g.simulate(np.zeros((100, 3)), 0.1)
    assert len(np.unique(y)) == y.size
