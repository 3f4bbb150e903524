"""The ROS-free status word equals the message's constants (one definition, checked against the .msg)."""

from __future__ import annotations

import re
from pathlib import Path

from membrane_sil.star_tracker_status import REASON_STATUS, StarTrackerStatus, is_explained

MSG = Path(__file__).resolve().parents[2] / "ros_ws/src/membrane_sil_interfaces/msg/StarTrackerAttitude.msg"


def test_values_match_the_message_constants() -> None:
    consts = dict(re.findall(r"^uint8 STATUS_(\w+)=(\d+)$", MSG.read_text(), flags=re.M))
    assert {k: int(v) for k, v in consts.items()} == {s.name: s.value for s in StarTrackerStatus}


def test_explained_statuses() -> None:
    explained = {s for s in StarTrackerStatus if is_explained(s)}
    assert explained == {
        StarTrackerStatus.SUN_EXCLUSION,
        StarTrackerStatus.EARTH_EXCLUSION,
        StarTrackerStatus.RATE_LIMIT,
        StarTrackerStatus.ACQUIRING,
    }
    assert not is_explained(7) and not is_explained(0)  # unknown words are not explained
    assert REASON_STATUS["off"] is StarTrackerStatus.NO_OUTPUT
