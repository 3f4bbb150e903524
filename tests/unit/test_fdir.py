import numpy as np
import pytest

from acs_node.fdir import Fdir
from membrane_sil import params as P
from sim_node.actuator_faults import ActuatorFaultError, ActuatorFaults, parse_actuator_faults
from tests.conftest import ROOT

FDIR = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")["fdir"]


def step(f: Fdir, k: int, telemetry: list[np.ndarray], command: np.ndarray, star: bool = True) -> list[str]:
    t = k * 100_000_000
    return f.check(t, np.array([0.0, 0.0, 0.1]), [t], [t] if star else [], telemetry, command, False)


def test_stuck_mtq_is_one_event_with_the_axis() -> None:
    f = Fdir(FDIR)
    cmd = np.array([100.0, -50.0, 0.0])
    assert all(step(f, k, [cmd + 0.5], cmd) == [] for k in range(10))
    stuck = np.array([600.0, -50.0, 0.0])
    events = [e for k in range(10, 20) for e in step(f, k, [stuck], cmd)]
    assert len(events) == 1 and events[0].startswith("actuator fault: MTQ x axis commanded 100.0")
    assert all(step(f, k, [cmd], cmd) == [] for k in range(20, 25))  # cleared: re-armed, no new event
    assert "mtq" not in f.active


def test_star_tracker_loss_and_rate() -> None:
    f = Fdir(FDIR | {"star_tracker_timeout_s": 1.0})
    cmd = np.zeros(3)
    step(f, 0, [], cmd)
    events = [e for k in range(1, 20) for e in step(f, k, [], cmd, star=False)]
    assert events == ["star tracker lost: no solution and no reported exclusion for 1 s"]
    fast = f.check(2_000_000_000, np.array([0.0, 0.6, 0.0]), [2_000_000_000], [], [], cmd, False)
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
        e for k in range(1, 40) for e in step(f, k, [], cmd, star=True)
    ]  # stamps of excluded samples
    assert explained == []
    silent = [e for k in range(40, 60) for e in step(f, k, [], cmd, star=False)]
    assert silent == ["star tracker lost: no solution and no reported exclusion for 1 s"]


def test_star_tracker_status_from_the_message() -> None:
    from membrane_sil_interfaces.msg import StarTrackerAttitude

    from acs_node.flight_software import SensorFrame
    from acs_node.inputs import _append

    frame = SensorFrame(time_ns=0, step=0)
    for status in (
        StarTrackerAttitude.STATUS_SUN_EXCLUSION,
        StarTrackerAttitude.STATUS_NO_OUTPUT,
        StarTrackerAttitude.STATUS_ACQUIRING,
    ):
        m = StarTrackerAttitude(valid=False, status=status)
        m.header.stamp.nanosec = status
        _append(frame, "/sensors/star_tracker", m)
    assert frame.star_tracker_explained == [
        StarTrackerAttitude.STATUS_SUN_EXCLUSION,
        StarTrackerAttitude.STATUS_ACQUIRING,
    ]
