"""From sensor and command messages to flight-software inputs (ROS-free: works on rclpy messages
and on messages read back from a bag by rosbags, which have the same fields). Each sensor sample is
read by its row of the channel table (membrane_sil/sensor_channels.py).

A control step's inputs arrive in one /sensors/frame message (SensorFrame.msg): one list per unit of
the suite, named after it, in the order the samples were taken.
"""

from __future__ import annotations

from typing import Any

from acs_node.flight_software import SensorFrame
from membrane_sil.cdr import stamp_ns
from membrane_sil.commands import ModeRequest, request_from_message
from membrane_sil.sensor_channels import CHANNELS


def mode_request(msg: Any) -> ModeRequest:
    return request_from_message(msg)


def sensor_frame(msg: Any) -> SensorFrame:
    """The flight software's inputs of one step from its /sensors/frame message."""
    frame = SensorFrame(time_ns=stamp_ns(msg.header), step=int(msg.step))
    for channel in CHANNELS:
        for m in getattr(msg, channel.sensor):
            frame.add(channel.sensor, stamp_ns(m.header), channel.from_message(m))
    return frame
