"""Bag files (rosbag2, MCAP) through `rosbags`: typestore with our custom types, writer, reader.

Messages are typed from the .msg sources (no rclpy needed to read a bag). Writing records each
topic's offered QoS profile, which comes from `membrane_sil.rosnode.qos_for` (so it imports rclpy).
"""

from __future__ import annotations

import mmap
import os
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from membrane_sil.topics import RECORDED, Topic

INTERFACES = "membrane_sil_interfaces"
MSG_DIR = Path(__file__).resolve().parent.parent / "ros_ws" / "src" / INTERFACES / "msg"
BAG_VERSION: Literal[9] = 9  # rosbag2 metadata version (Jazzy reads 8 and 9)


def make_typestore() -> Any:
    """ROS 2 Jazzy types plus every membrane_sil_interfaces message, from the .msg sources."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # (slow import: here, not above)

    ts = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for f in sorted(MSG_DIR.glob("*.msg")):
        types.update(get_types_from_msg(f.read_text(), f"{INTERFACES}/msg/{f.stem}"))
    ts.register(types)
    return ts


# Types whose first field is a sequence of stamped items (tf2_msgs/TFMessage: TransformStamped[]): the
# stamp of the first item, after the sequence's uint32 length. Every other topic starts with its stamp.
STAMP_OFFSET: dict[str, int] = {"tf2_msgs/msg/TFMessage": 4}


def header_stamp_ns(raw: bytes | memoryview, offset: int = 0) -> int:
    """Stamp of a CDR message whose first field is a Header or a Time (`offset` 0), or a sequence of
    stamped items (`offset` 4, STAMP_OFFSET)."""
    if len(raw) < 12 + offset:
        raise ValueError(f"message of {len(raw)} bytes is too short for a stamp")
    little = raw[1] == 1
    sec, nsec = struct.unpack_from("<iI" if little else ">iI", raw, 4 + offset)
    return sec * 1_000_000_000 + nsec


def clock_cdr(t_ns: int) -> bytes:
    """A rosgraph_msgs/Clock of time `t_ns` serialized as rclpy does (CDR little endian): the bag's
    /clock, written from the truth's stamps (topics.Topic.recorded_from)."""
    sec, nsec = divmod(t_ns, 1_000_000_000)
    return b"\x00\x01\x00\x00" + struct.pack("<iI", sec, nsec)


def offered_qos(topic: Topic) -> Any:
    """The QoS profile the graph's publisher of `topic` offers (`rosnode.qos_for`), as rosbags' Qos:
    what rosbag2 records per publisher, so that bag players and viewers see latched topics as
    transient local."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    from membrane_sil.rosnode import qos_for

    p = qos_for(topic)

    def span(d: Any) -> Any:
        sec, nsec = divmod(int(d.nanoseconds), 1_000_000_000)
        return QosTime(sec, nsec)  # 0 s 0 ns: the RMW default (infinite)

    history = QosHistory[p.history.name]
    return Qos(
        history=history,
        depth=0 if history == QosHistory.KEEP_ALL else int(p.depth),  # KEEP_ALL has no depth
        reliability=QosReliability[p.reliability.name],
        durability=QosDurability[p.durability.name],
        deadline=span(p.deadline),
        lifespan=span(p.lifespan),
        liveliness=QosLiveliness[p.liveliness.name],
        liveliness_lease_duration=span(p.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(p.avoid_ros_namespace_conventions),
    )


class BagWriter:
    """One MCAP bag holding every topic of the graph; message time = header stamp (sim time).

    Chunks are zstd-compressed (`compress`), as rosbag2's MCAP storage does with its zstd presets:
    the file stays a plain MCAP file whose chunks any MCAP reader decompresses, and metadata.yaml
    says no file or message compression. rosbags closes a chunk after 1 MiB of messages and
    compresses it then (zstd level 3, no chunk CRC), so a killed recorder loses at most that chunk."""

    def __init__(
        self,
        path: str | Path,
        topics: tuple[Topic, ...] = RECORDED,
        compress: bool = True,
        typestore: Any = None,
    ) -> None:
        """`typestore`: make_typestore()'s, when the caller already has one (it takes ~0.7 s)."""
        from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

        self.path = Path(path)
        self.typestore = make_typestore() if typestore is None else typestore
        self.writer = Writer(self.path, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP)
        if compress:
            self.writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self.writer.open()
        self.connections = {
            t.name: self.writer.add_connection(
                t.name, t.msgtype, typestore=self.typestore, offered_qos_profiles=[offered_qos(t)]
            )
            for t in topics
        }
        self.counts = dict.fromkeys(self.connections, 0)
        self.stamp_offsets = {t.name: STAMP_OFFSET.get(t.msgtype, 0) for t in topics}
        self.closed = False

    def set_metadata(self, key: str, value: str) -> None:
        self.writer.set_custom_data(key, value)

    def write_raw(self, topic: str, raw: bytes | memoryview, stamp_ns: int | None = None) -> None:
        t = header_stamp_ns(raw, self.stamp_offsets[topic]) if stamp_ns is None else stamp_ns
        self.writer.write(self.connections[topic], t, bytes(raw))
        self.counts[topic] += 1

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.writer.close()


