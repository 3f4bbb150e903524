"""/sensors/frame as acs_node reads it: the serialized SensorFrame (CDR) straight to the flight
software's `SensorFrame`.

The bytes are walked once (membrane_sil/cdr.py), by the layout of each unit's message type
(`msg_layouts.UNITS`; the covariances an Imu or MagneticField carries are skipped, the flight software
does not read them), and each sample goes through its row of the channel table
(`sensor_channels.SensorChannel.from_message`) as an rclpy or rosbags message would: one conversion,
not two. The result equals `inputs.sensor_frame` of rclpy's deserialisation
(tests/unit/test_frame_cdr.py). ROS-free.
"""

from __future__ import annotations

from acs_node.flight_software import SensorFrame
from membrane_sil import cdr
from membrane_sil.msg_layouts import SENSOR_FRAME_HEAD, UNITS
from membrane_sil.sensor_channels import CHANNELS

TOPIC = "/sensors/frame"

_UNITS = tuple((c.sensor, UNITS[c.msgtype], c.from_message) for c in CHANNELS)


def decode_frame(raw: bytes) -> SensorFrame:
    """The flight software's inputs of one step from its serialized /sensors/frame message."""
    buf = cdr.payload(raw, TOPIC)
    try:
        head, o = cdr.read_message(buf, 0, SENSOR_FRAME_HEAD)
        frame = SensorFrame(time_ns=cdr.stamp_ns(head.header), step=head.step)
        for sensor, layout, from_message in _UNITS:  # SensorFrame.msg: one list per unit, in this order
            n, o = cdr.read_count(buf, o)
            for _ in range(n):
                m, o = cdr.read_message(buf, o, layout)
                frame.add(sensor, cdr.stamp_ns(m.header), from_message(m))
        cdr.check_end(buf, o)
    except cdr.MALFORMED as e:
        raise cdr.CdrError(f"{TOPIC}: truncated or malformed message ({len(raw)} bytes): {e}") from e
    return frame
