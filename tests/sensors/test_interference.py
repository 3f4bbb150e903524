"""Magnetometer interference: the MTQ dipole and wire-loop fields at the sensor."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sensors_node.models import SensorSuite
from sensors_node.models.interference import Interference, dipole_field, loop_field_per_amp
from sensors_node.models.magnetometer import MagnetometerModel
from tests.sensors.conftest import rng, truth


def _quiet(params: dict, **over: object) -> dict:
    """Magnetometer with noise, drift and quantisation off (scale, misalignment, hard iron kept)."""
    return dict(
        params["magnetometer"], noise_std_t=0.0, bias_random_walk_t_rts=0.0, quantization_t=0.0, **over
    )


def _analytic_dipole(m: np.ndarray, r: np.ndarray) -> np.ndarray:
    d = np.linalg.norm(r)
    return 1e-7 * (3.0 * r * (m @ r) / d**2 - m) / d**3


@pytest.mark.parametrize("m", [[1000.0, 0.0, 0.0], [0.0, -1000.0, 0.0], [300.0, -500.0, 800.0]])
def test_mtq_interference_is_the_dipole_field(params: dict, m: list) -> None:
    p = _quiet(params, loop_model="off")
    with_mtq = MagnetometerModel(p, rng(2)).sample(truth(0.0, mtq=m)).value["field"]
    without = MagnetometerModel(p, rng(2)).sample(truth(0.0)).value["field"]
    r = np.asarray(p["position_body_m"]) - np.asarray(p["mtq_position_body_m"])
    mag = MagnetometerModel(p, rng(2))
    expected = mag.lin.apply(_analytic_dipole(np.asarray(m), r))
    assert np.allclose(with_mtq - without, expected, rtol=1e-9, atol=1e-15)
    assert np.linalg.norm(expected) > 1e-6  # 1000 A m^2 at 3.7 m: ~3 µT, 30x the noise


def test_actuators_off_remove_interference(params: dict) -> None:
    """Zero commands give exactly the output of a magnetometer without any interference model."""
    a = MagnetometerModel(params["magnetometer"], rng(2)).sample(truth(0.0)).value["field"]
    p = dict(params["magnetometer"], mtq_interference=False, loop_model="off")
    b = MagnetometerModel(p, rng(2)).sample(truth(0.0)).value["field"]
    assert np.array_equal(a, b)


def test_suite_sees_commanded_dipole_and_loops(params: dict) -> None:
    for blk in ("noise_std_t", "bias_random_walk_t_rts", "quantization_t"):
        params["magnetometer"][blk] = 0.0
    on = SensorSuite(params, 5).sample(truth(0.0, mtq=[0.0, 0.0, 1000.0], loops=[5.0, -5.0, 5.0, -5.0]))
    off = SensorSuite(params, 5).sample(truth(0.0))
    f_on = next(m for m in on if m.sensor == "magnetometer").value["field"]
    f_off = next(m for m in off if m.sensor == "magnetometer").value["field"]
    p = params["magnetometer"]
    r = np.asarray(p["position_body_m"]) - np.asarray(p["mtq_position_body_m"])
    b_sc = _analytic_dipole(np.array([0.0, 0.0, 1000.0]), r)
    b_sc = b_sc + sum(
        i * loop_field_per_amp(rect, p["position_body_m"])
        for i, rect in zip([5.0, -5.0, 5.0, -5.0], p["loops_m"], strict=True)
    )
    mag = SensorSuite(params, 5).models["magnetometer"]
    assert np.allclose(f_on - f_off, mag.lin.apply(b_sc), rtol=1e-9, atol=1e-15)


def test_square_loop_centre_field() -> None:
    """B at the centre of a square loop of side L: 2√2 μ0 I / (π L), along +z for positive current."""
    b = loop_field_per_amp([-7.5, -7.5, 7.5, 7.5], [0.0, 0.0, 0.0])
    assert np.allclose(b, [0.0, 0.0, 2.0 * math.sqrt(2.0) * 4e-7 * math.pi / (math.pi * 15.0)], atol=1e-20)


def test_four_equal_loops_equal_the_outer_square(params: dict) -> None:
    """With equal currents the shared central cross cancels: four loops = one 15 m square."""
    p = params["magnetometer"]
    four = sum(loop_field_per_amp(r, p["position_body_m"]) for r in p["loops_m"])
    assert np.allclose(four, loop_field_per_amp([-7.5, -7.5, 7.5, 7.5], p["position_body_m"]), atol=1e-20)


def test_dipole_loop_model_agrees_far_away(params: dict) -> None:
    p = params["magnetometer"]
    far = [3.0, -2.0, 300.0]
    bs = Interference(np.array(far), np.zeros(3), False, "biot_savart", p["loops_m"], [])
    dp = Interference(np.array(far), np.zeros(3), False, "dipole", p["loops_m"], [])
    assert np.allclose(bs.coeff, dp.coeff, rtol=1e-3, atol=1e-16)
    assert np.allclose(dp.coeff[0], dipole_field([0.0, 0.0, 56.25], np.array(far) - [3.75, 3.75, 0.0]))


def test_matrix_default_is_biot_savart_at_the_default_position(params: dict) -> None:
    p = params["magnetometer"]
    bs = Interference(np.asarray(p["position_body_m"]), np.zeros(3), False, "biot_savart", p["loops_m"], [])
    mx = Interference(
        np.asarray(p["position_body_m"]), np.zeros(3), False, "matrix", [], p["loop_coefficients_t_per_a"]
    )
    assert np.allclose(mx.coeff, bs.coeff, rtol=1e-4, atol=1e-12)
    assert np.allclose(mx.field(np.zeros(3), [1.0, 0.0, 2.0, 0.0]), bs.coeff[0] + 2 * bs.coeff[2], rtol=1e-4)


def test_loop_count_mismatch_is_an_error(params: dict) -> None:
    mag = MagnetometerModel(params["magnetometer"], rng(2))
    with pytest.raises(ValueError, match="loop currents"):
        mag.sample(truth(0.0, loops=[1.0, 2.0]))
