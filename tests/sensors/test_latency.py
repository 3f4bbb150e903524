"""Latency: a released measurement keeps its sample time and comes out `latency_s` later."""

from __future__ import annotations

import numpy as np

from sensors_node.models import SensorSuite
from sensors_node.models.latency import LatencyQueue
from sensors_node.types import Measurement
from tests.sensors.conftest import truth

STEP_NS = 100_000_000


def _run(params: dict, n: int = 120) -> list[tuple[int, Measurement]]:
    suite = SensorSuite(params, 1)
    out = []
    for k in range(n):
        out += [(k * STEP_NS, m) for m in suite.sample(truth(k * STEP_NS * 1e-9))]
    return out


def test_release_is_sample_time_plus_latency(params: dict) -> None:
    params["gps"]["power_on_s"] = 0.0
    released = _run(params)
    by_sensor: dict[str, list[tuple[int, int]]] = {}
    for t_pub, m in released:
        by_sensor.setdefault(m.sensor, []).append((m.time_ns, t_pub))
    for name, pairs in by_sensor.items():
        lat = round(params[name]["latency_s"] * 1e9)
        for t_meas, t_pub in pairs:
            assert t_meas % STEP_NS == 0  # measurement time is a truth step (the sample time)
            assert t_pub >= t_meas + lat and t_pub - STEP_NS < t_meas + lat, (name, t_meas, t_pub)
    assert all(t_pub == t for t, t_pub in by_sensor["gyro"])  # 0 latency: same step
    assert all(t_pub - t == 200_000_000 for t, t_pub in by_sensor["gps"])  # 0.2 s
    assert all(t_pub - t == 300_000_000 for t, t_pub in by_sensor["star_tracker"])  # 0.25 s -> next step
    assert all(t_pub - t == 500_000_000 for t, t_pub in by_sensor["membrane_camera"])
    # star tracker at 4 Hz on a 0.1 s grid: samples at the first step after each 0.25 s
    assert [t for t, _ in by_sensor["star_tracker"][:5]] == [
        0,
        300_000_000,
        500_000_000,
        800_000_000,
        1_000_000_000,
    ]


def test_changing_latency_only_shifts_release(params: dict) -> None:
    a = _run(params)
    params["gyro"]["latency_s"] = 0.3
    b = _run(params)
    ga = [(t, m) for t, m in a if m.sensor == "gyro"]
    gb = [(t, m) for t, m in b if m.sensor == "gyro"]
    assert len(gb) == len(ga) - 3  # the last 3 are still queued at the end of the run
    for (ta, ma), (tb, mb) in zip(ga, gb, strict=False):
        assert ma.time_ns == mb.time_ns and tb == ta + 300_000_000
        assert np.array_equal(ma.value["angular_velocity"], mb.value["angular_velocity"])


def test_queue_order() -> None:
    q = LatencyQueue()
    q.push(Measurement("a", 0, {}), 500)
    q.push(Measurement("b", 100, {}), 100)
    q.push(Measurement("c", 100, {}), 100)
    assert q.pop_due(199) == []
    assert [m.sensor for m in q.pop_due(200)] == ["b", "c"]
    assert [m.sensor for m in q.pop_due(10_000)] == ["a"] and len(q) == 0
