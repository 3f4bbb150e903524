"""The columnar bag reader (sil.bag.read_columns) and analysis.load_run on it, against the full
deserialisation (read_messages / analysis.load_run_deserialising): the same values bit for bit."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sil import analysis as A
from sil.bag import BagError, BagWriter, FastReadUnsupportedError, read_columns, read_messages

N = 700  # truth messages: > 1 MiB of bag, so several MCAP chunks


def _header(T: Any, k: int, frame: str) -> Any:
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    return Header(stamp=Time(sec=k // 10, nanosec=(k % 10) * 100_000_007), frame_id=frame)


def _v3(T: Any, rng: np.random.Generator, kind: str = "Vector3") -> Any:
    x, y, z = rng.normal(size=3)
    return T[f"geometry_msgs/msg/{kind}"](x=x, y=y, z=z)


def _q(T: Any, rng: np.random.Generator) -> Any:
    x, y, z, w = rng.normal(size=4)
    return T["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)


def write_bag(path: Path, compress: bool = True) -> None:
    rng = np.random.default_rng(7)
    w = BagWriter(path, compress=compress)
    ts = w.typestore
    T = ts.types

    def put(topic: str, msg: Any, msgtype: str) -> None:
        w.write_raw(topic, ts.serialize_cdr(msg, msgtype))

    particles = 121
    corners = np.array([0, 10, 110, 120], dtype=np.uint32)
    ref = T["membrane_sil_interfaces/msg/MembraneReference"](
        header=_header(T, 0, "body"),
        membrane_size_m=15.0,
        cells_per_side=10,
        particle_count=particles,
        reference_positions_body=rng.normal(size=3 * particles),
        corner_indices=corners,
        edge_indices=np.arange(40, dtype=np.uint32),
    )
    put("/truth/membrane_reference", ref, "membrane_sil_interfaces/msg/MembraneReference")
    fdir = 0
    for k in range(N):
        # variable-length fields before the ones read: frame ids, membrane sizes, strings
        frame = ["eci", "", "e", "eci-long-frame"][k % 4]
        n_particles = particles + (k % 3)
        truth = T["membrane_sil_interfaces/msg/TruthState"](
            header=_header(T, k, frame),
            step=k,
            hub_attitude_eci=_q(T, rng),
            hub_angular_velocity_body=_v3(T, rng),
            position_eci=_v3(T, rng, "Point"),
            velocity_eci=_v3(T, rng),
            magnetic_field_eci=_v3(T, rng),
            magnetic_field_body=_v3(T, rng),
            spin_axis_eci=_v3(T, rng),
            sun_direction_eci=_v3(T, rng),
            in_eclipse=bool(k % 2),
            particle_count=n_particles,
            membrane_positions_body=rng.normal(size=3 * n_particles),
            mtq_dipole_applied=_v3(T, rng),
            loop_currents_applied=rng.normal(size=4),
            rejected_commands=k,
            energy_j=float(rng.normal()),
        )
        put("/truth/state", truth, "membrane_sil_interfaces/msg/TruthState")
        if k % 50 == 17:
            fdir += 1
        status = T["membrane_sil_interfaces/msg/AcsStatus"](
            header=_header(T, k, frame),
            step=k,
            mode=k % 3,
            mode_reason="x" * (k % 7),
            mode_changes=k // 100,
            estimator_valid=bool(k % 5),
            pointing_error_estimated_deg=float(rng.normal()),
            target_spin_axis_eci=_v3(T, rng),
            mtq_dipole_commanded=_v3(T, rng),
            loop_currents_commanded=rng.normal(size=k % 5),
            saturation_time_s=0.1 * k,
            fdir_events=fdir,
            last_fdir_event=f"FDIR: event {fdir} é" if fdir else "",
            rejected_commands=0,
            estimator_reacquisitions=k % 2,
            last_estimator_event="y" * (k % 5),
            fdir_warnings=k // 30,
            last_fdir_warning="w" * (k % 3),
            active_faults=",".join(["estimator", "gps"][: k % 3]),
        )
        put("/acs/status", status, "membrane_sil_interfaces/msg/AcsStatus")
        if k % 2:  # estimates at every other step
            est = T["membrane_sil_interfaces/msg/AttitudeEstimate"](
                header=_header(T, k, frame),
                orientation=_q(T, rng),
                angular_velocity=_v3(T, rng),
                gyro_bias=_v3(T, rng),
                covariance=rng.normal(size=36),
                valid=bool(k % 3),
                nis=float(rng.normal()),
            )
            put("/acs/attitude_estimate", est, "membrane_sil_interfaces/msg/AttitudeEstimate")
    w.close()


@pytest.fixture(scope="module", params=["zstd", "plain"])
def bag(tmp_path_factory: pytest.TempPathFactory, request: pytest.FixtureRequest) -> Path:
    """The bag as `sil run` writes it (zstd chunks) and as older runs did (uncompressed chunks)."""
    path = tmp_path_factory.mktemp("columns") / "bag"
    write_bag(path, compress=request.param == "zstd")
    from mcap.reader import make_reader

    with open(path / "bag.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and len(summary.chunk_indexes) > 1
    assert {c.compression for c in summary.chunk_indexes} == {"zstd" if request.param == "zstd" else ""}
    return path


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray):
        return bool(a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes())
    return bool(type(a) is type(b) and a == b)


def test_load_run_equals_full_deserialisation(bag: Path) -> None:
    fast = A._load_columns(bag)
    slow = A.load_run_deserialising(bag)
    for f in dataclasses.fields(A.RunData):
        assert _same(getattr(fast, f.name), getattr(slow, f.name)), f.name
    assert len(fast.fdir_t) == N // 50 + (N % 50 > 17)
    for lim in [(0.1, 1000.0, 5.0), (1.0, 1.0, 1.0)]:
        assert repr(A.metrics(fast, *lim)) == repr(A.metrics(slow, *lim))


def test_columns_equal_messages_field_by_field(bag: Path) -> None:
    topics = ["/truth/state", "/acs/status", "/acs/attitude_estimate", "/truth/membrane_reference"]
    cols = read_columns(bag, topics)
    for topic in topics:
        msgs = list(read_messages(bag, [topic]))
        c = cols[topic]
        assert c.stamps_ns.tolist() == [t for _, t, _ in msgs]
        for path, (dtype, _, count) in c._locs.items():

            def value(m: Any, path: str = path) -> Any:
                for name in path.split("."):
                    m = getattr(m, name)
                return m

            if dtype == "string":
                assert c.strings(path) == [value(m) for _, _, m in msgs], (topic, path)
            elif count is None:
                got = c.scalar(path)
                want = np.array([value(m) for _, _, m in msgs]).astype(got.dtype)
                assert got.tobytes() == want.tobytes(), (topic, path)
            else:
                for r, (_, _, m) in enumerate(msgs):
                    want = np.asarray(value(m))
                    got = c.row(path, r)
                    assert got.dtype == want.dtype and got.tobytes() == want.tobytes(), (topic, path, r)


def test_take_and_errors(bag: Path) -> None:
    c = read_columns(bag, ["/truth/state"])["/truth/state"]
    msgs = [m for _, _, m in read_messages(bag, ["/truth/state"])]
    idx = np.array([0, 5, 362])
    got = c.take("membrane_positions_body", idx)
    np.testing.assert_array_equal(got, np.array([m.membrane_positions_body[idx] for m in msgs]))
    with pytest.raises(IndexError):
        c.take("membrane_positions_body", np.array([3 * 122 + 2]))  # only in the longer messages
    with pytest.raises(ValueError, match="different lengths"):
        c.array("membrane_positions_body")
    with pytest.raises(KeyError):
        c.scalar("no_such_field")
    with pytest.raises(FastReadUnsupportedError):
        read_columns(bag, ["/no/such/topic"])


def test_load_run_falls_back_to_deserialising(bag: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def unsupported(*_: Any) -> Any:
        raise FastReadUnsupportedError("test")

    monkeypatch.setattr(A, "read_columns", unsupported)
    monkeypatch.setattr(A, "_last_load", [])
    calls = []
    full = A.load_run_deserialising
    monkeypatch.setattr(A, "load_run_deserialising", lambda b: calls.append(b) or full(b))
    data = A.load_run(bag)
    assert calls == [bag] and len(data.truth_t) == N


def test_load_run_reads_a_bag_once_until_it_changes(bag: Path, tmp_path: Path) -> None:
    a = A.load_run(bag)
    b = A.load_run(bag)
    assert a is not b and a.truth_t is b.truth_t  # the second from the cache (a shallow copy)
    other = tmp_path / "bag"
    write_bag(other)
    c = A.load_run(other)
    assert c.truth_t is not a.truth_t
    np.testing.assert_array_equal(c.truth_t, a.truth_t)


def test_a_corrupt_compressed_chunk_is_a_bag_error(tmp_path: Path) -> None:
    from mcap.reader import make_reader

    path = tmp_path / "bag"
    write_bag(path)
    mcap = path / "bag.mcap"
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunk = summary.chunk_indexes[1]
    data = bytearray(mcap.read_bytes())
    assert chunk.compression == "zstd"
    # the zstd frame's magic number, at the start of the compressed records (a corrupt byte inside
    # them may not be detected: random floats are stored as raw, unchecked literal blocks)
    frame = data.index(b"\x28\xb5\x2f\xfd", chunk.chunk_start_offset)
    assert frame < chunk.chunk_start_offset + chunk.chunk_length
    data[frame : frame + 4] = bytes(4)
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagError, match="chunk at offset"):
        read_columns(path, ["/truth/state"])
