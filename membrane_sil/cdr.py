"""Reading ROS 2 messages straight from their serialized bytes (CDR), by a field layout.

For the graph's per-step inputs (acs_node's /sensors/frame, ground_node's /acs/status): rclpy's
conversion builds a Python message object per nested field before the adapter copies the numbers out
again; walking the bytes once and putting only the fields on small namespace objects, with the
message's field names, costs a fraction of that (a sensor frame: 68 µs against 369 µs for rclpy and
167 µs for rosbags' generic deserializer, each followed by the same conversion; docs/architecture.md
"Speed"). The objects read like an rclpy or rosbags message, so the code that reads them is the same.

CDR rules (XCDR1, what Fast DDS sends for these types): each primitive aligned to its size from the
start of the payload (after the 4-byte encapsulation header); a string as a uint32 length (NUL
included) then its bytes; a sequence as a uint32 count then its elements, the first aligned to the
element size. Only little-endian XCDR1 (encapsulation CDR_LE) is accepted; anything else, and bytes
that end early, get a `CdrError` naming the topic. Each layout is checked field for field against the
message definition by its tests (tests/unit/test_frame_cdr.py, tests/unit/test_status_cdr.py).
ROS-free.
"""

from __future__ import annotations

import functools
import struct
from collections.abc import Callable
from types import SimpleNamespace
from typing import Any

import numpy as np

from membrane_sil import simtime

CDR_LE = b"\x00\x01"

# A layout: (field name, kind) in the message's order (membrane_sil/msg_layouts.py). Kinds: "header"
# (std_msgs/Header: the stamp is read, the frame id skipped), "xyz" (Vector3, Point), "xyzw"
# (Quaternion), "f64", "u8" (uint8, bool), "u32", "u64", "str", "f64xN" (a float64[N]: skipped when
# reading, None), "u32[]", "f64[]" (numpy arrays).
Layout = tuple[tuple[str, str], ...]

_XYZ = struct.Struct("<3d")
_XYZW = struct.Struct("<4d")
_F64 = struct.Struct("<d")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_STAMP = struct.Struct("<iII")  # sec, nanosec, then the frame_id string's length


class CdrError(ValueError):
    pass


MALFORMED = (struct.error, ValueError, IndexError, UnicodeDecodeError)  # what short or bad bytes raise


def align(offset: int, size: int) -> int:
    return (offset + size - 1) // size * size


def payload(raw: bytes, topic: str) -> memoryview:
    """The bytes after the encapsulation header, once it is checked to be CDR_LE."""
    if raw[:2] != CDR_LE:
        raise CdrError(f"{topic}: unsupported CDR encapsulation {raw[:2].hex()}")
    return memoryview(raw)[4:]


def stamp_ns(header: Any) -> int:
    """The stamp of a Header read here, from rclpy or from rosbags, in integer nanoseconds."""
    return simtime.join_ns(int(header.stamp.sec), int(header.stamp.nanosec))


def _header(buf: memoryview, o: int) -> tuple[Any, int]:
    o = align(o, 4)
    sec, nanosec, frame_len = _STAMP.unpack_from(buf, o)
    return SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec)), o + 12 + frame_len


def _xyz(buf: memoryview, o: int) -> tuple[Any, int]:
    o = align(o, 8)
    x, y, z = _XYZ.unpack_from(buf, o)
    return SimpleNamespace(x=x, y=y, z=z), o + 24


def _xyzw(buf: memoryview, o: int) -> tuple[Any, int]:
    o = align(o, 8)
    x, y, z, w = _XYZW.unpack_from(buf, o)
    return SimpleNamespace(x=x, y=y, z=z, w=w), o + 32


def _scalar(fmt: struct.Struct) -> Callable[[memoryview, int], tuple[Any, int]]:
    def read(buf: memoryview, o: int) -> tuple[Any, int]:
        o = align(o, fmt.size)
        return fmt.unpack_from(buf, o)[0], o + fmt.size

    return read


