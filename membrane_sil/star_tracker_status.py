"""The star tracker's status word (`StarTrackerAttitude.status`), ROS-free: the sensor model writes it,
the flight software reads it. Values are the message's constants (tests/unit/test_star_tracker_status.py
checks them against ros_ws/src/membrane_sil_interfaces/msg/StarTrackerAttitude.msg)."""

from __future__ import annotations

from enum import IntEnum


class StarTrackerStatus(IntEnum):
    OK = 0
    SUN_EXCLUSION = 1  # the tracker working as designed: predictable from geometry
    EARTH_EXCLUSION = 2
    RATE_LIMIT = 3
    ACQUIRING = 4
    NO_OUTPUT = 5  # off or failed: the only status FDIR treats as a lost tracker


REASON_STATUS = {
    "sun": StarTrackerStatus.SUN_EXCLUSION,
    "earth": StarTrackerStatus.EARTH_EXCLUSION,
    "rate": StarTrackerStatus.RATE_LIMIT,
    "off": StarTrackerStatus.NO_OUTPUT,
}


def is_explained(status: int) -> bool:
    """A received status word (any integer) names an explained outage; unknown values do not."""
    return StarTrackerStatus.OK < status < StarTrackerStatus.NO_OUTPUT
