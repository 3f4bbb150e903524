import numpy as np
import pytest

from acs_node.fdir import Fdir
from membrane_sil import params as P
from sim_node.actuator_faults import ActuatorFaultError, ActuatorFaults, parse_actuator_faults
from tests.conftest import ROOT

FDIR = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")["fdir"]


def gyro_sample(t: int) -> list[tuple[int, np.ndarray]]:
    return [(t, np.array([0.0, 0.0, 0.1]) + 1e-4 * np.sin([t * 1e-9, 2 * t * 1e-9, 3 * t * 1e-9]))]


def step(
    f: Fdir,
    k: int,
    telemetry: list[np.ndarray],
    command: np.ndarray,
    star: bool = True,
    solution: bool = True,
) -> list[str]:
    t = k * 100_000_000
    alive = [t] if star else []
    return f.check(
        t,
        np.array([0.0, 0.0, 0.1]),
        gyro_sample(t),
        alive,
        alive if solution else [],
        telemetry,
        command,
        False,
    )


def test_stuck_mtq_is_one_event_with_the_axis() -> None:
    f = Fdir(FDIR)
    cmd = np.array([100.0, -50.0, 0.0])
    assert all(step(f, k, [cmd + 0.5], cmd) == [] for k in range(10))
    stuck = np.array([600.0, -50.0, 0.0])
    events = [e for k in range(10, 20) for e in step(f, k, [stuck], cmd)]
    assert len(events) == 1 and events[0].startswith("actuator fault: MTQ x axis commanded 100.0")
    assert all(step(f, k, [cmd], cmd) == [] for k in range(20, 25))  # good again: no new event ...
    assert "mtq" in f.active  # ... but still active until clear_time_s of good samples (hysteresis)
    clear_steps = round(FDIR["clear_time_s"] / 0.1)
    assert all(step(f, k, [cmd], cmd) == [] for k in range(25, 20 + clear_steps))  # good since k = 20
    assert "mtq" in f.active
    step(f, 20 + clear_steps, [cmd], cmd)
    assert "mtq" not in f.active
    events = [e for k in range(30 + clear_steps, 40 + clear_steps) for e in step(f, k, [stuck], cmd)]
    assert len(events) == 1  # it came back: a new event


def test_star_tracker_loss_and_rate() -> None:
    f = Fdir(FDIR | {"star_tracker_timeout_s": 1.0})
    cmd = np.zeros(3)
    step(f, 0, [], cmd)
    events = [e for k in range(1, 20) for e in step(f, k, [], cmd, star=False)]
    assert events == ["star tracker lost: no solution and no reported exclusion for 1 s"]
    fast = f.check(
        2_000_000_000, np.array([0.0, 0.6, 0.0]), gyro_sample(2_000_000_000), [], [], [], cmd, False
    )
    assert any("body rate 0.600" in e for e in fast)


def test_actuator_fault_timeline() -> None:
    faults = ActuatorFaults(
        parse_actuator_faults([{"t": 1.0, "axis": "y", "kind": "stuck", "duration_s": 2.0}])
    )
    np.testing.assert_array_equal(faults.apply(0.0, np.array([1.0, 7.0, 3.0])), [1.0, 7.0, 3.0])
    np.testing.assert_array_equal(
        faults.apply(1.0, np.array([1.0, -9.0, 3.0])), [1.0, 7.0, 3.0]
    )  # stuck at 7
    np.testing.assert_array_equal(faults.apply(2.9, np.array([0.0, 0.0, 0.0])), [0.0, 7.0, 0.0])
    np.testing.assert_array_equal(faults.apply(3.0, np.array([0.0, 0.0, 0.0])), [0.0, 0.0, 0.0])
    for bad, fragment in (
        ([{"t": 1, "axis": "w", "kind": "stuck"}], "axis"),
        ([{"t": 1, "axis": "x", "kind": "melted"}], "kind"),
        ([{"t": 1, "axis": "x", "kind": "off", "when": 2}], "unknown key 'when'"),
        ([{"t": -1, "axis": "x", "kind": "off"}], "t:"),
    ):
        with pytest.raises(ActuatorFaultError, match=fragment):
            parse_actuator_faults(bad)


def test_a_reported_exclusion_is_not_a_lost_star_tracker() -> None:
    """Sun/Earth exclusion, capture rate, re-acquisition (StarTrackerAttitude.status): the tracker says
    why it has no solution; only silence (NO_OUTPUT: off, failed) ages toward the timeout."""
    f = Fdir(FDIR | {"star_tracker_timeout_s": 1.0})
    cmd = np.zeros(3)
    step(f, 0, [], cmd)
    explained = [
        e for k in range(1, 40) for e in step(f, k, [], cmd, star=True, solution=False)
    ]  # stamps of excluded samples
    assert explained == []
    silent = [e for k in range(40, 60) for e in step(f, k, [], cmd, star=False)]
    assert silent == ["star tracker lost: no solution and no reported exclusion for 1 s"]


