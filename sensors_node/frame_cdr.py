"""/sensors/frame as sensors_node writes it: a step's measurements straight to the serialized
SensorFrame (CDR), without rclpy's message objects.

Each measurement is filled by its unit's row of the channel table (`SensorChannel.to_message`) into a
namespace with the fields of the unit's message (its defaults from an rclpy message, e.g. an Imu's
orientation w = 1), then written by the unit's layout (membrane_sil/msg_layouts.py,
membrane_sil/cdr.py). rclpy deserialises the bytes to the frame the adapter built from rclpy messages
before (tests/unit/test_sensor_frame_write.py). ROS-free apart from the default messages it is given.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from membrane_sil import cdr
from membrane_sil.msg_layouts import SENSOR_FRAME_HEAD, UNITS
from membrane_sil.sensor_channels import BY_SENSOR, CHANNELS
from membrane_sil.simtime import split_ns
from sensors_node.types import Measurement


class FrameWriter:
    def __init__(self, default_messages: Mapping[str, Any]) -> None:
        """`default_messages`: per unit of the channel table, a default message of its type."""
        self._layouts = {c.sensor: UNITS[c.msgtype] for c in CHANNELS}
        self._blank = {
            c.sensor: cdr.namespace_of(default_messages[c.sensor], UNITS[c.msgtype]) for c in CHANNELS
        }
        # per unit, element namespaces refilled each step: the pool grows to the most samples in one step
        self._pools: dict[str, list[Any]] = {c.sensor: [] for c in CHANNELS}

    def _element(self, m: Measurement, index: int) -> Any:
        channel = BY_SENSOR[m.sensor]
        pool = self._pools[m.sensor]
        if index == len(pool):
            pool.append(cdr.namespace_of(self._blank[m.sensor], self._layouts[m.sensor]))
        msg = pool[index]
        msg.header.stamp.sec, msg.header.stamp.nanosec = split_ns(m.time_ns)
        msg.header.frame_id = channel.frame_id
        channel.to_message(m.value, msg)
        return msg

    def frame(
        self, time_ns: int, step: int, measurements: Iterable[Measurement]
    ) -> tuple[bytes, dict[str, list[Any]]]:
        """The serialized frame of step `step` (stamped `time_ns`), and each unit's elements in it (for
        `element_bytes`; valid until the next call)."""
        samples: dict[str, list[Any]] = {c.sensor: [] for c in CHANNELS}
        for m in measurements:
            items = samples[m.sensor]
            items.append(self._element(m, len(items)))
        w = cdr.Writer()
        w.message(SENSOR_FRAME_HEAD, ((time_ns, ""), step))
        for sensor, items in samples.items():  # SensorFrame.msg: one list per unit, in CHANNELS order
            layout = self._layouts[sensor]
            w.count(len(items))
            for msg in items:
                w.message(layout, cdr.values_of(msg, layout))
        return w.data(), samples

    def element_bytes(self, sensor: str, msg: Any) -> bytes:
        """One element of a frame as its own serialized message (the unit's standard topic)."""
        layout = self._layouts[sensor]
        return cdr.encode(layout, cdr.values_of(msg, layout))
