"""The analytic references the validation notes use (sil/validation.py)."""

import math

import pytest

from sil.validation import kinematic_dalpha3_deg, quasi_static_corner_m
from sim_node.plant.parameters import load_parameters


@pytest.mark.parametrize("tilt_deg", [5.0, 10.0])
def test_kinematic_3_1_2_coupling_is_a_quarter_tilt_squared(tilt_deg: float) -> None:
    expected = math.degrees(math.radians(tilt_deg) ** 2 / 4.0)
    assert kinematic_dalpha3_deg(tilt_deg) == pytest.approx(expected, rel=0.02)
    assert kinematic_dalpha3_deg(0.0) == pytest.approx(0.0, abs=1e-9)


def test_quasi_static_corner_deflection_scale() -> None:
    params = load_parameters()
    z = quasi_static_corner_m(params, 10.0)
    assert 4e-4 < z < 7e-4  # 3 n^2 rho sin cos / w^2 at 1000 km, 10.6 m, 0.1 rad/s