class BagError(ValueError):
    """A bag that is missing, foreign, truncated or corrupt; the message says which and where."""


def bag_folder(path: str | Path) -> Path:
    """A bag folder, or a run folder (`sil run --out DIR`) holding one in bag/ -> the bag folder.

    A bag folder holds metadata.yaml, or only the .mcap file of a recording that was cut (then
    bag_recovery rewrites it). BagError naming what `path` is otherwise."""
    p = Path(path)

    def is_bag(d: Path) -> bool:
        return (d / "metadata.yaml").is_file() or any(d.glob("*.mcap"))

    if not p.exists():
        raise BagError(f"bag not found: {p}")
    if not p.is_dir():
        raise BagError(f"{p} is a file; give its bag folder (holding metadata.yaml) or the run folder")
    if is_bag(p):
        return p
    if (p / "bag").is_dir():
        if is_bag(p / "bag"):
            return p / "bag"
        raise BagError(f"{p}: run folder whose bag/ holds no bag (no metadata.yaml, no .mcap file)")
    raise BagError(f"{p}: neither a bag folder (metadata.yaml, .mcap file) nor a run folder (bag/)")


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[tuple[str, int, Any]]:
    """(topic, stamp_ns, deserialised message) in stamp order; BagError on a bad bag."""
    from rosbags.rosbag2 import Reader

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
    from rosbags.rosbag2 import Reader

    with Reader(path) as reader:
        return {c.topic: c.msgcount for c in reader.connections}


def custom_data(path: str | Path) -> dict[str, str]:
    """The `custom_data` of the bag's metadata.yaml (scenario and parameters of the run)."""
    import yaml

    meta = yaml.safe_load((Path(path) / "metadata.yaml").read_text())
    return dict(meta["rosbag2_bagfile_information"].get("custom_data") or {})


# ---------------------------------------------------------------------------------------------
# Fast columnar reading (post-run analysis): numpy straight on the raw CDR of an indexed MCAP file.
#
# `read_messages` deserialises every message in Python (tens of microseconds each, and the truth
# message carries hundreds of doubles); the run analysis needs a few fields of three topics. Here the
# MCAP summary (chunk indexes, message indexes) gives every message's place in the file, and the CDR
# layout is walked field by field for all messages of a topic at once (one numpy operation per field),
# from the message definition stored in the bag's schema record. Only the fields asked for are copied
# out, bit for bit. Compressed chunks (zstd, lz4) are decompressed into memory first. Anything this
# reader does not handle (a bag without summary, big-endian or XCDR2 payloads, wstring) raises
# FastReadUnsupportedError: the caller then uses read_messages.

