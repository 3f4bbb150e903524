"""The truth environment: IGRF-14 through ppigrf in eci, the J2 orbit, and the tabulated plant path."""

from __future__ import annotations

import math
from datetime import datetime

import numpy as np
import pytest

from membrane_sil import astro
from sim_node.environment.constants import GM_EARTH_M3PS2, J2_EARTH, J2_REFERENCE_RADIUS_M
from sim_node.environment.igrf_field import IgrfField, check_validity
from sim_node.environment.orbit_j2 import J2Orbit
from sim_node.environment.truth_environment import EnvironmentSpec
from sim_node.plant.forces import FIELD_TABLE, ORBIT_TABLE
from sim_node.plant.membrane_plant import MembranePlant, create, orbit_plane_axes_eci
from sim_node.plant.parameters import DEFAULT_PARAMS_PATH, load_parameters
from sim_node.plant_interface import ActuatorInput

EPOCH = "2026-03-20T12:00:00"


def _degree_one_coefficients(epoch: datetime) -> tuple[float, float, float]:
    """g10, g11, h11 (nT) linearly interpolated in time from the IGRF-14 table (2025, 2030)."""
    from ppigrf.ppigrf import read_shc

    g, h = read_shc()
    t0, t1 = datetime(2025, 1, 1), datetime(2030, 1, 1)
    f = (epoch - t0).total_seconds() / (t1 - t0).total_seconds()

    def at(table: object, key: tuple[int, int]) -> float:
        col = table[key]  # type: ignore[index]
        return float((1 - f) * col.loc[t0] + f * col.loc[t1])

    return at(g, (1, 0)), at(g, (1, 1)), at(h, (1, 1))


def test_igrf_degree_one_is_the_dipole_of_its_coefficients() -> None:
    """Degree 1 of the field in eci against the closed-form dipole of (g10, g11, h11): checks the
    Earth rotation (GMST), the spherical-to-Cartesian components and the units independently of
    ppigrf's Legendre functions."""
    field = IgrfField(EPOCH, max_degree=1)
    g10, g11, h11 = _degree_one_coefficients(datetime(2026, 3, 20, 12))
    d_ecef = np.array([g11, h11, g10])  # V = a^3 (d . r) / r^3 -> B = (a/r)^3 (3 (d.u) u - d)
    a = 6371.2e3
    rng = np.random.default_rng(4)
    times = rng.uniform(0.0, 86400.0, 20)
    positions = rng.normal(size=(20, 3))
    positions *= (7.0e6 + 1.0e6 * rng.uniform(size=20))[:, None] / np.linalg.norm(positions, axis=1)[:, None]
    b = field.field_eci(times, positions)
    for t, r, b_eci in zip(times, positions, b, strict=True):
        g = astro.gmst_rad(field.epoch_jd + t / 86400.0)
        rot = np.array([[math.cos(g), math.sin(g), 0.0], [-math.sin(g), math.cos(g), 0.0], [0.0, 0.0, 1.0]])
        r_ecef = rot @ r
        u = r_ecef / np.linalg.norm(r_ecef)
        expect_ecef = 1e-9 * (a / np.linalg.norm(r_ecef)) ** 3 * (3.0 * (d_ecef @ u) * u - d_ecef)
        np.testing.assert_allclose(b_eci, rot.T @ expect_ecef, rtol=1e-9, atol=1e-15)


def test_igrf_full_model_is_near_its_dipole_and_points_north() -> None:
    """The full model differs from its dipole by the non-dipole part (at 1000 km up to ~50 % of the
    dipole where the field is weak, the South Atlantic Anomaly), and at the equator the field points
    north (+z): the physical sign, the reverse of the thesis's dipole."""
    full, dipole = IgrfField(EPOCH), IgrfField(EPOCH, max_degree=1)
    r = np.array([[7.371e6 * math.cos(u), 7.371e6 * math.sin(u), 0.0] for u in np.linspace(0, 6, 12)])
    bf, bd = full.field_eci(np.zeros(12), r), dipole.field_eci(np.zeros(12), r)
    assert np.all(bf[:, 2] > 1.0e-5)
    rel = np.linalg.norm(bf - bd, axis=1) / np.linalg.norm(bd, axis=1)
    assert 0.01 < rel.max() < 0.6


