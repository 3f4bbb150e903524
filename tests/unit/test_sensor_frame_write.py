"""sensors_node's frame writer (sensors_node/frame_cdr.py) gives bytes that rclpy deserialises to the
frame built from rclpy messages by the same channel-table rows, field for field: 0-3 samples of every
unit per step, pools reused over steps (a unit with fewer samples than before), frame ids of each
unit; each element alone (a unit's standard topic) likewise. (acs_node's reader equals rclpy's
deserialisation: tests/unit/test_frame_cdr.py.)"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from acs_node.frame_cdr import decode_frame
from membrane_sil import rosnode
from membrane_sil.sensor_channels import CHANNELS
from sensors_node.frame_cdr import FrameWriter
from sensors_node.types import Measurement
from tests.unit.msg_fields import message_fields
from tests.unit.sensor_samples import random_sample


def _measurements(rng: np.random.Generator) -> list[Measurement]:
    out = []
    for channel in CHANNELS:
        for _ in range(int(rng.integers(0, 4))):
            t_ns = int(rng.integers(0, 10**13))
            out.append(Measurement(channel.sensor, t_ns, random_sample(channel.sensor, rng)))
    rng.shuffle(out)  # the suite's order across units; within a unit, the order is kept
    return out


def _rclpy_frame(t_ns: int, step: int, measurements: list[Measurement]) -> Any:
    from membrane_sil_interfaces.msg import SensorFrame

    frame = SensorFrame()
    rosnode.stamp(frame.header, t_ns)
    frame.step = step
    for channel in CHANNELS:
        items = []
        for m in (m for m in measurements if m.sensor == channel.sensor):
            msg = rosnode.msg_class(channel.msgtype)()
            rosnode.stamp(msg.header, m.time_ns)
            msg.header.frame_id = channel.frame_id
            channel.to_message(m.value, msg)
            items.append(msg)
        setattr(frame, channel.sensor, items)
    return frame


@pytest.mark.parametrize("seed", range(8))
def test_written_frame_is_the_rclpy_frame(seed: int) -> None:
    from membrane_sil_interfaces.msg import SensorFrame
    from rclpy.serialization import deserialize_message

    rng = np.random.default_rng(seed)
    writer = FrameWriter({c.sensor: rosnode.msg_class(c.msgtype)() for c in CHANNELS})
    for step in range(6):  # the writer's pools are reused from step to step
        t_ns, ms = int(rng.integers(0, 10**13)), _measurements(rng)
        raw, samples = writer.frame(t_ns, step, ms)
        expected = _rclpy_frame(t_ns, step, ms)
        assert message_fields(deserialize_message(raw, SensorFrame)) == message_fields(expected)
        counts = {sensor: len(v) for sensor, v in decode_frame(raw).samples.items()}
        assert counts == {c.sensor: len(getattr(expected, c.sensor)) for c in CHANNELS}
        for channel in CHANNELS:
            cls = rosnode.msg_class(channel.msgtype)
            for msg, ref in zip(samples[channel.sensor], getattr(expected, channel.sensor), strict=True):
                alone = deserialize_message(writer.element_bytes(channel.sensor, msg), cls)
                assert message_fields(alone) == message_fields(ref)