def _u8(buf: memoryview, o: int) -> tuple[Any, int]:
    return buf[o], o + 1


def _str(buf: memoryview, o: int) -> tuple[Any, int]:
    o = align(o, 4)
    (n,) = _U32.unpack_from(buf, o)
    o += 4
    if n == 0 or o + n > len(buf):
        raise ValueError(f"string of length {n} at {o}")
    return bytes(buf[o : o + n - 1]).decode(), o + n


def _skip_fixed(n: int) -> Callable[[memoryview, int], tuple[Any, int]]:
    def skip(buf: memoryview, o: int) -> tuple[Any, int]:
        return None, align(o, 8) + 8 * n

    return skip


def _sequence(dtype: str, size: int) -> Callable[[memoryview, int], tuple[Any, int]]:
    def read(buf: memoryview, o: int) -> tuple[Any, int]:
        o = align(o, 4)
        (n,) = _U32.unpack_from(buf, o)
        o += 4
        if n:
            o = align(o, size)
        return np.frombuffer(buf, np.dtype(dtype), n, o).copy(), o + size * n

    return read


READERS: dict[str, Callable[[memoryview, int], tuple[Any, int]]] = {
    "header": _header,
    "xyz": _xyz,
    "xyzw": _xyzw,
    "f64": _scalar(_F64),
    "u8": _u8,
    "u32": _scalar(_U32),
    "u64": _scalar(_U64),
    "str": _str,
    "u32[]": _sequence("<u4", 4),
    "f64[]": _sequence("<f8", 8),
}


@functools.cache
def _readers(layout: Layout) -> tuple[tuple[str, Callable[[memoryview, int], tuple[Any, int]]], ...]:
    return tuple(
        (name, _skip_fixed(int(kind[4:])) if kind.startswith("f64x") else READERS[kind])
        for name, kind in layout
    )


def read_message(buf: memoryview, o: int, layout: Layout) -> tuple[Any, int]:
    """The message at offset `o` of the payload (its fields on a namespace), and the offset after it."""
    msg = SimpleNamespace()
    for name, read in _readers(layout):
        value, o = read(buf, o)
        setattr(msg, name, value)
    return msg, o


def read_count(buf: memoryview, o: int) -> tuple[int, int]:
    """A sequence's element count at `o`, and the offset of its first element."""
    o = align(o, 4)
    return _U32.unpack_from(buf, o)[0], o + 4


def check_end(buf: memoryview, o: int) -> None:
    """Raises if the message read ends past the bytes (a skipped last field lies beyond them)."""
    if o > len(buf):
        raise ValueError(f"{o - len(buf)} bytes missing")


def decode(raw: bytes, topic: str, layout: Layout) -> Any:
    """One whole message of `layout` from its serialized bytes."""
    buf = payload(raw, topic)
    try:
        msg, o = read_message(buf, 0, layout)
        check_end(buf, o)
    except MALFORMED as e:
        raise CdrError(f"{topic}: truncated or malformed message ({len(raw)} bytes): {e}") from e
    return msg


# -- writing -------------------------------------------------------------------------------------
# The same layouts, written from values given in layout order: "header" (t_ns, frame_id), "xyz" and
# "xyzw" sequences of floats, "f64", "u8" (int or bool), "u32", "u64", "str", "f64[]" and "f64xN" (a
# float64[N], N given in the kind) sequences of floats, "u32[]" a sequence of ints. Padding bytes are
# zeros (rclpy leaves them as they were in memory), so equal messages give equal bytes; rclpy
# deserialises what is written to the same message (tests/unit/test_cdr_write.py).
_ZEROS = bytes(8)


