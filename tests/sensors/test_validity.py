"""Validity: star-tracker rate limit and Sun/Earth cones, sun-sensor eclipse and FOV, GPS first fix."""

from __future__ import annotations

import math

import numpy as np
import pytest

from membrane_sil import quaternion as Q
from sensors_node.models.gps import GpsModel
from sensors_node.models.membrane_camera import MembraneCameraModel
from sensors_node.models.star_tracker import StarTrackerModel
from sensors_node.models.sun_sensor import SunSensorModel
from tests.sensors.conftest import R_ORBIT, rng, samples, truth

DEG = math.pi / 180.0


def _st_valid(params: dict, n: int = 12, **kw: object) -> list[bool]:
    st = StarTrackerModel(params["star_tracker"], rng(1))
    return [m.value["valid"] for m in samples(st, n, 0.25, **kw)]


def test_star_tracker_acquires_after_one_second(params: dict) -> None:
    v = _st_valid(params)
    assert v == [False] * 4 + [True] * 8  # 0, 0.25, 0.5, 0.75 s acquiring; valid from 1.0 s


@pytest.mark.parametrize(("rate_deg_s", "valid"), [(5.73, True), (9.9, True), (10.1, False), (20.0, False)])
def test_star_tracker_rate_limit(params: dict, rate_deg_s: float, valid: bool) -> None:
    v = _st_valid(params, w=[0.0, 0.0, rate_deg_s * DEG])
    assert v[-1] is valid and (valid or not any(v))


def test_star_tracker_invalid_output_has_no_information(params: dict) -> None:
    st = StarTrackerModel(params["star_tracker"], rng(1))
    m = st.sample(truth(0.0, w=[0.0, 0.3, 0.0]))
    assert m.value["valid"] is False
    assert np.array_equal(m.value["orientation"], [0, 0, 0, 1]) and np.allclose(m.value["sigma"], math.pi)
    assert st.last_reason == "rate"


@pytest.mark.parametrize(
    ("sun_angle_deg", "eclipse", "valid"), [(29.0, False, False), (31.0, False, True), (5.0, True, True)]
)
def test_star_tracker_sun_cone(params: dict, sun_angle_deg: float, eclipse: bool, valid: bool) -> None:
    """Boresight = body z = eci z at identity attitude; the Sun 29° off it is inside the 30° cone.
    In eclipse the Earth hides the Sun, so the Sun cone does not apply."""
    params["star_tracker"]["boresight_body"] = [0.0, 0.0, 1.0]  # the geometry below is about +z
    a = sun_angle_deg * DEG
    v = _st_valid(params, sun=[0.0, math.sin(a), math.cos(a)], eclipse=eclipse)
    assert v[-1] is valid


@pytest.mark.parametrize(("nadir_angle_deg", "valid"), [(69.0, False), (71.0, True), (30.0, False)])
def test_star_tracker_earth_cone(params: dict, nadir_angle_deg: float, valid: bool) -> None:
    """The Earth's angular radius at 7371 km is asin(6371/7371) = 59.81°: the limb is 10° from the
    boresight when the nadir is 69.81° from it."""
    params["star_tracker"]["boresight_body"] = [0.0, 0.0, 1.0]  # the geometry below is about +z
    a = nadir_angle_deg * DEG
    r = -R_ORBIT * np.array([math.sin(a), 0.0, math.cos(a)])  # nadir at angle a from eci z
    v = _st_valid(params, r=r, sun=[0.0, 1.0, 0.0])
    assert v[-1] is valid


def test_star_tracker_cone_uses_boresight_parameter(params: dict) -> None:
    """With the boresight on body +x the same geometry (Sun along eci z) is valid; a 90° body rotation
    about y that brings +x onto the Sun makes it invalid."""
    params["star_tracker"]["boresight_body"] = [1.0, 0.0, 0.0]
    assert _st_valid(params, sun=[0.0, 0.0, 1.0], r=[0.0, R_ORBIT, 0.0])[-1] is True
    q = Q.from_axis_angle([0.0, 1.0, 0.0], -math.pi / 2)  # body x -> eci z
    assert _st_valid(params, q=q, sun=[0.0, 0.0, 1.0], r=[0.0, R_ORBIT, 0.0])[-1] is False