_MCAP_MAGIC = b"\x89MCAP0\r\n"
_PRIMITIVES: dict[str, str] = {
    "bool": "u1",
    "byte": "u1",
    "char": "u1",
    "uint8": "u1",
    "int8": "i1",
    "uint16": "<u2",
    "int16": "<i2",
    "uint32": "<u4",
    "int32": "<i4",
    "uint64": "<u8",
    "int64": "<i8",
    "float32": "<f4",
    "float64": "<f8",
}


class FastReadUnsupportedError(Exception):
    """The bag or a message type is outside what `read_columns` handles (use read_messages)."""


@dataclass(frozen=True)
class _MsgField:
    name: str
    base: str  # a primitive, "string", or a message type "pkg/msg/Name"
    kind: str  # "one" | "array" (fixed length) | "seq" (unbounded or bounded sequence)
    length: int = 0  # fixed array length


def _parse_schema(name: str, text: str) -> dict[str, list[_MsgField]]:
    """Message definitions of a ros2msg schema record (the type and its dependencies, concatenated)."""
    sections = text.split("\n" + "=" * 80 + "\n")
    out: dict[str, list[_MsgField]] = {}
    for k, sec in enumerate(sections):
        lines = sec.split("\n")
        if k == 0:
            tname = name
        else:
            if not lines[0].startswith("MSG: "):
                raise FastReadUnsupportedError(f"schema of {name}: unexpected section {lines[0]!r}")
            tname = _full_name(lines[0][5:].strip(), name)
            lines = lines[1:]
        fields: list[_MsgField] = []
        for line in lines:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            if len(parts) < 2:
                raise FastReadUnsupportedError(f"schema of {tname}: cannot parse {line!r}")
            typ, fname = parts[0], parts[1]
            if "=" in fname or (len(parts) > 2 and parts[2].startswith("=")) or "=" in typ:
                continue  # a constant
            kind, length = "one", 0
            if typ.endswith("]"):
                typ, bracket = typ[:-1].split("[", 1)
                if bracket == "" or bracket.startswith("<="):
                    kind = "seq"
                else:
                    kind, length = "array", int(bracket)
            if typ.startswith("string<=") or typ == "string":
                typ = "string"
            elif typ not in _PRIMITIVES:
                if typ in ("wstring",) or typ.startswith("wstring"):
                    raise FastReadUnsupportedError(f"schema of {tname}: wstring")
                typ = _full_name(typ, tname)
            fields.append(_MsgField(fname, typ, kind, length))
        if not fields:
            raise FastReadUnsupportedError(f"schema of {tname}: empty message")
        out[tname] = fields
    return out


def _full_name(typ: str, context: str) -> str:
    parts = typ.split("/")
    if len(parts) == 3:
        return typ
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if typ == "Header":
        return "std_msgs/msg/Header"
    return f"{context.split('/')[0]}/msg/{typ}"