class Writer:
    """One serialized message being written (CDR_LE): `message` for nested layouts, `count` before a
    sequence of messages, `data` at the end."""

    __slots__ = ("buf",)

    def __init__(self) -> None:
        self.buf = bytearray(CDR_LE + b"\x00\x00")

    def pad(self, size: int) -> None:
        r = (len(self.buf) - 4) % size
        if r:
            self.buf += _ZEROS[: size - r]

    def header(self, value: tuple[int, str]) -> None:
        t_ns, frame_id = value
        self.pad(4)
        text = frame_id.encode()
        sec, nsec = divmod(t_ns, 1_000_000_000)
        self.buf += _STAMP.pack(sec, nsec, len(text) + 1)
        self.buf += text + b"\x00"

    def floats(self, values: Any) -> None:
        self.pad(8)
        if isinstance(values, np.ndarray) and values.size > 8:  # a membrane's positions: at once
            self.buf += np.ascontiguousarray(values, dtype="<f8").tobytes()
        else:
            self.buf += struct.pack(f"<{len(values)}d", *values)

    def scalar(self, fmt: struct.Struct, value: Any) -> None:
        self.pad(fmt.size)
        self.buf += fmt.pack(value)

    def string(self, value: str) -> None:
        text = value.encode()
        self.pad(4)
        self.buf += _U32.pack(len(text) + 1)
        self.buf += text + b"\x00"

    def sequence(self, values: Any) -> None:
        self.count(len(values))
        if len(values):
            self.floats(values)

    def count(self, n: int) -> None:
        self.pad(4)
        self.buf += _U32.pack(n)

    def message(self, layout: Layout, values: tuple[Any, ...]) -> None:
        for (name, kind), value in zip(layout, values, strict=True):
            if kind == "header":
                self.header(value)
            elif kind in ("xyz", "xyzw") or kind.startswith("f64x"):
                self.floats(value)
            elif kind == "f64":
                self.scalar(_F64, value)
            elif kind == "u8":
                self.buf.append(int(value))
            elif kind == "u32":
                self.scalar(_U32, value)
            elif kind == "u64":
                self.scalar(_U64, value)
            elif kind == "str":
                self.string(value)
            elif kind == "f64[]":
                self.sequence(value)
            elif kind == "u32[]":
                self.count(len(value))
                self.buf += struct.pack(f"<{len(value)}I", *value)
            else:
                raise ValueError(f"{name}: cannot write a field of kind {kind!r}")

    def data(self) -> bytes:
        return bytes(self.buf)


def encode(layout: Layout, values: tuple[Any, ...]) -> bytes:
    """The serialized message (CDR_LE) of `layout` holding `values`, one per field, in order."""
    w = Writer()
    w.message(layout, values)
    return w.data()


def values_of(msg: Any, layout: Layout) -> tuple[Any, ...]:
    """The values of `layout`'s fields on a message-like object (rclpy message or namespace), in the
    form `Writer.message` takes."""
    out: list[Any] = []
    for name, kind in layout:
        v = getattr(msg, name)
        if kind == "header":
            out.append((stamp_ns(v), v.frame_id))
        elif kind == "xyz":
            out.append((v.x, v.y, v.z))
        elif kind == "xyzw":
            out.append((v.x, v.y, v.z, v.w))
        else:
            out.append(v)
    return tuple(out)


def namespace_of(msg: Any, layout: Layout) -> Any:
    """A namespace with `layout`'s fields set to those of `msg` (an rclpy message: its defaults, e.g. a
    quaternion's w = 1), to be filled like the message and written by `values_of`."""
    ns = SimpleNamespace()
    for name, kind in layout:
        v = getattr(msg, name)
        if kind == "header":
            value: Any = SimpleNamespace(
                stamp=SimpleNamespace(sec=v.stamp.sec, nanosec=v.stamp.nanosec), frame_id=v.frame_id
            )
        elif kind in ("xyz", "xyzw"):
            value = SimpleNamespace(**{axis: getattr(v, axis) for axis in kind})
        elif kind.startswith("f64x") or kind.endswith("[]"):
            value = [float(c) for c in v] if kind != "u32[]" else [int(c) for c in v]
        else:
            value = v
        setattr(ns, name, value)
    return ns
