from acs_node.mode_manager import ModeManager
from membrane_sil.commands import MANEUVER, NOMINAL, SAFE, TARGET_ORBIT, ModeRequest


def test_starts_safe() -> None:
    m = ModeManager()
    assert m.mode == SAFE and m.reason == "start-up" and m.mode_changes == 0


def test_immediate_and_time_tagged_commands() -> None:
    m = ModeManager()
    [ack] = m.receive(ModeRequest(1, NOMINAL), now_s=0.0)
    assert ack.accepted and ack.executed and m.mode == NOMINAL
    [ack] = m.receive(ModeRequest(2, MANEUVER, TARGET_ORBIT, (0.0, 0.0, 1.0), execute_at_s=50.0), now_s=1.0)
    assert ack.accepted and not ack.executed and "queued" in ack.reason and m.mode == NOMINAL
    assert m.due(49.9) == []
    [ack] = m.due(50.0)
    assert ack.command_id == 2 and ack.executed and m.mode == MANEUVER
    assert m.mode_changes == 2


def test_rejected_command_changes_nothing() -> None:
    m = ModeManager()
    m.receive(ModeRequest(1, NOMINAL), 0.0)
    [ack] = m.receive(ModeRequest(2, MANEUVER, TARGET_ORBIT, (0.0, 0.0, 3.0)), 1.0)
    assert not ack.accepted and "unit vector" in ack.reason
    assert m.mode == NOMINAL and m.reason == "ground command 1" and m.rejected == 1


def test_fdir_goes_safe_with_reason() -> None:
    m = ModeManager()
    m.receive(ModeRequest(1, NOMINAL), 0.0)
    m.fdir("gyro silent for 6.0 s", 5.0)
    assert m.mode == SAFE and m.reason == "FDIR: gyro silent for 6.0 s" and m.fdir_events == 1
    m.fdir("again", 6.0)  # already SAFE: counted, no extra mode change
    assert m.mode_changes == 2 and m.fdir_events == 2


def test_fdir_cancels_queued_commands_that_would_leave_safe() -> None:
    m = ModeManager()
    m.receive(ModeRequest(1, NOMINAL), 0.0)
    m.receive(ModeRequest(2, NOMINAL, execute_at_s=500.0), 1.0)
    m.receive(ModeRequest(3, SAFE, execute_at_s=600.0), 1.0)
    acks = m.fdir("gyro silent for 6.0 s", 100.0)
    assert [a.command_id for a in acks] == [2] and not acks[0].accepted and not acks[0].executed
    assert acks[0].reason.startswith("cancelled: FDIR entered SAFE at t=100.0 s (gyro silent")
    assert m.due(550.0) == [] and m.mode == SAFE  # the stale NOMINAL never executes
    assert [a.command_id for a in m.due(600.0)] == [3]


def test_safe_is_held_while_a_fault_is_active() -> None:
    m = ModeManager()
    m.fdir("star tracker lost", 10.0)
    assert m.hold({"star_tracker": "star tracker lost"}, 10.0) == []
    [ack] = m.receive(ModeRequest(1, NOMINAL), 20.0)
    assert not ack.accepted and "refused: FDIR holds SAFE" in ack.reason and "star tracker lost" in ack.reason
    assert m.mode == SAFE and m.refused == 1
    m.receive(ModeRequest(2, NOMINAL, execute_at_s=40.0), 21.0)  # queued: judged when it comes due
    [due] = m.due(40.0)
    assert due.command_id == 2 and not due.accepted and m.mode == SAFE
    m.hold({}, 50.0)  # the fault has cleared
    [ok] = m.receive(ModeRequest(3, NOMINAL), 51.0)
    assert ok.accepted and ok.executed and m.mode == NOMINAL


def test_leaving_safe_while_a_fault_is_active_re_enters_it() -> None:
    m = ModeManager()
    m.receive(ModeRequest(1, NOMINAL), 0.0)
    m.hold({"mtq": "actuator fault: MTQ x axis"}, 5.0)
    assert (
        m.mode == SAFE
        and m.reason == "FDIR: actuator fault: MTQ x axis (still active)"
        and m.fdir_events == 1
    )
