import math

import pytest

from ground_node.timeline import TimelineError, parse_timeline, uplink_times
from membrane_sil.commands import (
    MANEUVER,
    NOMINAL,
    SAFE,
    TARGET_ECI,
    TARGET_GROUND_POINT,
    TARGET_ORBIT,
    ModeRequest,
    validate,
)


@pytest.mark.parametrize(
    ("req", "fragment"),
    [
        (ModeRequest(1, 7), "unknown mode 7"),
        (ModeRequest(1, MANEUVER), "needs a target frame"),
        (ModeRequest(1, MANEUVER, TARGET_ECI, (1.0, 1.0, 0.0)), "not a unit vector"),
        (ModeRequest(1, MANEUVER, TARGET_ECI, (math.nan, 0.0, 0.0)), "non-finite"),
        (ModeRequest(1, MANEUVER, TARGET_GROUND_POINT, target_latitude_deg=91.0), "latitude"),
        (ModeRequest(1, SAFE, TARGET_ECI, (0.0, 0.0, 1.0)), "takes no target"),
        (ModeRequest(1, NOMINAL, execute_at_s=-1.0), "negative"),
        (ModeRequest(1, NOMINAL, execute_at_s=math.inf), "non-finite"),
    ],
)
def test_bad_commands_are_rejected_with_reason(req: ModeRequest, fragment: str) -> None:
    assert fragment in validate(req)


def test_good_commands() -> None:
    assert validate(ModeRequest(1, SAFE)) == ""
    assert validate(ModeRequest(2, NOMINAL, execute_at_s=10.0)) == ""
    assert validate(ModeRequest(3, MANEUVER, TARGET_ORBIT, (0.0, 0.0, 1.0))) == ""
    assert validate(ModeRequest(4, MANEUVER, TARGET_GROUND_POINT, target_latitude_deg=35.0)) == ""


def test_timeline_parsing() -> None:
    reqs = parse_timeline(
        [
            {"t": 10, "mode": "maneuver", "target": {"frame": "orbit", "direction": [0, 0, 1]}},
            {"t": 20.5, "mode": "NOMINAL"},
        ]
    )
    assert [r.command_id for r in reqs] == [1, 2]
    assert reqs[0].mode == MANEUVER and reqs[0].target_frame == TARGET_ORBIT and reqs[0].execute_at_s == 10.0
    assert reqs[1].mode == NOMINAL
    entries = [{"t": 0, "mode": "NOMINAL"}, {"t": 300, "mode": "NOMINAL", "uplink_t": 290}]
    assert uplink_times(entries) == [None, 290.0]


@pytest.mark.parametrize(
    ("entry", "fragment"),
    [
        ({"t": 1, "mode": "HOVER"}, "unknown mode 'HOVER'"),
        ({"t": 1, "mode": "SAFE", "when": 3}, "unknown key 'when'"),
        ({"t": "soon", "mode": "SAFE"}, "ground.timeline[0].t"),
        ({"t": 1, "mode": "MANEUVER", "target": {"frame": "moon", "direction": [0, 0, 1]}}, "unknown frame"),
        (
            {"t": 1, "mode": "MANEUVER", "target": {"frame": "eci", "direction": [0, 0, 2]}},
            "not a unit vector",
        ),
        ({"t": 1, "mode": "MANEUVER", "target": {"frame": "eci", "direction": [0, 1]}}, "expected 3 numbers"),
        ({"t": 100, "mode": "NOMINAL", "uplink_t": 100}, "uplink_t: 100 s must be before the execution time"),
        ({"t": 100, "mode": "NOMINAL", "uplink_t": -1}, "ground.timeline[0].uplink_t: expected a sim time"),
    ],
)
def test_bad_timeline_entries(entry: dict, fragment: str) -> None:
    with pytest.raises(TimelineError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        parse_timeline([entry])


def test_request_from_message_roundtrip() -> None:
    from types import SimpleNamespace

    from membrane_sil.commands import TARGET_GROUND_POINT, request_from_message

    msg = SimpleNamespace(
        command_id=7,
        mode=MANEUVER,
        target_frame=TARGET_GROUND_POINT,
        target_direction=SimpleNamespace(x=0.0, y=0.6, z=0.8),
        target_latitude_deg=35.2,
        target_longitude_deg=137.0,
        target_altitude_m=50.0,
        execute_at_s=12.5,
    )
    req = request_from_message(msg)
    assert req == ModeRequest(7, MANEUVER, TARGET_GROUND_POINT, (0.0, 0.6, 0.8), 35.2, 137.0, 50.0, 12.5)
    assert request_from_message(msg, command_id=3).command_id == 3
