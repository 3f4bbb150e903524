"""ground_node's CDR reader of /acs/status equals rclpy's deserialisation field for field, for strings
of every length modulo 4 (they shift the alignment of what follows, non-ASCII included) and 0-7 loops;
anything but CDR_LE, and truncated bytes, get a named error."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from ground_node.status_cdr import decode_status
from membrane_sil import rosnode
from membrane_sil.cdr import CdrError
from membrane_sil.msg_layouts import ACS_STATUS as LAYOUT
from tests.unit.msg_fields import message_fields


def _status(seed: int) -> Any:
    from membrane_sil_interfaces.msg import AcsStatus

    rng = np.random.default_rng(seed)

    def text() -> str:
        return "".join(rng.choice(list("abcFDIR: ,°é"), int(rng.integers(0, 9))))

    s = AcsStatus()
    rosnode.stamp(s.header, int(rng.integers(0, 10**13)))
    s.header.frame_id = text()
    s.step, s.mode, s.mode_changes = (
        int(rng.integers(0, 2**40)),
        int(rng.integers(0, 3)),
        int(rng.integers(0, 99)),
    )
    s.mode_reason, s.last_fdir_event, s.last_estimator_event = text(), text(), text()
    s.last_fdir_warning, s.active_faults = text(), text()
    s.estimator_valid = bool(rng.random() < 0.5)
    s.pointing_error_estimated_deg = float(rng.standard_normal())
    for v in (s.target_spin_axis_eci, s.mtq_dipole_commanded):
        v.x, v.y, v.z = (float(c) for c in rng.standard_normal(3))
    s.loop_currents_commanded = [float(c) for c in rng.standard_normal(int(rng.integers(0, 8)))]
    s.saturation_time_s = float(rng.random())
    s.fdir_events, s.rejected_commands = int(rng.integers(0, 9)), int(rng.integers(0, 9))
    s.estimator_reacquisitions, s.fdir_warnings = int(rng.integers(0, 9)), int(rng.integers(0, 9))
    return s


@pytest.mark.parametrize("seed", range(30))
def test_decoded_status_equals_rclpys_deserialisation(seed: int) -> None:
    from rclpy.serialization import deserialize_message, serialize_message

    msg = _status(seed)
    raw = serialize_message(msg)
    expected = message_fields(deserialize_message(raw, type(msg)))
    got = decode_status(raw)
    del expected["header.frame_id"]  # not read: the status's frame is fixed
    for path, value in expected.items():
        obj = got
        for part in path.split("."):
            obj = getattr(obj, part)
        if path == "loop_currents_commanded":
            assert obj.dtype == np.float64 and obj.tolist() == list(value), path
        else:
            assert type(obj) is type(value) or isinstance(value, bool), path
            assert obj == value, path


def test_layout_follows_the_message_definition() -> None:
    from membrane_sil_interfaces.msg import AcsStatus

    assert list(AcsStatus.get_fields_and_field_types()) == [name for name, _ in LAYOUT]


def test_refused_and_truncated_bytes_get_a_named_error() -> None:
    from rclpy.serialization import serialize_message

    raw = serialize_message(_status(1))
    with pytest.raises(CdrError, match="unsupported CDR encapsulation"):
        decode_status(b"\x00\x00" + raw[2:])
    for cut in (len(raw) // 3, len(raw) // 2, len(raw) - 1):
        with pytest.raises(CdrError, match="truncated or malformed"):
            decode_status(raw[:cut])
