"""Long plant runs (MEMBRANE_SIL_SLOW=1): 600 s conservation and the thesis gravity-only case."""

from __future__ import annotations

import numpy as np
import pytest

from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant_interface import ActuatorInput

ZERO = ActuatorInput(mtq_dipole_body=np.zeros(3), loop_currents=np.zeros(4))

# isolated-physics switches: no gravity, no field, no damping
QUIET = {
    "physics.gravity": False,
    "field.model": "off",
    "physics.structural_damping": False,
    "integrator.formulation": "reference",  # undamped: the thesis integrator (docs/plant.md sec. 10)
}


@pytest.mark.slow
def test_600s_conservation_without_gravity_field_damping() -> None:
    """600 s (1.2e6 RK4 steps, ~1 min): |dH|/|H| < 1e-10, |dE|/E < 1e-4 (see docs/plant.md)."""
    plant = MembranePlant.from_yaml(overrides=QUIET, initial_angular_velocity_offset_body=(0.002, 0.0, 0.0))
    e0, h0 = plant.truth().energy_j, plant.angular_momentum_eci()
    worst_e = worst_h = 0.0
    for _ in range(60):
        plant.advance(10.0, ZERO)
        worst_e = max(worst_e, abs(plant.truth().energy_j - e0) / e0)
        worst_h = max(worst_h, float(np.linalg.norm(plant.angular_momentum_eci() - h0) / np.linalg.norm(h0)))
    print(f"600 s: max |dE|/E = {worst_e:.3e}, max |dH|/|H| = {worst_h:.3e}")
    assert worst_h < 1e-10
    assert worst_e < 1e-4


@pytest.mark.slow
def test_gravity_only_tilted_spin_stays_tilted() -> None:
    """Thesis §4.4.3 (V9, V11): 10 deg tilt, gravity only, i = 99.5 deg; tilt stays ~10 deg, corner < 1 cm."""
    plant = MembranePlant.from_yaml(overrides={"field.model": "off"}, initial_tilt_deg=10.0)
    normal = plant.base_axes_eci()[:, 2]
    rest_z = plant.truth().membrane_positions_body[0, 2]
    corner_max = 0.0
    tilts = []
    for _ in range(60):
        plant.advance(5.0, ZERO)
        truth = plant.truth()
        corner_max = max(corner_max, abs(truth.membrane_positions_body[0, 2] - rest_z))
        tilts.append(np.degrees(np.arccos(np.clip(truth.spin_axis_eci @ normal, -1, 1))))
    print(f"300 s: corner P11 max |dz| = {corner_max:.4e} m, tilt {min(tilts):.3f}..{max(tilts):.3f} deg")
    assert 9.0 < min(tilts) and max(tilts) < 11.0
    assert corner_max < 0.01


@pytest.mark.slow
def test_earth_pointing_feed_forward() -> None:
    """Thesis §5.2.2 (V26, V27), i = 0, 600 s: the (5-9)-(5-10) feed-forward keeps z_b on nadir.

    Measured: max nadir angle 0.36 deg (thesis 0.371), corner 0.27 m (thesis 0.261); without the
    command the inertially fixed spin axis is 34 deg (= n_o t) off nadir after 600 s.
    """
    plant = MembranePlant.from_yaml(
        overrides={"orbit.inclination_deg": 0.0, "initial.base_attitude": "lvlh"}, initial_tilt_deg=0.0
    )
    geo, orbit = plant.geometry, plant.params.orbit
    pos, mass = geo.rest_positions_body, geo.particle_mass_kg
    sum_mx2 = float((mass * pos[:, 0] ** 2).sum())
    i_s = plant.params.hub.inertia_diag_kg_m2[2] + float((mass * (pos[:, 0] ** 2 + pos[:, 1] ** 2)).sum())
    b0 = float(np.linalg.norm(plant.truth().magnetic_field_eci))
    rate = orbit.mean_motion_rad_s * plant.params.initial.spin_rate_radps
    mbz = rate * (i_s - 2.0 * sum_mx2) / b0  # (5-9): 488 A m^2
    current = 2.0 * rate * sum_mx2 / (b0 * float(geo.loop_area_m2.sum()))  # (5-10): 2.19 A (layout A)
    assert mbz == pytest.approx(488.0, abs=1.0)
    command = ActuatorInput(mtq_dipole_body=np.array([0.0, 0.0, mbz]), loop_currents=np.full(4, current))
    worst = 0.0
    for _ in range(60):
        plant.advance(10.0, command)
        truth = plant.truth()
        nadir = -truth.position_eci / np.linalg.norm(truth.position_eci)
        worst = max(worst, float(np.degrees(np.arccos(np.clip(truth.spin_axis_eci @ nadir, -1.0, 1.0)))))
    print(f"earth pointing 600 s: max nadir angle {worst:.3f} deg")
    assert worst < 1.0
