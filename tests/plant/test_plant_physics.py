"""Physics checks of the integrated plant: conservation, dissipation, torques, orbit, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant_interface import ActuatorInput, PlantStateError

NUTATION_BODY = (0.002, 0.0, 0.0)  # rad/s added to the 0.1 rad/s spin: excites membrane motion

# isolated-physics switches: no gravity, no field, no damping; the thesis integrator (RK4): without
# dampers the default leapfrog is refused (tension-only kink, docs/plant.md sec. 10)
QUIET = {
    "physics.gravity": False,
    "field.model": "off",
    "physics.structural_damping": False,
    "integrator.formulation": "reference",
}


def _command(mtq: tuple[float, float, float] = (0.0, 0.0, 0.0), current: float = 0.0) -> ActuatorInput:
    return ActuatorInput(mtq_dipole_body=np.array(mtq, dtype=float), loop_currents=np.full(4, current))


def test_conservation_without_gravity_field_damping() -> None:
    """20 s, RK4 at 5e-4 s: |dH|/|H| < 1e-11 and |dE|/E < 1e-6 (measured 3e-14 and 6e-8)."""
    plant = MembranePlant.from_yaml(overrides=QUIET, initial_angular_velocity_offset_body=NUTATION_BODY)
    e0, h0 = plant.truth().energy_j, plant.angular_momentum_eci()
    for _ in range(4):
        plant.advance(5.0, _command())
        truth = plant.truth()
        assert abs(truth.energy_j - e0) / e0 < 1e-6
        assert float(np.linalg.norm(plant.angular_momentum_eci() - h0)) / float(np.linalg.norm(h0)) < 1e-11
    assert float(np.abs(truth.membrane_positions_body[:, 2]).max()) > 0.05  # the membrane did move


@pytest.mark.parametrize("formulation", ["reference", "leapfrog"])
def test_damping_dissipates_monotonically(formulation: str) -> None:
    overrides = dict(QUIET, **{"physics.structural_damping": True, "integrator.formulation": formulation})
    plant = MembranePlant.from_yaml(overrides=overrides, initial_angular_velocity_offset_body=NUTATION_BODY)
    energies = [plant.truth().energy_j]
    for _ in range(40):
        plant.advance(0.25, _command())
        energies.append(plant.truth().energy_j)
    steps = np.diff(energies)
    assert float(steps.max()) <= 1e-12 * energies[0]  # non-increasing (round-off allowance)
    assert energies[-1] < energies[0]


def test_leapfrog_conserves_momentum_and_dissipates_like_the_reference() -> None:
    """Damped, no gravity or field, nutation: angular momentum is conserved (internal forces only)
    and the energy decays as in RK4 (measured over 200 s: -2.235e-5 vs -2.208e-5 of E)."""
    runs = {}
    for formulation in ("reference", "leapfrog"):
        overrides = dict(QUIET, **{"physics.structural_damping": True, "integrator.formulation": formulation})
        plant = MembranePlant.from_yaml(
            overrides=overrides, initial_angular_velocity_offset_body=NUTATION_BODY
        )
        e0, h0 = plant.truth().energy_j, plant.angular_momentum_eci()
        plant.advance(60.0, _command())
        dh = float(np.linalg.norm(plant.angular_momentum_eci() - h0)) / float(np.linalg.norm(h0))
        runs[formulation] = (plant.truth().energy_j - e0) / e0, dh
    (de_ref, _), (de_lf, dh_lf) = runs["reference"], runs["leapfrog"]
    assert dh_lf < 1e-11
    assert de_ref < 0 and abs(de_lf / de_ref - 1.0) < 0.05


def test_leapfrog_without_damping_is_refused_with_the_reason() -> None:
    from sim_node.plant.parameters import ParameterError

    for overrides in ({"physics.structural_damping": False}, {"membrane.damping_ratio": 0.001}):
        with pytest.raises(ParameterError, match=r"leapfrog.*needs physics.structural_damping.*reference"):
            MembranePlant.from_yaml(overrides=overrides)


@pytest.fixture(scope="module")
def uniform_field_plant() -> MembranePlant:
    overrides = dict(QUIET, **{"field.model": "uniform", "field.uniform_field_eci_t": [2e-5, 0.0, 0.0]})
    return MembranePlant.from_yaml(overrides=overrides, initial_tilt_deg=0.0)


def test_mtq_torque_is_m_cross_b(uniform_field_plant: MembranePlant) -> None:
    plant = MembranePlant(uniform_field_plant.params, initial_tilt_deg=0.0)
    b_eci = np.array([2e-5, 0.0, 0.0])
    # instantaneous hub rate change: I_h w_dot = m_b x B_b at a steady principal-axis spin
    mtq = np.array([60.0, -30.0, 100.0])
    dy = plant.state_derivative(_command(tuple(mtq)))
    truth = plant.truth()
    b_body = truth.magnetic_field_body
    expected = np.linalg.solve(plant.geometry.hub_inertia_kg_m2, np.cross(mtq, b_body))
    np.testing.assert_allclose(dy[-3:], expected, rtol=1e-9, atol=1e-15)
    # angular momentum over 2 s with the dipole along the spin axis: dH = (m_in x B) t
    h0 = plant.angular_momentum_eci()
    m_in = 100.0 * truth.spin_axis_eci
    plant.advance(2.0, _command((0.0, 0.0, 100.0)))
    dh = plant.angular_momentum_eci() - h0
    np.testing.assert_allclose(dh, np.cross(m_in, b_eci) * 2.0, rtol=1e-3, atol=1e-9)


def test_loop_currents_act_as_dipole_i_a_zb(uniform_field_plant: MembranePlant) -> None:
    plant = MembranePlant(uniform_field_plant.params, initial_tilt_deg=0.0)
    b_eci = np.array([2e-5, 0.0, 0.0])
    truth0 = plant.truth()
    h0 = plant.angular_momentum_eci()
    current = 1.0
    plant.advance(2.0, _command(current=current))
    dh = plant.angular_momentum_eci() - h0
    loop_dipole = current * 225.0 * truth0.spin_axis_eci  # A_w = 225 m^2, +z_b for I > 0
    np.testing.assert_allclose(dh, np.cross(loop_dipole, b_eci) * 2.0, rtol=2e-3, atol=1e-9)
    # closed loops in a uniform field: no net force, the CM stays on the reference orbit
    _, v_ref = plant.reference_orbit_eci()
    assert float(np.linalg.norm(plant.truth().velocity_eci - v_ref)) < 1e-9


def test_dipole_field_sign_and_magnitude() -> None:
    for sign, expected_z in (("thesis", -1.928e-5), ("physical", 1.928e-5)):
        params_over = {"orbit.inclination_deg": 0.0, "field.dipole_sign": sign}
        plant = MembranePlant.from_yaml(overrides=params_over, initial_tilt_deg=0.0)
        b = plant.truth().magnetic_field_eci  # CM on the equator at t = 0
        assert b[2] == pytest.approx(expected_z, rel=1e-3)
        assert abs(b[0]) < 1e-12 and abs(b[1]) < 1e-12


def test_gravity_gives_the_kepler_period() -> None:
    """CM started 1 km above the reference orbit, circular: fitted mean motion = sqrt(mu / a^3)."""
    overrides = {"field.model": "off"}
    probe = MembranePlant.from_yaml(overrides=overrides, initial_tilt_deg=0.0)
    mu, r0 = probe.params.orbit.mu_m3_s2, probe.params.orbit.radius_m
    axes = probe.base_axes_eci()
    dr = 1000.0
    dv = math.sqrt(mu / (r0 + dr)) - math.sqrt(mu / r0)
    plant = MembranePlant(
        probe.params,
        initial_tilt_deg=0.0,
        initial_cm_offset_eci=dr * axes[:, 0],
        initial_cm_velocity_offset_eci=dv * axes[:, 1],
    )
    times, angles, radii = [], [], []
    for _ in range(10):
        plant.advance(2.0, _command())
        r = plant.truth().position_eci
        times.append(plant.time_s)
        angles.append(math.atan2(float(r @ axes[:, 1]), float(r @ axes[:, 0])))
        radii.append(float(np.linalg.norm(r)))
    n_fit = float(np.polyfit(times, angles, 1)[0])
    n_kepler = math.sqrt(mu / (r0 + dr) ** 3)
    period_error = abs(2 * math.pi / n_fit - 2 * math.pi / n_kepler) / (2 * math.pi / n_kepler)
    assert period_error < 1e-7  # the reference orbit's period differs by 2e-4
    np.testing.assert_allclose(radii, r0 + dr, atol=1e-3)


def test_bit_identical_runs() -> None:
    overrides = {"physics.gravity": True, "field.model": "dipole"}
    runs = []
    for _ in range(2):
        plant = MembranePlant.from_yaml(overrides=overrides, initial_tilt_deg=10.0)
        plant.advance(0.5, _command((10.0, 0.0, 20.0), 1.0))
        plant.advance(0.5, _command((0.0, -5.0, 0.0), -0.5))
        runs.append((plant.state_vector(), plant.truth()))
    (y1, t1), (y2, t2) = runs
    assert np.array_equal(y1, y2)
    for field in ("hub_attitude_eci", "membrane_positions_body", "position_eci", "magnetic_field_eci"):
        assert np.array_equal(getattr(t1, field), getattr(t2, field))
    assert t1.energy_j == t2.energy_j and t1.time_s == t2.time_s == 1.0


def test_non_finite_state_raises_and_restores() -> None:
    plant = MembranePlant.from_yaml(initial_tilt_deg=0.0)
    before = plant.state_vector()
    with pytest.raises(PlantStateError):
        plant.advance(0.2, _command(current=float("nan")))
    assert np.array_equal(plant.state_vector(), before) and plant.time_s == 0.0
    bad = before.copy()
    bad[5] = np.inf
    plant.set_state_vector(bad)
    with pytest.raises(PlantStateError):
        plant.advance(0.01, _command())
    with pytest.raises(ValueError, match="loop_currents"):
        plant.advance(0.01, ActuatorInput(mtq_dipole_body=np.zeros(3), loop_currents=np.zeros(3)))


def test_partial_step_and_protocol() -> None:
    plant = MembranePlant.from_yaml(initial_tilt_deg=0.0)
    assert plant.loop_count == 4 and plant.particle_count == 221
    plant.advance(0.0123, _command())
    assert plant.time_s == pytest.approx(0.0123)
    truth = plant.truth()
    assert truth.membrane_positions_body.shape == (221, 3)
    assert np.all(np.isfinite(truth.membrane_positions_body))


def test_gravity_gradient_torque_sign() -> None:
    """Hub rate change at t = 0 is I_h^-1 (+3 mu / r^5 r_b x I_h r_b) (3-39 with the sign erratum).

    At the steady spin the membrane loads on the hub are symmetric (no net moment) and w x I w = 0,
    so the gravity-gradient torque is the only term.
    """
    plant = MembranePlant.from_yaml(
        overrides={"field.model": "off"}, initial_tilt_deg=30.0, initial_tilt_axis=(0.0, 1.0, 0.0)
    )
    dy = plant.state_derivative(plant.zero_command())
    nf = plant.geometry.free.size
    y = plant.state_vector()
    r_ref, _ = plant.reference_orbit_eci()
    rot = plant.truth()
    from membrane_sil.quaternion import to_matrix

    r_body = to_matrix(rot.hub_attitude_eci).T @ (r_ref + y[6 * nf : 6 * nf + 3])
    inertia = plant.geometry.hub_inertia_kg_m2
    mu = plant.params.orbit.mu_m3_s2
    torque = 3.0 * mu / np.linalg.norm(r_body) ** 5 * np.cross(r_body, inertia @ r_body)
    assert float(np.linalg.norm(torque)) > 1e-7  # N m: non-trivial at 30 deg tilt
    np.testing.assert_allclose(dy[-3:], np.linalg.solve(inertia, torque), rtol=1e-6, atol=1e-12)


def test_single_loop_current_sign(uniform_field_plant: MembranePlant) -> None:
    """One loop (quadrant 1, 56.25 m^2) with +1 A acts as a +z_b dipole of 56.25 A m^2."""
    plant = MembranePlant(uniform_field_plant.params, initial_tilt_deg=0.0)
    b_eci = np.array([2e-5, 0.0, 0.0])
    spin_axis = plant.truth().spin_axis_eci
    h0 = plant.angular_momentum_eci()
    plant.advance(1.0, ActuatorInput(mtq_dipole_body=np.zeros(3), loop_currents=np.array([1.0, 0, 0, 0])))
    dh = plant.angular_momentum_eci() - h0
    np.testing.assert_allclose(dh, np.cross(56.25 * spin_axis, b_eci), rtol=2e-3, atol=1e-9)


def test_lvlh_base_attitude() -> None:
    plant = MembranePlant.from_yaml(overrides={"initial.base_attitude": "lvlh"}, initial_tilt_deg=0.0)
    truth = plant.truth()
    nadir = -truth.position_eci / np.linalg.norm(truth.position_eci)
    np.testing.assert_allclose(truth.spin_axis_eci, nadir, atol=1e-9)
    n_o = plant.params.orbit.mean_motion_rad_s
    np.testing.assert_allclose(truth.hub_angular_velocity_body, [n_o, 0.0, 0.1], atol=1e-15)
