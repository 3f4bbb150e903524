"""/truth/state as sensors_node reads it: the serialized message (CDR) straight to a `TruthSample`.

rclpy's conversion builds a Python object per nested field (a TruthState is 12 messages) before the
adapter copies the numbers out again; here the numbers are read from the bytes with numpy, at offsets
fixed by TruthState.msg and the CDR alignment rules (each primitive aligned to its size from the start
of the payload, after the 4-byte encapsulation header; sequences as a uint32 count then the
elements). Only little-endian XCDR1 (encapsulation CDR_LE) is accepted, which is what Fast DDS sends
for these types; XCDR2 aligns 8-byte values to 4 and is refused rather than misread. The result equals rclpy's
deserialisation copied field by field (tests/unit/test_truth_cdr.py).
"""

from __future__ import annotations

import struct

import numpy as np

from sensors_node.types import TruthSample

_CDR_LE = b"\x00\x01"
_F64 = np.dtype("<f8")


class TruthDecodeError(ValueError):
    pass


def _align(offset: int, size: int) -> int:
    return (offset + size - 1) // size * size


def decode_truth(raw: bytes) -> tuple[TruthSample, int]:
    """(the sample, its step index) of one serialized TruthState."""
    if raw[:2] != _CDR_LE:
        raise TruthDecodeError(f"/truth/state: unsupported CDR encapsulation {raw[:2].hex()}")
    buf = memoryview(raw)[4:]
    sec, nanosec, frame_len = struct.unpack_from("<iII", buf, 0)
    o = _align(12 + frame_len, 8)
    (step,) = struct.unpack_from("<Q", buf, o)
    o += 8
    # quaternion (4), then 8 vectors of 3: rate, position, velocity, field eci, field body, spin axis, sun
    head = np.frombuffer(buf, _F64, 4 + 7 * 3, o)
    o += head.nbytes
    in_eclipse = buf[o] != 0
    o = _align(o + 1, 4) + 4  # particle_count (uint32): not needed, the positions carry their length
    (n_membrane,) = struct.unpack_from("<I", buf, o)
    o = _align(o + 4, 8) if n_membrane else o + 4
    membrane = np.frombuffer(buf, _F64, n_membrane, o).reshape(-1, 3)
    o = _align(o + 8 * n_membrane, 8)
    mtq = np.frombuffer(buf, _F64, 3, o)
    o += 24
    (n_loops,) = struct.unpack_from("<I", buf, o)
    o = _align(o + 4, 8) if n_loops else o + 4
    loops = np.frombuffer(buf, _F64, n_loops, o)
    sample = TruthSample(
        time_ns=sec * 1_000_000_000 + nanosec,
        hub_attitude_eci=head[0:4].copy(),
        hub_angular_velocity_body=head[4:7].copy(),
        position_eci=head[7:10].copy(),
        velocity_eci=head[10:13].copy(),
        magnetic_field_body=head[16:19].copy(),
        membrane_positions_body=membrane.copy(),
        sun_direction_eci=head[22:25].copy(),
        in_eclipse=bool(in_eclipse),
        mtq_dipole_applied=mtq.copy(),
        loop_currents_applied=loops.copy(),
    )
    return sample, int(step)
