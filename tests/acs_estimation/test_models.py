"""On-board field and orbit models against analytic values."""

import math

import numpy as np
import pytest

from acs_node.estimation.field_model import DipoleFieldModel
from acs_node.estimation.orbit import OrbitKnowledge

MU = 3.98199e14
R = 7371e3


def test_dipole_equator_and_pole() -> None:
    f = DipoleFieldModel()
    b0 = 1e-7 * 7.72e22 / R**3  # mu0/4pi |m| / r^3 = 1.928e-5 T
    np.testing.assert_allclose(f.field_eci([R, 0.0, 0.0]), [0.0, 0.0, -b0], rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(f.field_eci([0.0, 0.0, R]), [0.0, 0.0, 2.0 * b0], rtol=1e-12)
    assert b0 == pytest.approx(1.928e-5, rel=1e-3)
    # 45 deg latitude: B = b0 (3 (m.r) r - m) with m = z
    r = R * np.array([math.sqrt(0.5), 0.0, math.sqrt(0.5)])
    np.testing.assert_allclose(f.field_eci(r), b0 * np.array([1.5, 0.0, 0.5]), rtol=1e-12)
    np.testing.assert_allclose(DipoleFieldModel(sign="physical").field_eci(r), -f.field_eci(r))
    with pytest.raises(ValueError):
        DipoleFieldModel(sign="north")


def test_onboard_igrf_synthesis_equals_ppigrf() -> None:
    """The flight software's own spherical-harmonic sum against ppigrf's at random points, degree
    13 and a truncated 8 (which differs from the full model by tens of nT at 700-1700 km)."""
    from datetime import datetime

    import ppigrf

    from acs_node.estimation.field_model import onboard_field_model
    from acs_node.estimation.igrf_onboard import IgrfOnboard

    epoch = "2026-03-20T12:00:00"
    rng = np.random.default_rng(7)
    radius = 6.371e6 + rng.uniform(0.7e6, 1.7e6, 30)
    colat, lon = rng.uniform(0.05, math.pi - 0.05, 30), rng.uniform(-math.pi, math.pi, 30)
    for degree in (13, 8):
        model = IgrfOnboard(epoch, degree)
        mine = np.array([model.field_spherical(r, c, o) for r, c, o in zip(radius, colat, lon, strict=True)])
        ref = ppigrf.igrf_gc(
            radius / 1e3, np.degrees(colat), np.degrees(lon), datetime(2026, 3, 20, 12), max_degree=degree
        )
        ref = 1e-9 * np.stack([c.reshape(-1) for c in ref], axis=1)
        np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-15)
    full, truncated = IgrfOnboard(epoch, 13), IgrfOnboard(epoch, 8)
    d = [
        np.linalg.norm(np.subtract(full.field_spherical(r, c, o), truncated.field_spherical(r, c, o)))
        for r, c, o in zip(radius, colat, lon, strict=True)
    ]
    assert 1e-9 < max(d) < 2e-7
    # the axial dipole the feed-forward takes: g10 < 0 (physical sign), |m| close to the thesis's 7.72e22
    m_z = onboard_field_model("igrf", 7.72e22, epoch, 13).axial_dipole_a_m2
    assert -7.8e22 < m_z < -7.4e22
    assert onboard_field_model("dipole", 7.72e22, epoch, 13).axial_dipole_a_m2 == -7.72e22
    with pytest.raises(ValueError, match="estimator.field_model"):
        onboard_field_model("wmm", 7.72e22, epoch, 13)


def kepler(a: float, e: float, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Elliptic orbit in an inclined plane (periapsis at t = 0)."""
    n = math.sqrt(MU / a**3)
    M = n * t
    E = M
    for _ in range(30):
        E -= (E - e * math.sin(E) - M) / (1.0 - e * math.cos(E))
    p = np.array([a * (math.cos(E) - e), a * math.sqrt(1 - e * e) * math.sin(E), 0.0])
    edot = n / (1.0 - e * math.cos(E))
    v = np.array([-a * math.sin(E) * edot, a * math.sqrt(1 - e * e) * math.cos(E) * edot, 0.0])
    i = math.radians(99.5)
    rot = np.array([[1, 0, 0], [0, math.cos(i), -math.sin(i)], [0, math.sin(i), math.cos(i)]])
    return rot @ p, rot @ v


def test_orbit_between_fixes_matches_kepler() -> None:
    orb = OrbitKnowledge(MU)
    assert orb.position_velocity(0) is None and not orb.valid
    a, e = 7371e3, 0.01
    worst = 0.0
    for k in range(0, 120):  # 1 Hz fixes, queried at 0.1 s between them
        r, v = kepler(a, e, float(k))
        orb.gps(k * 1_000_000_000, r, v, True)
        for j in range(10):
            t = k + 0.1 * j
            rp, _vp = orb.position_velocity(round(t * 1e9))
            worst = max(worst, float(np.linalg.norm(rp - kepler(a, e, t)[0])))
    assert worst < 1e-3  # m
    rp, _ = orb.position_velocity(round(119e9 + 600e9))  # 600 s coast
    assert np.linalg.norm(rp - kepler(a, e, 719.0)[0]) < 0.5
    orb.gps(200 * 10**9, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], False)  # no-fix samples are ignored
    assert orb.last_fix_ns == 119 * 10**9
