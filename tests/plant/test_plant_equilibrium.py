"""Newton-Raphson spinning equilibrium (thesis §3.4.4) and the initial state built on it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from membrane_sil import quaternion as quat
from sim_node.plant.membrane_plant import MembranePlant

# isolated-physics switches: no gravity, no field, no damping
# the thesis model itself (pre-strain ~1e-7): the reference formulation, not the default scaled one
QUIET = {
    "physics.gravity": False,
    "field.model": "off",
    "physics.structural_damping": False,
    "integrator.formulation": "reference",
}


@pytest.fixture(scope="module")
def plant() -> MembranePlant:
    return MembranePlant.from_yaml(overrides=QUIET, initial_tilt_deg=10.0)


def test_residual_and_prestrain(plant: MembranePlant) -> None:
    eq = plant.equilibrium
    assert eq.spin_rate_radps == pytest.approx(0.1)
    assert eq.residual_n < 1e-9  # N; centripetal loads are ~1e-4 N
    assert eq.last_step_m < 1e-12
    assert eq.iterations < 20
    assert -1e-7 < eq.strain_min < 0.0 < eq.strain_max < 1e-6  # pre-strain ~1e-7 (thesis §3.4.4)
    assert eq.slack_element_count == 28  # outer boundary-normal edges + corner half-diagonals
    np.testing.assert_allclose(eq.positions_body[:, 2], 0.0, atol=0.0)  # flat
    rest = plant.geometry.rest_positions_body
    assert float(np.abs(eq.positions_body - rest).max()) < 1e-5  # metres


def test_initial_state_is_a_steady_rigid_spin(plant: MembranePlant) -> None:
    """With gravity/field off, every free particle's acceleration is the centripetal one."""
    y = plant.state_vector()
    dy = plant.state_derivative(plant.zero_command())
    nf = plant.geometry.free.size
    truth = plant.truth()
    rot = quat.to_matrix(truth.hub_attitude_eci)
    omega_eci = rot @ truth.hub_angular_velocity_body
    x = y[: 3 * nf].reshape(-1, 3)
    acc = dy[3 * nf : 6 * nf].reshape(-1, 3)
    centripetal = np.cross(omega_eci, np.cross(omega_eci, x))
    assert float(np.abs(acc - centripetal).max()) < 1e-8  # m/s^2 (centripetal up to 1e-1)
    np.testing.assert_allclose(dy[6 * nf + 10 :], 0.0, atol=1e-12)  # hub rate steady


def test_tilt_is_rigid_and_consistent(plant: MembranePlant) -> None:
    truth = plant.truth()
    orbit_normal = plant.base_axes_eci()[:, 2]
    tilt = math.degrees(math.acos(float(np.dot(truth.spin_axis_eci, orbit_normal))))
    assert tilt == pytest.approx(10.0, abs=1e-9)
    np.testing.assert_allclose(truth.hub_angular_velocity_body, [0.0, 0.0, 0.1], atol=1e-15)
    # body-frame shape is the (untilted) equilibrium, measured from the CM
    np.testing.assert_allclose(truth.membrane_positions_body, plant.equilibrium.positions_body, atol=1e-12)
    np.testing.assert_allclose(truth.position_eci, plant.base_axes_eci()[:, 0] * 7.371e6, atol=1e-6)
    h = plant.angular_momentum_eci()
    np.testing.assert_allclose(h / np.linalg.norm(h), truth.spin_axis_eci, atol=1e-12)
    assert float(np.linalg.norm(h)) == pytest.approx(189.7 * 0.1, rel=1e-3)