def test_igrf_at_london_is_the_known_field() -> None:
    """Surface field at London (51.5 N geodetic ~ 51.3 N geocentric, 0 E) in 2026: about F = 48.9 uT,
    inclination 66.5 deg, declination +1 deg (BGS / World Magnetic Model 2025 charts)."""
    field = IgrfField(EPOCH)
    g = astro.gmst_rad(field.epoch_jd)
    lat = math.radians(51.3)
    e = 6371.2e3 * np.array([math.cos(lat), 0.0, math.sin(lat)])
    rot = np.array([[math.cos(g), math.sin(g), 0.0], [-math.sin(g), math.cos(g), 0.0], [0.0, 0.0, 1.0]])
    b_ecef = rot @ field.field_eci(np.zeros(1), (rot.T @ e)[None, :])[0]
    up, east = e / np.linalg.norm(e), np.array([0.0, 1.0, 0.0])
    north = np.cross(up, east)
    bn, be, bd = b_ecef @ north, b_ecef @ east, -(b_ecef @ up)
    assert 47.5e-6 < float(np.linalg.norm(b_ecef)) < 50.5e-6
    assert 65.5 < math.degrees(math.atan2(bd, math.hypot(bn, be))) < 67.5
    assert abs(math.degrees(math.atan2(be, bn))) < 3.0


def test_igrf_validity_window() -> None:
    check_validity("2026-03-20T12:00:00", 86400.0)
    for epoch, duration in (("2029-12-31T23:00:00", 7200.0), ("1899-12-31T00:00:00", 10.0)):
        with pytest.raises(ValueError, match="outside IGRF-14's validity"):
            check_validity(epoch, duration)


def _j2_energy(r: np.ndarray, v: np.ndarray) -> float:
    rn = float(np.linalg.norm(r))
    return (
        0.5 * float(v @ v)
        - GM_EARTH_M3PS2 / rn
        + GM_EARTH_M3PS2
        * J2_EARTH
        * J2_REFERENCE_RADIUS_M**2
        * (3.0 * r[2] ** 2 / rn**2 - 1.0)
        / (2.0 * rn**3)
    )


def test_j2_orbit_conserves_its_integrals_and_regresses_the_node() -> None:
    """Energy and h_z are integrals of the axisymmetric field; the node turns at the secular rate
    -(3/2) n J2 (R/a)^2 cos i (Vallado eq. 9-41), here checked over one orbit to 3 %."""
    a, inc = 7.378137e6, math.radians(99.5)
    axes = orbit_plane_axes_eci(inc, 0.0)
    v_circ = math.sqrt(GM_EARTH_M3PS2 / a)
    orbit = J2Orbit(a * axes[:, 0], v_circ * axes[:, 1], step_s=1.0)
    n = math.sqrt(GM_EARTH_M3PS2 / a**3)
    period = 2.0 * math.pi / n
    k_end = round(period)
    r0, v0 = orbit.state_at_grid(0)
    r1, v1 = orbit.state_at_grid(k_end)
    assert abs(_j2_energy(r1, v1) - _j2_energy(r0, v0)) < 1e-9 * abs(_j2_energy(r0, v0))
    hz0, hz1 = np.cross(r0, v0)[2], np.cross(r1, v1)[2]
    assert abs(hz1 - hz0) < 1e-10 * float(np.linalg.norm(np.cross(r0, v0)))
    node = np.cross([0.0, 0.0, 1.0], np.cross(r1, v1))
    raan = math.atan2(node[1], node[0])
    expect = -1.5 * n * J2_EARTH * (J2_REFERENCE_RADIUS_M / a) ** 2 * math.cos(inc) * k_end
    assert raan == pytest.approx(expect, rel=0.03)
    assert expect > 0.0  # sun-synchronous side: the node moves east


