"""sensors_node's CDR reader of /truth/state equals rclpy's deserialisation followed by a field-by-field
copy (`truth_sample` below, what the adapter did before), for truth with and without the membrane and
any loop count, serialized by rclpy or by sim_node's writer (membrane_sil/cdr.py)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from membrane_sil import cdr, rosnode
from membrane_sil.msg_layouts import TRUTH_STATE
from sensors_node.truth_cdr import TruthDecodeError, decode_truth
from sensors_node.types import TruthSample


def truth_sample(msg: Any) -> TruthSample:
    q = msg.hub_attitude_eci
    w, r, v, b = msg.hub_angular_velocity_body, msg.position_eci, msg.velocity_eci, msg.magnetic_field_body
    return TruthSample(
        time_ns=rosnode.stamp_ns(msg.header),
        hub_attitude_eci=np.array([q.x, q.y, q.z, q.w]),
        hub_angular_velocity_body=np.array([w.x, w.y, w.z]),
        position_eci=np.array([r.x, r.y, r.z]),
        velocity_eci=np.array([v.x, v.y, v.z]),
        magnetic_field_body=np.array([b.x, b.y, b.z]),
        membrane_positions_body=np.asarray(msg.membrane_positions_body, dtype=float).reshape(-1, 3),
        sun_direction_eci=np.array(
            [msg.sun_direction_eci.x, msg.sun_direction_eci.y, msg.sun_direction_eci.z]
        ),
        in_eclipse=bool(msg.in_eclipse),
        mtq_dipole_applied=np.array(
            [msg.mtq_dipole_applied.x, msg.mtq_dipole_applied.y, msg.mtq_dipole_applied.z]
        ),
        loop_currents_applied=np.asarray(msg.loop_currents_applied, dtype=float),
    )


def _truth(n_membrane: int, n_loops: int, frame_id: str = "eci", seed: int = 0) -> object:
    from membrane_sil_interfaces.msg import TruthState

    rng = np.random.default_rng(seed)
    m = TruthState()
    m.header.stamp.sec, m.header.stamp.nanosec = 1234, 500_000_000
    m.header.frame_id = frame_id
    m.step = 12345
    m.hub_attitude_eci.x, m.hub_attitude_eci.y, m.hub_attitude_eci.z, m.hub_attitude_eci.w = rng.normal(
        size=4
    )
    for name in (
        "hub_angular_velocity_body",
        "position_eci",
        "velocity_eci",
        "magnetic_field_eci",
        "magnetic_field_body",
        "spin_axis_eci",
        "sun_direction_eci",
        "mtq_dipole_applied",
    ):
        v = getattr(m, name)
        v.x, v.y, v.z = rng.normal(size=3)
    m.in_eclipse = bool(n_loops % 2)
    m.particle_count = 221
    m.membrane_positions_body = rng.normal(size=3 * n_membrane).tolist()
    m.loop_currents_applied = rng.normal(size=n_loops).tolist()
    m.rejected_commands, m.energy_j = 3, 1.5
    return m


@pytest.mark.parametrize(
    ("n_membrane", "n_loops", "frame_id"),
    [(0, 4, "eci"), (221, 4, "eci"), (221, 0, "e"), (0, 1, ""), (1, 7, "body")],
)
def test_decoded_truth_equals_the_rclpy_message(n_membrane: int, n_loops: int, frame_id: str) -> None:
    from rclpy.serialization import serialize_message

    msg = _truth(n_membrane, n_loops, frame_id)
    # as rclpy writes it, and as sim_node does (membrane_sil/cdr.py)
    for raw in (serialize_message(msg), cdr.encode(TRUTH_STATE, cdr.values_of(msg, TRUTH_STATE))):
        _check(decode_truth(raw), msg)


def _check(decoded: tuple[TruthSample, int], msg: Any) -> None:
    sample, step = decoded
    want = truth_sample(msg)
    assert (step, sample.time_ns, want.time_ns) == (12345, 1234_500_000_000, 1234_500_000_000)
    for name, value in vars(want).items():
        got = getattr(sample, name)
        assert np.array_equal(np.asarray(got), np.asarray(value)), name
        assert np.asarray(got).shape == np.asarray(value).shape, name


@pytest.mark.parametrize("encapsulation", ["0000", "0007"])  # big-endian CDR; XCDR2 little-endian
def test_an_encapsulation_other_than_cdr_le_is_refused(encapsulation: str) -> None:
    with pytest.raises(TruthDecodeError, match=f"unsupported CDR encapsulation {encapsulation}"):
        decode_truth(bytes.fromhex(encapsulation) + bytes(402))