def test_star_tracker_status_from_the_message() -> None:
    from membrane_sil_interfaces.msg import SensorFrame, StarTrackerAttitude

    from acs_node.inputs import sensor_frame

    msg = SensorFrame()
    for status in (
        StarTrackerAttitude.STATUS_SUN_EXCLUSION,
        StarTrackerAttitude.STATUS_NO_OUTPUT,
        StarTrackerAttitude.STATUS_ACQUIRING,
    ):
        m = StarTrackerAttitude(valid=False, status=status)
        m.header.stamp.nanosec = status
        msg.star_tracker.append(m)
    frame = sensor_frame(msg)
    assert frame.star_tracker_explained == [
        StarTrackerAttitude.STATUS_SUN_EXCLUSION,
        StarTrackerAttitude.STATUS_ACQUIRING,
    ]


def test_a_tracker_without_a_valid_attitude_is_lost_whatever_its_status() -> None:
    """ACQUIRING or excluded for ever: the status word explains an outage only up to the longest
    predicted one (star_tracker_no_attitude_timeout_s)."""
    f = Fdir(FDIR | {"star_tracker_no_attitude_timeout_s": 3.0})
    cmd = np.zeros(3)
    step(f, 0, [], cmd)
    events = [(k, e) for k in range(1, 50) for e in step(f, k, [], cmd, star=True, solution=False)]
    assert len(events) == 1 and events[0][0] == 31  # 3.1 s > 3 s
    assert "no valid attitude for 3 s whatever its status" in events[0][1]


def test_a_stuck_gyro_axis() -> None:
    f = Fdir(FDIR)
    n = FDIR["gyro_stuck_samples"]
    cmd = np.zeros(3)
    assert all(step(f, k, [], cmd) == [] for k in range(200))
    frozen = np.array([0.001, 0.002, 0.1])
    events = []
    for k in range(200, 200 + n + 5):
        t = k * 100_000_000
        w = frozen.copy()
        w[0] += 1e-4 * np.sin(k)  # x alive, y stuck
        events += [(k, e) for e in f.check(t, w, [(t, w)], [t], [t], [], cmd, False)]
    assert len(events) == 1 and events[0][0] == 200 + n - 1 and "gyro y axis stuck" in events[0][1]


def test_quantised_live_gyro_never_looks_stuck() -> None:
    """A live axis at 0.9 LSB of noise repeats values, but not 50 times in a row (10 000 samples)."""
    f = Fdir(FDIR)
    rng = np.random.default_rng(5)
    lsb = 6.981317007977318e-05
    events = []
    for k in range(10_000):
        t = k * 100_000_000
        w = np.round((np.array([0.0, 0.0, 0.1]) + 0.92 * lsb * rng.standard_normal(3)) / lsb) * lsb
        events += f.check(t, w, [(t, w)], [t], [t], [], np.zeros(3), False)
    assert events == []


def _attitude_run(f: Fdir, seconds: float, offset_deg: float, t0_s: float = 0.0) -> list[tuple[float, str]]:
    from acs_node.fdir import AttitudeCheckInput

    rng = np.random.default_rng(2)
    events = []
    c, s = np.cos(np.radians(offset_deg)), np.sin(np.radians(offset_deg))
    for k in range(round(seconds / 0.1)):
        t_s = t0_s + k * 0.1
        t = round(t_s * 1e9)
        b = 3e-5 * np.array([np.cos(1e-3 * t_s), np.sin(1e-3 * t_s), 0.3])
        measured = np.array([c * b[0] - s * b[2], b[1], s * b[0] + c * b[2]]) + 1e-7 * rng.standard_normal(3)
        check = AttitudeCheckInput(measured, b)
        events += [
            (t_s, e) for e in f.check(t, np.zeros(3), gyro_sample(t), [t], [t], [], np.zeros(3), False, check)
        ]
    return events


def test_attitude_check_against_the_magnetometer() -> None:
    f = Fdir(FDIR)
    assert _attitude_run(f, 300.0, 1.5) == []  # within the budget
    events = _attitude_run(f, 120.0, 8.0, t0_s=300.0)  # a tracker frame error of 8 deg
    assert len(events) == 1 and "attitude check: the estimate is" in events[0][1]
    # the mean over the window crosses 5 deg after (5 - 1.5) / (8 - 1.5) of the 60 s window
    assert 300.0 + 0.5 * 60.0 < events[0][0] < 300.0 + 0.6 * 60.0 + 1.0
    assert "attitude_check" in f.active
    assert _attitude_run(f, 100.0, 1.0, t0_s=420.0) == [] and "attitude_check" not in f.active
    off = Fdir(FDIR | {"attitude_check_threshold_deg": 0.0})
    assert _attitude_run(off, 120.0, 30.0) == []
