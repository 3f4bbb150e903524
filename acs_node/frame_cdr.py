"""/sensors/frame as acs_node reads it: the serialized SensorFrame (CDR) straight to the flight
software's `SensorFrame`.

rclpy's conversion builds a Python message per sample and per nested field (an Imu is 8 messages and 3
numpy arrays, most of them covariances the flight software does not read) before `inputs.sensor_frame`
copies the numbers out again. Here the bytes are walked once, by the layout of each unit's message type
(`LAYOUTS`, from the .msg files) and the CDR rules: each primitive aligned to its size from the start of
the payload (after the 4-byte encapsulation header), strings and sequences as a uint32 count then the
elements. The fields are put on small namespace objects with the message's field names, so each
unit's row of the channel table (`sensor_channels.SensorChannel.from_message`) reads them as it reads
an rclpy or rosbags message: one conversion, not two. Only little-endian XCDR1 (encapsulation CDR_LE),
what Fast DDS sends for these types, is accepted; anything else is refused with a named error. The
result equals `inputs.sensor_frame` of rclpy's deserialisation (tests/unit/test_frame_cdr.py).
ROS-free.
"""

from __future__ import annotations

import struct
from types import SimpleNamespace
from typing import Any

import numpy as np

from acs_node.flight_software import SensorFrame
from membrane_sil.sensor_channels import CHANNELS

_CDR_LE = b"\x00\x01"

# Field kinds: "header" (std_msgs/Header), "xyz" (Vector3/Point), "xyzw" (Quaternion), "f64x9"
# (float64[9]), "f64", "u8" (uint8/bool), "u32[]" (uint32[]), "f64[]" (float64[]).
LAYOUTS: dict[str, tuple[tuple[str, str], ...]] = {
    "sensor_msgs/msg/Imu": (
        ("header", "header"),
        ("orientation", "xyzw"),
        ("orientation_covariance", "f64x9"),
        ("angular_velocity", "xyz"),
        ("angular_velocity_covariance", "f64x9"),
        ("linear_acceleration", "xyz"),
        ("linear_acceleration_covariance", "f64x9"),
    ),
    "membrane_sil_interfaces/msg/StarTrackerAttitude": (
        ("header", "header"),
        ("orientation", "xyzw"),
        ("valid", "u8"),
        ("status", "u8"),
        ("sigma", "xyz"),
    ),
    "sensor_msgs/msg/MagneticField": (
        ("header", "header"),
        ("magnetic_field", "xyz"),
        ("magnetic_field_covariance", "f64x9"),
    ),
    "membrane_sil_interfaces/msg/GpsSolution": (
        ("header", "header"),
        ("fix_status", "u8"),
        ("position", "xyz"),
        ("velocity", "xyz"),
        ("position_sigma_m", "f64"),
        ("velocity_sigma_mps", "f64"),
    ),
    "membrane_sil_interfaces/msg/MembraneCameraObservation": (
        ("header", "header"),
        ("valid", "u8"),
        ("particle_indices", "u32[]"),
        ("edge_displacement_body", "f64[]"),
    ),
    "membrane_sil_interfaces/msg/SunSensor": (
        ("header", "header"),
        ("sun_direction_body", "xyz"),
        ("valid", "u8"),
    ),
    "geometry_msgs/msg/Vector3Stamped": (("header", "header"), ("vector", "xyz")),
    "membrane_sil_interfaces/msg/LoopCurrentTelemetry": (("header", "header"), ("current_a", "f64[]")),
}

_XYZ = struct.Struct("<3d")
_XYZW = struct.Struct("<4d")
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iII")  # sec, nanosec, then the frame_id string's length


class FrameDecodeError(ValueError):
    pass


def _align(offset: int, size: int) -> int:
    return (offset + size - 1) // size * size


def _read_header(buf: memoryview, o: int) -> tuple[Any, int]:
    o = _align(o, 4)
    sec, nanosec, frame_len = _STAMP.unpack_from(buf, o)
    header = SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec))
    return header, o + 12 + frame_len  # the frame id is not read: each unit's frame is fixed


def _read_sequence(buf: memoryview, o: int, fmt: str, size: int) -> tuple[np.ndarray, int]:
    o = _align(o, 4)
    (n,) = _U32.unpack_from(buf, o)
    o += 4
    if n:
        o = _align(o, size)
    values = np.frombuffer(buf, np.dtype(fmt), n, o).copy()
    return values, o + size * n


def _read_message(buf: memoryview, o: int, layout: tuple[tuple[str, str], ...]) -> tuple[Any, int]:
    msg = SimpleNamespace()
    for name, kind in layout:
        if kind == "header":
            value, o = _read_header(buf, o)
        elif kind == "xyz":
            o = _align(o, 8)
            x, y, z = _XYZ.unpack_from(buf, o)
            value, o = SimpleNamespace(x=x, y=y, z=z), o + 24
        elif kind == "xyzw":
            o = _align(o, 8)
            x, y, z, w = _XYZW.unpack_from(buf, o)
            value, o = SimpleNamespace(x=x, y=y, z=z, w=w), o + 32
        elif kind == "f64x9":
            value, o = None, _align(o, 8) + 72  # covariances: not read by the flight software
        elif kind == "f64":
            o = _align(o, 8)
            (value,) = struct.unpack_from("<d", buf, o)
            o += 8
        elif kind == "u8":
            value, o = buf[o], o + 1
        elif kind == "u32[]":
            value, o = _read_sequence(buf, o, "<u4", 4)
        elif kind == "f64[]":
            value, o = _read_sequence(buf, o, "<f8", 8)
        else:  # pragma: no cover - LAYOUTS is fixed
            raise AssertionError(kind)
        setattr(msg, name, value)
    return msg, o


def decode_frame(raw: bytes) -> SensorFrame:
    """The flight software's inputs of one step from its serialized /sensors/frame message."""
    if raw[:2] != _CDR_LE:
        raise FrameDecodeError(f"/sensors/frame: unsupported CDR encapsulation {raw[:2].hex()}")
    buf = memoryview(raw)[4:]
    try:
        header, o = _read_header(buf, 0)
        o = _align(o, 8)
        (step,) = struct.unpack_from("<Q", buf, o)
        o += 8
        frame = SensorFrame(time_ns=header.stamp.sec * 1_000_000_000 + header.stamp.nanosec, step=step)
        for channel in CHANNELS:  # SensorFrame.msg has one list per unit, in this order
            layout = LAYOUTS[channel.msgtype]
            o = _align(o, 4)
            (n,) = _U32.unpack_from(buf, o)
            o += 4
            for _ in range(n):
                m, o = _read_message(buf, o, layout)
                stamp = m.header.stamp
                frame.add(channel.sensor, stamp.sec * 1_000_000_000 + stamp.nanosec, channel.from_message(m))
        if o > len(buf):  # the last field skipped (a covariance) lies past the end
            raise ValueError(f"{o - len(buf)} bytes missing")
    except (struct.error, ValueError, IndexError) as e:
        raise FrameDecodeError(
            f"/sensors/frame: truncated or malformed message ({len(raw)} bytes): {e}"
        ) from e
    return frame