class TopicColumns:
    """Every message of one topic, in the order `read_messages` yields them; fields by dotted path.

    `scalar("header.stamp.sec")` -> (N,), `array("covariance")` -> (N, 36) (a fixed array or a
    sequence of one length in every message), `take("membrane_positions_body", idx)` -> (N, len(idx)),
    `strings("last_fdir_event", rows)` -> the strings of those messages.
    """

    def __init__(
        self,
        topic: str,
        buf: NDArray[np.uint8],
        stamps_ns: NDArray[np.int64],
        locs: dict[str, tuple[str, NDArray[np.int64], NDArray[np.int64] | None]],
    ) -> None:
        self.topic = topic
        self.stamps_ns = stamps_ns
        self._buf = buf
        self._locs = locs  # path -> (numpy dtype or "string", absolute position, element count)

    def __len__(self) -> int:
        return len(self.stamps_ns)

    def _loc(self, path: str) -> tuple[str, NDArray[np.int64], NDArray[np.int64] | None]:
        try:
            return self._locs[path]
        except KeyError:
            raise KeyError(f"{self.topic}: no field {path!r}") from None

    def scalar(self, path: str) -> NDArray[Any]:
        dtype, pos, count = self._loc(path)
        if count is not None:
            raise KeyError(f"{self.topic}: {path!r} is not a single value")
        return _gather(self._buf, pos, np.dtype(dtype), 1)[:, 0]

    def counts(self, path: str) -> NDArray[np.int64]:
        count = self._loc(path)[2]
        if count is None:
            raise KeyError(f"{self.topic}: {path!r} is a single value")
        return count

    def array(self, path: str) -> NDArray[Any]:
        dtype, pos, count = self._loc(path)
        if count is None or dtype == "string":
            raise KeyError(f"{self.topic}: {path!r} is not an array of numbers")
        n = int(count[0]) if len(count) else 0
        if len(count) and np.any(count != n):
            raise ValueError(f"{self.topic}: {path!r} has different lengths in different messages")
        return _gather(self._buf, pos, np.dtype(dtype), n)

    def take(
        self, path: str, index: NDArray[np.int64], rows: NDArray[np.int64] | None = None
    ) -> NDArray[Any]:
        """Elements `index` of a numeric array field, (N, len(index)), of every message or of the
        messages `rows`; IndexError if one of them is short."""
        dtype, pos, count = self._loc(path)
        if count is None or dtype == "string":
            raise KeyError(f"{self.topic}: {path!r} is not an array of numbers")
        if rows is not None:
            pos, count = pos[rows], count[rows]
        index = np.asarray(index, dtype=np.int64)
        if len(pos) and len(index) and (index.min() < 0 or np.any(index.max() >= count)):
            raise IndexError(f"{self.topic}: index out of range for {path!r}")
        dt = np.dtype(dtype)
        start = pos[:, None] + index[None, :] * dt.itemsize  # (N, K)
        idx = start[..., None] + np.arange(dt.itemsize)
        return self._buf[idx].reshape(len(pos), -1).view(dt).reshape(len(pos), len(index))

    def row(self, path: str, r: int) -> NDArray[Any]:
        """The numeric array field `path` of message `r` (any length)."""
        dtype, pos, count = self._loc(path)
        if count is None or dtype == "string":
            raise KeyError(f"{self.topic}: {path!r} is not an array of numbers")
        return _gather(self._buf, pos[r : r + 1], np.dtype(dtype), int(count[r]))[0]

    def strings(self, path: str, rows: NDArray[np.int64] | None = None) -> list[str]:
        dtype, pos, count = self._loc(path)
        if dtype != "string" or count is None:
            raise KeyError(f"{self.topic}: {path!r} is not a string")
        sel = range(len(pos)) if rows is None else [int(r) for r in rows]
        out = []
        for r in sel:
            n = int(count[r])
            raw = self._buf[pos[r] : pos[r] + max(0, n - 1)].tobytes()  # without the terminating NUL
            out.append(raw.decode())
        return out


def _gather(buf: NDArray[np.uint8], pos: NDArray[np.int64], dtype: np.dtype[Any], n: int) -> NDArray[Any]:
    """(N, n) values of `dtype` starting at byte positions `pos` of `buf` (unaligned, copied)."""
    size = dtype.itemsize * n
    if size == 0:
        return np.zeros((len(pos), n), dtype=dtype)
    rows = buf[pos[:, None] + np.arange(size)]
    return np.ascontiguousarray(rows).view(dtype).reshape(len(pos), n)