class _AnalyticTables:
    """The tables the plant's kernel reads, filled from the plant's own analytic orbit and dipole."""

    step_s = 0.1

    def __init__(self, plant: MembranePlant) -> None:
        self.plant = plant
        self.k_field = plant.kernel_model.field_dipole_z

    def grid_index(self, t: float) -> int:
        return math.floor(t / self.step_s + 1e-9)

    def _dipole(self, r: np.ndarray) -> np.ndarray:
        r2 = float(r @ r)
        k = -1.0 / (r2 * r2 * math.sqrt(r2))
        m = np.array([0.0, 0.0, self.k_field])
        return k * (r2 * m - 3.0 * (m @ r) * r)

    def orbit_segment(self, k: int, out: np.ndarray) -> None:
        r0, v0 = self.plant._circular_orbit(k * self.step_s)
        r1, v1 = self.plant._circular_orbit((k + 1) * self.step_s)
        out[:] = [k * self.step_s, self.step_s, *r0, *v0, *r1, *v1]

    def field_segment(self, k: int, out: np.ndarray) -> None:
        r0, _ = self.plant._circular_orbit(k * self.step_s)
        r1, _ = self.plant._circular_orbit((k + 1) * self.step_s)
        out[:] = [k * self.step_s, self.step_s, *self._dipole(r0), *self._dipole(r1)]


def test_tabulated_orbit_and_field_reproduce_the_analytic_plant() -> None:
    """The kernel's table path (Hermite orbit segment, field linear over a grid interval, |r_ref|
    from the segment) fed with the analytic orbit and dipole gives the analytic plant's motion:
    what remains: the table field is taken at the orbit point, the analytic one at the CM (metres
    away: ~4e-7 of B per metre), which moves the membrane by ~1e-9 m in 10 s."""
    params = load_parameters(overrides={"integrator.formulation": "leapfrog"})
    analytic = MembranePlant(params)
    tabulated = MembranePlant(params, environment=EnvironmentSpec("igrf", "j2", EPOCH), duration_s=30.0)
    assert tabulated.kernel_model.orbit_model == ORBIT_TABLE
    assert tabulated.kernel_model.field_model == FIELD_TABLE
    tabulated.environment = _AnalyticTables(tabulated)  # type: ignore[assignment]
    tabulated._load_environment_segment(0)
    tabulated.set_state_vector(analytic.state_vector())
    cmd = ActuatorInput(mtq_dipole_body=np.array([300.0, -200.0, 100.0]), loop_currents=np.full(4, 2.0))
    for _ in range(100):
        analytic.advance(0.1, cmd)
        tabulated.advance(0.1, cmd)
    a, t = analytic.truth(), tabulated.truth()
    np.testing.assert_allclose(t.position_eci, a.position_eci, rtol=0, atol=1e-6)
    np.testing.assert_allclose(t.magnetic_field_eci, a.magnetic_field_eci, rtol=0, atol=1e-14)
    np.testing.assert_allclose(t.hub_angular_velocity_body, a.hub_angular_velocity_body, rtol=0, atol=1e-11)
    np.testing.assert_allclose(t.membrane_positions_body, a.membrane_positions_body, rtol=0, atol=1e-8)


def test_igrf_j2_plant_runs_in_the_realistic_world() -> None:
    """create() with igrf + j2: EGM2008 constants, altitude above the WGS-84 equator, and the truth
    field is IGRF's at the orbit point (one advance across two grid intervals)."""
    from membrane_sil.params import load_yaml

    orbit = {"altitude_km": 1000.0, "inclination_deg": 99.5, "raan_deg": 0.0, "phase_deg": 0.0}
    initial = {
        "spin_rate_radps": 0.1,
        "tilt_deg": 10.0,
        "base_attitude": "orbit_plane",
        "transverse_rate_radps": [0, 0],
    }
    env = {"epoch_utc": EPOCH, "field_model": "igrf", "orbit_model": "j2", "igrf_max_degree": 13}
    plant = create(load_yaml(DEFAULT_PARAMS_PATH), orbit, initial, env, 10.0)
    assert plant.params.orbit.mu_m3_s2 == pytest.approx(GM_EARTH_M3PS2, rel=1e-12)
    assert plant.params.orbit.radius_m == pytest.approx(7378137.0)
    plant.advance(0.25, plant.zero_command())
    truth = plant.truth()
    assert plant.environment is not None
    r_ref, _ = plant.environment.reference_orbit(0.25)
    assert np.linalg.norm(truth.position_eci - r_ref) < 1.0
    b_igrf = plant.environment.igrf.field_eci(np.array([0.25]), r_ref[None, :])[0]  # type: ignore[union-attr]
    assert np.linalg.norm(truth.magnetic_field_eci - b_igrf) < 1e-12