def test_star_tracker_reacquires_after_dropout(params: dict) -> None:
    st = StarTrackerModel(params["star_tracker"], rng(1))
    rates = [0.0] * 8 + [0.3] * 4 + [0.0] * 8
    v = [st.sample(truth(k * 0.25, w=[0.0, 0.0, w])).value["valid"] for k, w in enumerate(rates)]
    assert v[8:12] == [False] * 4 and v[12:16] == [False] * 4 and v[16:] == [True] * 4


def test_star_tracker_rate_limit_8hz(params: dict) -> None:
    params["star_tracker"]["rate_hz"] = 8.0
    StarTrackerModel(params["star_tracker"], rng(1))
    params["star_tracker"]["rate_hz"] = 10.0
    with pytest.raises(ValueError, match="rate_hz"):
        StarTrackerModel(params["star_tracker"], rng(1))


@pytest.mark.parametrize(
    ("angle_deg", "eclipse", "valid"),
    [(0.0, False, True), (59.0, False, True), (61.0, False, False), (0.0, True, False)],
)
def test_sun_sensor_fov_and_eclipse(params: dict, angle_deg: float, eclipse: bool, valid: bool) -> None:
    ss = SunSensorModel(params["sun_sensor"], rng(5))
    a = angle_deg * DEG
    m = ss.sample(truth(0.0, sun=[math.sin(a), 0.0, math.cos(a)], eclipse=eclipse))
    assert m.value["valid"] is valid
    if valid:
        assert math.isclose(float(np.linalg.norm(m.value["direction"])), 1.0)
    else:
        assert np.array_equal(m.value["direction"], np.zeros(3))


@pytest.mark.parametrize(("start", "ttff"), [("warm", 60), ("cold", 540)])
def test_gps_no_fix_before_first_fix(params: dict, start: str, ttff: int) -> None:
    params["gps"]["start"] = start
    gps = GpsModel(params["gps"], rng(3))
    fix = [m.value["fix"] for m in samples(gps, 600, 1.0)]
    assert not any(fix[:ttff]) and all(fix[ttff:])


def test_gps_power_on_time_and_velocity_range(params: dict) -> None:
    params["gps"]["power_on_s"] = 100.0
    gps = GpsModel(params["gps"], rng(3))
    fix = [m.value["fix"] for m in samples(gps, 200, 1.0)]
    assert not any(fix[:160]) and all(fix[160:])
    assert gps.sample(truth(300.0, v=[0.0, 12000.0, 0.0])).value["fix"] is False  # beyond the range
    nofix = GpsModel(params["gps"], rng(3)).sample(truth(0.0)).value
    assert np.array_equal(nofix["position"], np.zeros(3)) and nofix["fix"] is False


def test_membrane_camera_tracking_window(params: dict) -> None:
    from sensors_node.models import design_positions

    cam = MembraneCameraModel(params["membrane_camera"], rng(4))
    pos = design_positions()
    pos[120, 2] += 1.5  # corner 120 (7.5, 7.5) 1.5 m out of plane: outside the 1 m window
    m = cam.sample(truth(0.0, positions=pos))
    assert m.value["valid"] is False
    k = list(m.value["indices"]).index(120)
    assert math.isclose(m.value["displacement"][k, 2], 1.0)


def test_star_tracker_status_says_why_there_is_no_solution(params: dict) -> None:
    """StarTrackerAttitude.status: 0 ok, 1 Sun, 2 Earth, 3 rate, 4 acquiring, 5 no output (off)."""
    from membrane_sil.star_tracker_status import StarTrackerStatus as S

    STATUS_ACQUIRING, STATUS_OK, STATUS_RATE, STATUS_SUN = S.ACQUIRING, S.OK, S.RATE_LIMIT, S.SUN_EXCLUSION

    params["star_tracker"]["boresight_body"] = [0.0, 0.0, 1.0]
    st = StarTrackerModel(params["star_tracker"], rng(1))
    status = [m.value["status"] for m in samples(st, 6, 0.25)]
    assert status == [STATUS_ACQUIRING] * 4 + [STATUS_OK] * 2
    st = StarTrackerModel(params["star_tracker"], rng(1))
    assert st.sample(truth(0.0, sun=[0.0, 0.1, 1.0])).value["status"] == STATUS_SUN
    assert st.sample(truth(0.25, w=[0.0, 0.3, 0.0])).value["status"] == STATUS_RATE