class _Walker:
    """Walks the CDR layout of one message type over N messages at once (positions per message)."""

    def __init__(
        self,
        defs: dict[str, list[_MsgField]],
        buf: NDArray[np.uint8],
        origin: NDArray[np.int64],
        size: NDArray[np.int64],
    ) -> None:
        self.defs = defs
        self.buf = buf
        self.origin = origin  # absolute position of the CDR data (after the 4-byte encapsulation)
        self.size = size  # bytes of CDR data per message
        self.locs: dict[str, tuple[str, NDArray[np.int64], NDArray[np.int64] | None]] = {}

    def _check(self, rel: NDArray[np.int64]) -> None:
        if len(rel) and np.any(rel > self.size):
            raise BagError("message shorter than its type's layout (truncated or foreign data)")

    def _u32(self, rel: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        rel = (rel + 3) & -4
        self._check(rel + 4)
        value = _gather(self.buf, self.origin + rel, np.dtype("<u4"), 1)[:, 0].astype(np.int64)
        return rel + 4, value

    def walk(self, tname: str, rel: NDArray[np.int64], prefix: str = "") -> NDArray[np.int64]:
        try:
            fields = self.defs[tname]
        except KeyError:
            raise FastReadUnsupportedError(f"no definition of {tname} in the schema") from None
        for f in fields:
            path = prefix + f.name
            if f.base == "string":
                if f.kind != "one":
                    raise FastReadUnsupportedError(f"{path}: arrays of strings")
                rel, n = self._u32(rel)
                self.locs[path] = ("string", self.origin + rel, n)
                rel = rel + n
                self._check(rel)
            elif f.base in _PRIMITIVES:
                dt = np.dtype(_PRIMITIVES[f.base])
                a = dt.itemsize
                if f.kind == "one":
                    rel = (rel + a - 1) & -a
                    self.locs[path] = (dt.str, self.origin + rel, None)
                    rel = rel + a
                elif f.kind == "array":
                    rel = (rel + a - 1) & -a
                    self.locs[path] = (dt.str, self.origin + rel, np.full(len(rel), f.length, dtype=np.int64))
                    rel = rel + a * f.length
                else:
                    rel, n = self._u32(rel)
                    rel = np.where(n > 0, (rel + a - 1) & -a, rel)  # rosbags/Fast-CDR: aligned if not empty
                    self.locs[path] = (dt.str, self.origin + rel, n)
                    rel = rel + a * n
                self._check(rel)
            else:
                if f.kind == "one":
                    rel = self.walk(f.base, rel, path + ".")
                elif f.kind == "array" and f.length == 1:
                    rel = self.walk(f.base, rel, path + "[0].")
                else:
                    raise FastReadUnsupportedError(f"{path}: arrays of messages")
        return rel


def read_columns(path: str | Path, topics: list[str]) -> dict[str, TopicColumns]:
    """Columnar read of `topics` (each present in the result, possibly with no messages).

    BagError on a bad bag as read_messages; FastReadUnsupportedError if the file needs read_messages.
    """
    p = Path(path)
    if not (p / "metadata.yaml").is_file():
        raise BagError(f"no rosbag2 bag at {p} (no metadata.yaml)")
    files = sorted(p.glob("*.mcap"))
    if len(files) != 1:
        raise FastReadUnsupportedError(f"{p}: {len(files)} MCAP files")
    with open(files[0], "rb") as f:
        if os.fstat(f.fileno()).st_size == 0:
            raise FastReadUnsupportedError(f"{files[0]}: empty")
        mm = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)  # stays mapped while a view of it lives
    n = len(mm)
    if n < 2 * len(_MCAP_MAGIC) + 29 or mm[:8] != _MCAP_MAGIC or mm[-8:] != _MCAP_MAGIC:
        raise FastReadUnsupportedError(f"{files[0]}: not a finished MCAP file")
    footer = mm[n - 37 : n - 8]
    if footer[0] != 0x02:
        raise FastReadUnsupportedError(f"{files[0]}: no MCAP footer")
    (summary_start,) = struct.unpack_from("<Q", footer, 9)
    if summary_start == 0:
        raise FastReadUnsupportedError(f"{files[0]}: MCAP file without summary")
    summary = mm[summary_start : n - 37]

    schemas: dict[int, tuple[str, str, str]] = {}
    channels: dict[int, tuple[str, int, str]] = {}
    chunks: list[tuple[int, str, dict[int, int]]] = []
    off = 0
    while off < len(summary):
        op = summary[off]
        (length,) = struct.unpack_from("<Q", summary, off + 1)
        rec = summary[off + 9 : off + 9 + length]
        off += 9 + length
        if op == 0x03:
            sid, nlen = struct.unpack_from("<HI", rec, 0)
            name = rec[6 : 6 + nlen].decode()
            o = 6 + nlen
            (elen,) = struct.unpack_from("<I", rec, o)
            encoding = rec[o + 4 : o + 4 + elen].decode()
            o += 4 + elen
            (dlen,) = struct.unpack_from("<I", rec, o)
            schemas[sid] = (name, encoding, rec[o + 4 : o + 4 + dlen].decode())
        elif op == 0x04:
            cid, sid, tlen = struct.unpack_from("<HHI", rec, 0)
            topic = rec[8 : 8 + tlen].decode()
            o = 8 + tlen
            (elen,) = struct.unpack_from("<I", rec, o)
            channels[cid] = (topic, sid, rec[o + 4 : o + 4 + elen].decode())
        elif op == 0x08:
            chunk_start, _chunk_len, mlen = struct.unpack_from("<QQI", rec, 16)
            index = {cid: moff for cid, moff in struct.iter_unpack("<HQ", rec[36 : 36 + mlen])}
            o = 36 + mlen + 8
            (clen,) = struct.unpack_from("<I", rec, o)
            chunks.append((chunk_start, rec[o + 4 : o + 4 + clen].decode(), index))

    selected: dict[str, tuple[int, str, str]] = {}  # topic -> (channel, schema name, schema text)
    for topic in topics:
        cids = [cid for cid, (t, _, _) in channels.items() if t == topic]
        if len(cids) > 1:
            raise FastReadUnsupportedError(f"{topic}: {len(cids)} channels")
        if not cids:
            raise FastReadUnsupportedError(f"{topic}: not in the bag")
        cid = cids[0]
        _, sid, msg_encoding = channels[cid]
        sname, sencoding, stext = schemas.get(sid, ("", "", ""))
        if msg_encoding != "cdr" or sencoding != "ros2msg":
            raise FastReadUnsupportedError(f"{topic}: {msg_encoding} / {sencoding}")
        selected[topic] = (cid, sname, stext)
    wanted = {c for c, _, _ in selected.values()}
    buf, records_at = _chunk_records(
        mm, files[0], [(start, comp) for start, comp, index in chunks if wanted & index.keys()]
    )
    n = len(buf)

    out: dict[str, TopicColumns] = {}
    for topic, (cid, sname, stext) in selected.items():
        times, recs, order = [], [], []
        for chunk_start, _, index in chunks:
            if cid not in index:
                continue
            mi = int(index[cid])
            mhead = mm[mi : mi + 15]
            if mhead[0] != 0x07 or struct.unpack_from("<H", mhead, 9)[0] != cid:
                raise BagError(f"{files[0]}: no message index at offset {mi}")
            (nbytes,) = struct.unpack_from("<I", mhead, 11)
            pairs = np.frombuffer(mm[mi + 15 : mi + 15 + nbytes], dtype="<u8").reshape(-1, 2)
            times.append(pairs[:, 0].astype(np.int64))
            recs.append(pairs[:, 1].astype(np.int64) + records_at[chunk_start])
            order.append(np.full(len(pairs), chunk_start, dtype=np.int64))
        if times:
            t_all, r_all, c_all = np.concatenate(times), np.concatenate(recs), np.concatenate(order)
            # read_messages' order: by log time, then chunk, then place in the chunk
            perm = np.lexsort((r_all, c_all, t_all))  # c_all: the chunk's offset in the file
            t_all, r_all = t_all[perm], r_all[perm]
        else:
            t_all = r_all = np.zeros(0, dtype=np.int64)
        if len(r_all) and (r_all.max() + 31 > n):
            raise BagError(f"{files[0]}: message index points past the end of its chunk")
        rec_head = _gather(buf, r_all, np.dtype("u1"), 31)
        ok = rec_head[:, 0] == 0x05
        rec_len = np.ascontiguousarray(rec_head[:, 1:9]).view("<u8")[:, 0].astype(np.int64)
        chan = np.ascontiguousarray(rec_head[:, 9:11]).view("<u2")[:, 0]
        if not (np.all(ok) and np.all(chan == cid)):
            raise BagError(f"{files[0]}: {topic}: message index does not point at its messages")
        data_start = r_all + 31
        data_len = rec_len - 22
        if len(r_all) and (np.any(data_len < 4) or np.any(data_start + data_len > n)):
            raise BagError(f"{files[0]}: {topic}: truncated message")
        encap = _gather(buf, data_start, np.dtype("u1"), 2)
        if len(r_all) and not (np.all(encap[:, 0] == 0) and np.all(encap[:, 1] == 1)):
            raise FastReadUnsupportedError(f"{topic}: not little-endian plain CDR")
        walker = _Walker(_parse_schema(sname, stext), buf, data_start + 4, data_len - 4)
        walker.walk(sname, np.zeros(len(r_all), dtype=np.int64))
        out[topic] = TopicColumns(topic, buf, t_all, walker.locs)
    return out


