import math

import numpy as np
import pytest

from membrane_sil.astro import in_cylindrical_shadow, parse_epoch, sun_direction_eci


def test_equinox_and_solstice() -> None:
    # March equinox 2026-03-20 14:46 UTC: Sun on the eci x axis (formula good to 0.01 deg)
    s = sun_direction_eci(parse_epoch("2026-03-20T14:46:00"))
    assert math.degrees(math.acos(s[0])) < 0.05
    # June solstice 2026-06-21 08:24 UTC: declination = obliquity
    s = sun_direction_eci(parse_epoch("2026-06-21T08:24:00"))
    assert math.degrees(math.asin(s[2])) == pytest.approx(23.436, abs=0.01)
    assert np.linalg.norm(s) == pytest.approx(1.0)


def test_cylindrical_shadow() -> None:
    sun = np.array([1.0, 0.0, 0.0])
    r = 7.0e6
    assert in_cylindrical_shadow(np.array([-r, 0.0, 0.0]), sun, 6.378e6)
    assert not in_cylindrical_shadow(np.array([r, 0.0, 0.0]), sun, 6.378e6)
    assert not in_cylindrical_shadow(np.array([-r, 0.0, 6.5e6]), sun, 6.378e6)


def test_bad_epoch() -> None:
    with pytest.raises(ValueError, match="ISO 8601"):
        parse_epoch("yesterday")


def test_gmst_and_ground_point() -> None:
    from membrane_sil.astro import ecef_to_eci, geodetic_to_ecef, gmst_rad, reflection_normal

    # Vallado example 3-5: 1992-08-20 12:14 UT1 -> GMST 152.578787886 deg
    assert math.degrees(gmst_rad(parse_epoch("1992-08-20T12:14:00"))) == pytest.approx(
        152.578787886, abs=1e-4
    )
    r = geodetic_to_ecef(0.0, 0.0, 0.0)
    np.testing.assert_allclose(r, [6378137.0, 0.0, 0.0])
    jd = parse_epoch("2026-03-20T12:00:00")
    assert np.linalg.norm(ecef_to_eci(r, jd)) == pytest.approx(6378137.0)
    # a mirror reflects the Sun's light onto the target: the reflected ray points at the target
    sun = np.array([1.0, 0.0, 0.0])
    sat = np.array([7.0e6, 0.0, 0.0])
    target = np.array([6.4e6, 1.0e5, 0.0])
    n = reflection_normal(sun, sat, target)
    incoming = -sun
    reflected = incoming - 2.0 * float(incoming @ n) * n
    to_target = (target - sat) / np.linalg.norm(target - sat)
    np.testing.assert_allclose(reflected, to_target, atol=1e-12)
