"""Faults (off, stuck, bias_step, spike, noise_scale), by method and by timeline; each clears.

A faulted and a clean suite with the same seed draw the same random numbers (the chain runs even while
a fault hides it), so outside the fault window the two runs are identical sample for sample."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from sensors_node.models import SensorSuite
from sensors_node.models.magnetometer import MagnetometerModel
from tests.sensors.conftest import rng, truth

KEY = {
    "gyro": "angular_velocity",
    "magnetometer": "field",
    "gps": "position",
    "star_tracker": "orientation",
    "sun_sensor": "direction",
    "membrane_camera": "displacement",
}
T0, T1 = 70.0, 75.0  # fault window, s (after the GPS first fix at 60 s)
SUN = [np.sin(np.radians(40.0)), 0.0, np.cos(np.radians(40.0))]  # in the sun-sensor FOV, off the ST cone


def _run(params: dict, steps: int = 800, actions: dict[int, Any] | None = None) -> dict[str, list]:
    suite = SensorSuite(params, 3)
    out: dict[str, list] = {}
    for k in range(steps):
        if actions and k in actions:
            actions[k](suite)
        for m in suite.sample(truth(k * 0.1, sun=SUN)):
            out.setdefault(m.sensor, []).append(m)
    return out


def _split(ms: list, t0: float = T0, t1: float = T1) -> tuple[list, list]:
    inside = [m for m in ms if t0 * 1e9 <= m.time_ns < t1 * 1e9]
    outside = [m for m in ms if not (t0 * 1e9 <= m.time_ns < t1 * 1e9)]
    return inside, outside


def _same(a: list, b: list, key: str) -> bool:
    return len(a) == len(b) and all(
        x.time_ns == y.time_ns and np.array_equal(x.value[key], y.value[key])
        for x, y in zip(a, b, strict=True)
    )


@pytest.fixture(scope="module")
def clean() -> dict[str, list]:
    from tests.sensors.conftest import default_params

    return _run(default_params())


def _timeline(params: dict, **entry: Any) -> dict[str, list]:
    params["faults"] = [{"t": T0, "duration_s": T1 - T0, **entry}]
    return _run(params)


@pytest.mark.parametrize("sensor", ["gyro", "magnetometer", "gps", "sun_sensor", "membrane_camera"])
def test_bias_step(params: dict, clean: dict, sensor: str) -> None:
    vec = [1e-3, -2e-3, 5e-4]
    f = _timeline(params, sensor=sensor, fault="bias_step", value=vec)
    key = KEY[sensor]
    fin, fout = _split(f[sensor])
    cin, cout = _split(clean[sensor])
    assert fin and _same(fout, cout, key)
    assert all(m.value.get("valid", m.value.get("fix", True)) for m in cin)
    for a, b in zip(fin, cin, strict=True):
        if sensor == "sun_sensor":  # a rotation vector: angle between the two = |vec|
            ang = np.arccos(np.clip(a.value[key] @ b.value[key], -1, 1))
            assert ang == pytest.approx(np.linalg.norm(np.cross(vec, b.value[key])), rel=1e-3)
        else:
            assert np.allclose(np.asarray(a.value[key]) - b.value[key], vec, atol=1e-12)


def test_star_tracker_bias_step_is_a_body_rotation(params: dict, clean: dict) -> None:
    from membrane_sil import quaternion as Q

    vec = np.array([1e-3, 0.0, -2e-3])
    f = _timeline(params, sensor="star_tracker", fault="bias_step", value=vec.tolist())
    fin, fout = _split(f["star_tracker"])
    cin, cout = _split(clean["star_tracker"])
    assert _same(fout, cout, "orientation")
    for a, b in zip(fin, cin, strict=True):
        d = Q.to_rotation_vector(Q.multiply(Q.conjugate(b.value["orientation"]), a.value["orientation"]))
        assert np.allclose(d, vec, atol=1e-8)


def test_off(params: dict, clean: dict) -> None:
    params["faults"] = [
        {"t": T0, "duration_s": T1 - T0, "sensor": "gyro", "fault": "off"},
        {"t": T0, "duration_s": T1 - T0, "sensor": "star_tracker", "fault": "off"},
        {"t": T0, "duration_s": T1 - T0, "sensor": "gps", "fault": "off"},
    ]
    f = _run(params)
    gin, gout = _split(f["gyro"])
    assert gin == [] and _same(gout, _split(clean["gyro"])[1], "angular_velocity")  # publishes nothing
    sin_, _ = _split(f["star_tracker"])
    assert sin_ and not any(m.value["valid"] for m in sin_)  # publishes valid = False
    after = [m for m in f["star_tracker"] if m.time_ns >= (T1 + 1.0) * 1e9]  # re-acquired 1 s later
    _, c_after = _split(clean["star_tracker"], 0.0, T1 + 1.0)
    assert after and all(m.value["valid"] for m in after) and _same(after, c_after, "orientation")
    reacq = [m for m in f["star_tracker"] if T1 * 1e9 <= m.time_ns < (T1 + 0.99) * 1e9]
    assert reacq and not any(m.value["valid"] for m in reacq)
    # GPS: no fix while off and for the 60 s warm start after
    gps = {m.time_ns: m.value["fix"] for m in f["gps"]}
    assert not any(v for t, v in gps.items() if T0 * 1e9 <= t < (T1 + 60.0) * 1e9)
    assert all(v for t, v in gps.items() if t >= (T1 + 60.0) * 1e9)


def test_stuck(params: dict, clean: dict) -> None:
    f = _timeline(params, sensor="magnetometer", fault="stuck")
    fin, fout = _split(f["magnetometer"])
    last = [m for m in clean["magnetometer"] if m.time_ns < T0 * 1e9][-1]
    assert len(fin) == 50 and all(np.array_equal(m.value["field"], last.value["field"]) for m in fin)
    assert len({m.time_ns for m in fin}) == 50  # new stamps, same value
    assert _same(fout, _split(clean["magnetometer"])[1], "field")


def test_spike_is_one_sample(params: dict, clean: dict) -> None:
    vec = [500.0, 0.0, -500.0]
    f = _timeline(params, sensor="gps", fault="spike", value=vec)
    diffs = [
        np.asarray(a.value["position"]) - b.value["position"]
        for a, b in zip(f["gps"], clean["gps"], strict=True)
    ]
    hit = [k for k, d in enumerate(diffs) if np.any(d != 0)]
    assert len(hit) == 1 and np.allclose(diffs[hit[0]], vec)
    assert f["gps"][hit[0]].time_ns == T0 * 1e9


def test_noise_scale(params: dict) -> None:
    p = dict(params["magnetometer"], quantization_t=0.0)
    mag = MagnetometerModel(p, rng(2))
    base = np.array([m.value["field"] for m in (mag.sample(truth(k * 0.1)) for k in range(3000))])
    from sensors_node.models.errors import Fault

    mag.fault = Fault("noise_scale", {"factor": 10.0})
    loud = np.array([m.value["field"] for m in (mag.sample(truth(300.0 + k * 0.1)) for k in range(3000))])
    ratio = loud.std(axis=0) / base.std(axis=0)
    assert np.all(np.abs(ratio / 10.0 - 1.0) < 0.07), ratio
    assert mag.sample(truth(700.0)).value["variance"] == pytest.approx(100 * p["noise_std_t"] ** 2)


def test_set_and_clear_fault_methods(params: dict, clean: dict) -> None:
    actions = {
        700: lambda s: s.set_fault("gyro", "bias_step", value=[0.1, 0.0, 0.0]),
        750: lambda s: s.clear_fault("gyro"),
    }
    f = _run(params, actions=actions)
    fin, fout = _split(f["gyro"], 70.0, 75.0)
    cin, cout = _split(clean["gyro"], 70.0, 75.0)
    assert _same(fout, cout, "angular_velocity")
    assert all(
        np.allclose(a.value["angular_velocity"] - b.value["angular_velocity"], [0.1, 0, 0])
        for a, b in zip(fin, cin, strict=True)
    )


def test_timeline_without_duration_and_replacement(params: dict) -> None:
    params["faults"] = [
        {"t": 1.0, "sensor": "gyro", "fault": "off", "duration_s": 5.0},
        {"t": 3.0, "sensor": "gyro", "fault": "stuck"},  # replaces 'off'; the off entry's clear leaves it
    ]
    suite = SensorSuite(params, 3)
    kinds = {}
    for k in range(100):
        suite.sample(truth(k * 0.1))
        f = suite.active_fault("gyro")
        kinds[k] = None if f is None else f.kind
    assert kinds[5] is None and kinds[10] == "off" and kinds[30] == "stuck" and kinds[99] == "stuck"


@pytest.mark.parametrize(
    "entry",
    [
        {"t": 1.0, "sensor": "lidar", "fault": "off"},
        {"t": 1.0, "sensor": "gyro", "fault": "melt"},
        {"t": 1.0, "sensor": "gyro", "fault": "bias_step"},
        {"sensor": "gyro", "fault": "off"},
        {"t": 1.0, "sensor": "gyro", "fault": "noise_scale", "factor": -1.0},
    ],
)
def test_bad_timeline_entries_are_rejected(params: dict, entry: dict) -> None:
    params["faults"] = [entry]
    with pytest.raises(ValueError):
        SensorSuite(params, 1)


def test_timeline_accepts_ros_yaml_encoding(params: dict) -> None:
    params["faults"] = "yaml:[{t: 1.0, sensor: gyro, fault: 'off'}]"
    assert len(SensorSuite(params, 1).timeline) == 1


def test_bare_yaml_off_is_the_off_fault(params: dict) -> None:
    from membrane_sil import params as P

    params["faults"] = P.parse_yaml("[{t: 1.0, sensor: star_tracker, fault: off, duration_s: 600.0}]")
    assert params["faults"][0]["fault"] is False  # YAML 1.1
    assert SensorSuite(params, 1).timeline[0].fault.kind == "off"
