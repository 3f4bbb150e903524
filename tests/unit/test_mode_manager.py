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
    m.fdir("gyro silent for 6.0 s")
    assert m.mode == SAFE and m.reason == "FDIR: gyro silent for 6.0 s" and m.fdir_events == 1
    m.fdir("again")  # already SAFE: counted, no extra mode change
    assert m.mode_changes == 2 and m.fdir_events == 2
