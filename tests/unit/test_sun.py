import math

import numpy as np
import pytest

from sim_node.sun import in_cylindrical_shadow, parse_epoch, sun_direction_eci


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
