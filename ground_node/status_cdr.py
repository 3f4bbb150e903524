"""/acs/status as ground_node reads it: the serialized AcsStatus (CDR) to a namespace with the message's
field names (membrane_sil/cdr.py), without rclpy's message objects. Equal field for field to rclpy's
deserialisation (tests/unit/test_status_cdr.py). ROS-free."""

from __future__ import annotations

from typing import Any

from membrane_sil import cdr
from membrane_sil.msg_layouts import ACS_STATUS

TOPIC = "/acs/status"


def decode_status(raw: bytes) -> Any:
    return cdr.decode(raw, TOPIC, ACS_STATUS)