def _decompressor(compression: str, where: Path) -> Any:
    """bytes, uncompressed size -> bytes, for an MCAP chunk compression (the two the format names)."""
    if compression == "zstd":
        import zstandard

        zstd = zstandard.ZstdDecompressor()
        return lambda data, size: zstd.decompress(data, max_output_size=size)
    if compression == "lz4":
        import lz4.frame

        return lambda data, _size: lz4.frame.decompress(data)
    raise FastReadUnsupportedError(f"{where}: {compression} chunks")


def _chunk_records(
    mm: mmap.mmap, where: Path, chunks: list[tuple[int, str]]
) -> tuple[NDArray[np.uint8], dict[int, int]]:
    """The buffer the message records of `chunks` (file offset, compression) are read from, and where
    each chunk's records start in it. Uncompressed chunks are read in place from the mapped file;
    if any chunk is compressed, the records of every chunk are put one after the other in memory
    (the file's chunks decompressed: a fraction of a second per 100 MB with zstd)."""
    layout: list[tuple[int, str, int, int, int]] = []  # chunk, compression, data offset, size, records' size
    for start, compression in chunks:
        if start + 41 > len(mm) or mm[start] != 0x06:
            raise BagError(f"{where}: no chunk at offset {start}")
        (uncompressed, _crc, name_len) = struct.unpack_from("<QII", mm, start + 25)
        data = start + 41 + name_len + 8
        (size,) = struct.unpack_from("<Q", mm, data - 8)
        if data + size > len(mm):
            raise BagError(f"{where}: chunk at offset {start} runs past the end of the file")
        layout.append((start, compression, data, size, uncompressed))
    if not any(c for _, c, _, _, _ in layout):
        return np.frombuffer(mm, dtype=np.uint8), {start: data for start, _, data, _, _ in layout}
    decompress = {c: _decompressor(c, where) for c in {c for _, c, _, _, _ in layout if c}}
    parts: list[bytes] = []
    records_at: dict[int, int] = {}
    pos = 0
    for start, compression, data, size, uncompressed in layout:
        raw = mm[data : data + size]
        if compression:
            try:
                raw = decompress[compression](raw, uncompressed)
            except Exception as e:  # a corrupt frame: zstandard and lz4 raise their own types
                raise BagError(f"{where}: chunk at offset {start} does not decompress ({e})") from e
        if len(raw) != uncompressed:
            raise BagError(f"{where}: chunk at offset {start} holds {len(raw)} bytes, not {uncompressed}")
        parts.append(raw)
        records_at[start] = pos
        pos += len(raw)
    return np.frombuffer(b"".join(parts), dtype=np.uint8), records_at
