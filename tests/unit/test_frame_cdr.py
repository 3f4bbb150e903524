"""acs_node's CDR reader of /sensors/frame equals `inputs.sensor_frame` of rclpy's deserialisation, for
frames with 0-3 samples of every unit, empty and filled sequences, frame ids of every length modulo 4
(they shift the alignment of what follows) and 0-7 membrane loops; anything but CDR_LE, and truncated
bytes, get a named error."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from acs_node.frame_cdr import decode_frame
from acs_node.inputs import sensor_frame
from membrane_sil import rosnode
from membrane_sil.cdr import CdrError
from membrane_sil.msg_layouts import UNITS as LAYOUTS
from membrane_sil.sensor_channels import CHANNELS
from tests.unit.sensor_samples import random_sample


def _frame(seed: int) -> Any:
    from membrane_sil_interfaces.msg import SensorFrame

    rng = np.random.default_rng(seed)
    frame = SensorFrame()
    rosnode.stamp(frame.header, int(rng.integers(0, 10**13)))
    frame.header.frame_id = "x" * int(rng.integers(0, 8))
    frame.step = int(rng.integers(0, 2**40))
    for channel in CHANNELS:
        items = []
        for _ in range(int(rng.integers(0, 4))):
            msg = rosnode.msg_class(channel.msgtype)()
            rosnode.stamp(msg.header, int(rng.integers(0, 10**13)))
            msg.header.frame_id = "f" * int(rng.integers(0, 8))
            channel.to_message(random_sample(channel.sensor, rng), msg)
            items.append(msg)
        setattr(frame, channel.sensor, items)
    return frame


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.dtype == b.dtype
            and (
                a.shape == b.shape and bool(np.all(a.view(np.uint8) == b.view(np.uint8)) if a.size else True)
            )
        )
    return type(a) is type(b) and a == b


@pytest.mark.parametrize("seed", range(40))
def test_decoded_frame_equals_rclpys_deserialisation(seed: int) -> None:
    from rclpy.serialization import deserialize_message, serialize_message

    msg = _frame(seed)
    raw = serialize_message(msg)
    expected = sensor_frame(deserialize_message(raw, type(msg)))
    got = decode_frame(raw)
    assert (got.time_ns, got.step) == (expected.time_ns, expected.step)
    assert list(got.samples) == list(expected.samples)
    for sensor, samples in expected.samples.items():
        assert len(got.samples[sensor]) == len(samples), sensor
        for g, e in zip(got.samples[sensor], samples, strict=True):
            assert len(g) == len(e) and all(_same(x, y) for x, y in zip(g, e, strict=True)), (sensor, g, e)


def test_layouts_follow_the_message_definitions() -> None:
    """Every field of each unit's message, in order (a field added to a .msg must be added here), and
    SensorFrame's lists in the order of the channel table."""
    from membrane_sil_interfaces.msg import SensorFrame

    for channel in CHANNELS:
        fields = list(rosnode.msg_class(channel.msgtype).get_fields_and_field_types())
        assert fields == [name for name, _ in LAYOUTS[channel.msgtype]], channel.msgtype
    assert list(SensorFrame.get_fields_and_field_types()) == ["header", "step", *(c.sensor for c in CHANNELS)]


def test_refused_and_truncated_bytes_get_a_named_error() -> None:
    from rclpy.serialization import serialize_message

    raw = serialize_message(_frame(3))
    for encapsulation in (b"\x00\x00", b"\x00\x07"):
        with pytest.raises(CdrError, match="unsupported CDR encapsulation"):
            decode_frame(encapsulation + raw[2:])
    with pytest.raises(CdrError, match="truncated or malformed"):
        decode_frame(raw[: len(raw) // 2])
