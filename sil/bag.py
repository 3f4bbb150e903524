"""Bag files (rosbag2, MCAP) through `rosbags`: typestore with our custom types, writer, reader.

ROS-free: works from the .msg sources, so bags can be written and read without rclpy.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from membrane_sil.topics import TOPICS, Topic

INTERFACES = "membrane_sil_interfaces"
MSG_DIR = Path(__file__).resolve().parent.parent / "ros_ws" / "src" / INTERFACES / "msg"
BAG_VERSION: Literal[9] = 9  # rosbag2 metadata version (Jazzy reads 8 and 9)


def make_typestore() -> Any:
    """ROS 2 Jazzy types plus every membrane_sil_interfaces message, from the .msg sources."""
    ts = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for f in sorted(MSG_DIR.glob("*.msg")):
        types.update(get_types_from_msg(f.read_text(), f"{INTERFACES}/msg/{f.stem}"))
    ts.register(types)
    return ts


def header_stamp_ns(raw: bytes | memoryview) -> int:
    """Stamp of a CDR message whose first field is a Header or a Time (all our topics)."""
    if len(raw) < 12:
        raise ValueError(f"message of {len(raw)} bytes is too short for a stamp")
    little = raw[1] == 1
    sec, nsec = struct.unpack_from("<iI" if little else ">iI", raw, 4)
    return sec * 1_000_000_000 + nsec


class BagWriter:
    """One MCAP bag holding every topic of the graph; message time = header stamp (sim time)."""

    def __init__(self, path: str | Path, topics: tuple[Topic, ...] = TOPICS) -> None:
        self.path = Path(path)
        self.typestore = make_typestore()
        self.writer = Writer(self.path, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.connections = {
            t.name: self.writer.add_connection(t.name, t.msgtype, typestore=self.typestore) for t in topics
        }
        self.counts = dict.fromkeys(self.connections, 0)
        self.closed = False

    def set_metadata(self, key: str, value: str) -> None:
        self.writer.set_custom_data(key, value)

    def write_raw(self, topic: str, raw: bytes | memoryview, stamp_ns: int | None = None) -> None:
        t = header_stamp_ns(raw) if stamp_ns is None else stamp_ns
        self.writer.write(self.connections[topic], t, bytes(raw))
        self.counts[topic] += 1

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.writer.close()


class BagError(ValueError):
    """A bag that is missing, foreign, truncated or corrupt; the message says which and where."""


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[tuple[str, int, Any]]:
    """(topic, stamp_ns, deserialised message) in stamp order; BagError on a bad bag."""
    ts = make_typestore()
    p = Path(path)
    if not (p / "metadata.yaml").is_file() and not p.is_file():
        raise BagError(f"no rosbag2 bag at {p} (no metadata.yaml)")
    count = 0
    try:
        with Reader(p) as reader:
            conns = [c for c in reader.connections if topics is None or c.topic in topics]
            for conn, t_ns, raw in reader.messages(connections=conns):
                msg = ts.deserialize_cdr(raw, conn.msgtype)
                count += 1
                yield conn.topic, t_ns, msg
    except BagError:
        raise
    except Exception as e:  # rosbags raises many types for foreign / truncated files
        raise BagError(f"{p}: unreadable after {count} messages ({type(e).__name__}: {e})") from e


def topic_counts(path: str | Path) -> dict[str, int]:
    with Reader(path) as reader:
        return {c.topic: c.msgcount for c in reader.connections}


def custom_data(path: str | Path) -> dict[str, str]:
    """The `custom_data` of the bag's metadata.yaml (scenario and parameters of the run)."""
    import yaml

    meta = yaml.safe_load((Path(path) / "metadata.yaml").read_text())
    return dict(meta["rosbag2_bagfile_information"].get("custom_data") or {})
