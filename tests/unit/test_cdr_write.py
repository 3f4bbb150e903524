"""The CDR writer (membrane_sil/cdr.py) gives bytes that rclpy deserialises to the same message, field
for field, for the messages the nodes write that way (ActuatorCommand, AcsStatus, AttitudeEstimate,
TruthState): strings of every length modulo 4 (non-ASCII included), sequences of 0 to 663 doubles (a
membrane), frame ids of every length. The bytes differ from rclpy's own serialisation only in padding:
rclpy leaves alignment gaps as they were in memory (not zeros), the writer zeroes them, so equal
messages give equal bytes."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from membrane_sil import cdr, rosnode
from membrane_sil.msg_layouts import ACS_STATUS, ACTUATOR_COMMAND, ATTITUDE_ESTIMATE, TRUTH_STATE
from tests.unit.msg_fields import message_fields


def _text(rng: np.random.Generator) -> str:
    return "".join(rng.choice(list("abcFDIR: ,°é"), int(rng.integers(0, 9))))


def _values(layout: cdr.Layout, rng: np.random.Generator) -> tuple[Any, ...]:
    out: list[Any] = []
    for _, kind in layout:
        if kind == "header":
            out.append((int(rng.integers(0, 10**13)), _text(rng)))
        elif kind in ("xyz", "xyzw") or kind.startswith("f64x"):
            n = {"xyz": 3, "xyzw": 4}.get(kind) or int(kind[4:])
            out.append(rng.standard_normal(n))
        elif kind == "f64":
            out.append(float(rng.standard_normal()))
        elif kind == "u8":
            out.append(int(rng.integers(0, 3)))
        elif kind in ("u32", "u64"):
            out.append(int(rng.integers(0, 2**31 if kind == "u32" else 2**50)))
        elif kind == "str":
            out.append(_text(rng))
        elif kind == "f64[]":  # up to a membrane's positions (written at once)
            out.append(rng.standard_normal(int(rng.choice([0, 1, 3, 7, 663]))))
    return tuple(out)


def _fill(msg: Any, layout: cdr.Layout, values: tuple[Any, ...]) -> Any:
    for (name, kind), v in zip(layout, values, strict=True):
        if kind == "header":
            rosnode.stamp(msg.header, v[0])
            msg.header.frame_id = v[1]
        elif kind in ("xyz", "xyzw"):
            for axis, c in zip(kind, v, strict=True):
                setattr(getattr(msg, name), axis, float(c))
        elif kind == "u8" and isinstance(getattr(msg, name), bool):
            setattr(msg, name, bool(v))
        elif kind.startswith("f64x") or kind == "f64[]":
            setattr(msg, name, [float(c) for c in v])
        else:
            setattr(msg, name, v)
    return msg


@pytest.mark.parametrize(
    ("msgtype", "layout"),
    [
        ("membrane_sil_interfaces/msg/ActuatorCommand", ACTUATOR_COMMAND),
        ("membrane_sil_interfaces/msg/AcsStatus", ACS_STATUS),
        ("membrane_sil_interfaces/msg/AttitudeEstimate", ATTITUDE_ESTIMATE),
        ("membrane_sil_interfaces/msg/TruthState", TRUTH_STATE),
    ],
)
@pytest.mark.parametrize("seed", range(12))
def test_written_bytes_equal_rclpys_serialisation(msgtype: str, layout: cdr.Layout, seed: int) -> None:
    from rclpy.serialization import deserialize_message, serialize_message

    cls = rosnode.msg_class(msgtype)
    assert list(cls.get_fields_and_field_types()) == [name for name, _ in layout]
    values = _values(layout, np.random.default_rng(seed))
    raw = cdr.encode(layout, values)
    expected = _fill(cls(), layout, values)
    assert message_fields(deserialize_message(raw, cls)) == message_fields(expected)
    assert len(raw) <= len(serialize_message(expected))  # rclpy pads the end further
    assert cdr.encode(layout, values) == raw


def test_a_field_of_unknown_kind_is_refused() -> None:
    with pytest.raises(ValueError, match="kind 'f32'"):
        cdr.encode((("x", "f32"),), (1.0,))
