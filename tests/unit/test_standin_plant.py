"""The foundation's rigid-body stand-in: enough physics to trust the graph tests."""

import numpy as np

from membrane_sil import quaternion as Q
from sil.scenario import load_scenario
from sim_node.plant_factory import make_plant
from sim_node.plant_interface import ActuatorInput
from tests.conftest import ROOT

OFF = ActuatorInput(np.zeros(3), np.zeros(4))


def plant(**initial):
    scn = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml", ["plant_model=standin"])
    params = dict(scn.plant_params)
    return make_plant("standin", params, scn.data["orbit"], scn.data["initial"] | initial), params


def momentum_eci(p) -> np.ndarray:
    t = p.truth()
    inertia = np.asarray(p._inertia)
    return Q.rotate(t.hub_attitude_eci, inertia * t.hub_angular_velocity_body)


def test_torque_free_momentum_conserved_without_gravity_gradient() -> None:
    p, _ = plant(transverse_rate_radps=[0.01, -0.005])
    h0 = momentum_eci(p)
    for _ in range(100):
        p.advance(0.1, OFF)
    # gravity gradient is on in the stand-in: bound the drift it causes over 10 s
    assert np.linalg.norm(momentum_eci(p) - h0) / np.linalg.norm(h0) < 1e-4


def test_mtq_torque_is_m_cross_b() -> None:
    p_on, _ = plant()
    p_off, _ = plant()
    m = np.array([500.0, -200.0, 0.0])
    b_body = p_on.truth().magnetic_field_body
    dt = 0.01
    p_on.advance(dt, ActuatorInput(m, np.zeros(4)))
    p_off.advance(dt, OFF)
    dw = p_on.truth().hub_angular_velocity_body - p_off.truth().hub_angular_velocity_body
    expected = np.cross(m, b_body) / np.asarray(p_on._inertia) * dt
    np.testing.assert_allclose(dw, expected, rtol=2e-3, atol=1e-12)


def test_deterministic() -> None:
    a, _ = plant()
    b, _ = plant()
    cmd = ActuatorInput(np.array([10.0, 20.0, 30.0]), np.ones(4))
    for _ in range(20):
        a.advance(0.1, cmd)
        b.advance(0.1, cmd)
    np.testing.assert_array_equal(a.truth().hub_attitude_eci, b.truth().hub_attitude_eci)


def test_standin_in_the_realistic_world() -> None:
    """igrf + j2: the stand-in rides the propagated J2 orbit and feels IGRF at its grid times."""
    scn = load_scenario(
        ROOT / "scenarios" / "maneuver_10deg.yaml",
        ["plant_model=standin", "environment.field_model=igrf", "environment.orbit_model=j2"],
    )
    p = make_plant(
        "standin", dict(scn.plant_params), scn.data["orbit"], scn.data["initial"], scn.data["environment"]
    )
    p.advance(0.3, OFF)
    t = p.truth()
    env = p._env
    assert env is not None and env.j2 is not None and env.igrf is not None
    r, _ = env.j2.state_at_grid(3)
    np.testing.assert_allclose(t.position_eci, r, rtol=0, atol=1e-6)
    assert abs(float(np.linalg.norm(r)) - (6378137.0 + 1e6)) < 50.0  # osculating start: radius barely moved
    np.testing.assert_allclose(t.magnetic_field_eci, env.field_at_grid(3), rtol=1e-12, atol=0)
    assert t.magnetic_field_eci[2] > 0  # IGRF: northward near the equator, opposite to the thesis dipole
