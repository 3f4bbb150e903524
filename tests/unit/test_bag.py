import numpy as np
import pytest
from rosbags.interfaces import Nodetype

from membrane_sil.topics import RECORDED
from sil.bag import (
    STAMP_OFFSET,
    BagError,
    BagWriter,
    bag_folder,
    clock_cdr,
    custom_data,
    header_stamp_ns,
    make_typestore,
    offered_qos,
    read_messages,
    topic_counts,
)


def truth(ts, step: int, particles: int = 2):
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    V3, Pt, Qn = (
        T["geometry_msgs/msg/Vector3"],
        T["geometry_msgs/msg/Point"],
        T["geometry_msgs/msg/Quaternion"],
    )
    v = V3(x=0.0, y=0.0, z=float(step))
    return T["membrane_sil_interfaces/msg/TruthState"](
        header=Header(stamp=Time(sec=step // 10, nanosec=(step % 10) * 100_000_000), frame_id="eci"),
        step=step,
        hub_attitude_eci=Qn(x=0.0, y=0.0, z=0.0, w=1.0),
        hub_angular_velocity_body=v,
        position_eci=Pt(x=7.0e6, y=0.0, z=0.0),
        velocity_eci=v,
        magnetic_field_eci=v,
        magnetic_field_body=v,
        spin_axis_eci=v,
        sun_direction_eci=v,
        in_eclipse=False,
        particle_count=particles,
        membrane_positions_body=np.arange(3 * particles, dtype=np.float64),
        mtq_dipole_applied=v,
        loop_currents_applied=np.zeros(4),
        rejected_commands=0,
        energy_j=1.5,
    )


def test_every_topic_type_is_known_and_stamped_first() -> None:
    ts = make_typestore()
    for topic in RECORDED:
        fields = ts.get_msgdef(topic.msgtype).fields
        first_type = fields[0][1]
        if topic.msgtype in STAMP_OFFSET:  # a sequence of stamped items: the first item's stamp
            assert first_type[0] == Nodetype.SEQUENCE, topic.name
            first_type = ts.get_msgdef(first_type[1][0][1]).fields[0][1]
        # the recorder stamps messages from the first field: a Header or a Time
        assert "Header" in str(first_type) or "Time" in str(first_type), topic.name


def test_a_tf_message_is_stamped_by_its_first_transform() -> None:
    ts = make_typestore()
    tf = ts.types["tf2_msgs/msg/TFMessage"]
    ts_ = ts.types["geometry_msgs/msg/TransformStamped"]
    header = ts.types["std_msgs/msg/Header"]
    stamp = ts.types["builtin_interfaces/msg/Time"]
    tr = ts.types["geometry_msgs/msg/Transform"]
    vec, quat = ts.types["geometry_msgs/msg/Vector3"], ts.types["geometry_msgs/msg/Quaternion"]
    item = ts_(
        header=header(stamp=stamp(sec=12, nanosec=500_000_000), frame_id="eci"),
        child_frame_id="body",
        transform=tr(translation=vec(x=0.0, y=0.0, z=0.0), rotation=quat(x=0.0, y=0.0, z=0.0, w=1.0)),
    )
    raw = ts.serialize_cdr(tf(transforms=[item]), "tf2_msgs/msg/TFMessage")
    assert header_stamp_ns(raw, STAMP_OFFSET["tf2_msgs/msg/TFMessage"]) == 12_500_000_000


def test_write_read_roundtrip(tmp_path) -> None:
    path = tmp_path / "bag"
    w = BagWriter(path)
    w.set_metadata("sil.scenario", "name: x\n")
    ts = w.typestore
    for k in range(25):
        raw = ts.serialize_cdr(truth(ts, k), "membrane_sil_interfaces/msg/TruthState")
        assert header_stamp_ns(raw) == k * 100_000_000
        w.write_raw("/truth/state", raw)
    w.close()
    assert topic_counts(path)["/truth/state"] == 25
    assert custom_data(path)["sil.scenario"] == "name: x\n"
    msgs = list(read_messages(path, ["/truth/state"]))
    assert [m.step for _, _, m in msgs] == list(range(25))
    assert [t for _, t, _ in msgs] == [k * 100_000_000 for k in range(25)]
    np.testing.assert_array_equal(msgs[-1][2].membrane_positions_body, np.arange(6.0))


def test_short_message_has_no_stamp() -> None:
    with pytest.raises(ValueError, match="too short"):
        header_stamp_ns(b"\x00\x01\x00\x00")


@pytest.mark.parametrize("t_ns", [0, 100_000_000, 3_300_000_000_000, 2**31 * 1_000_000_000 - 1])
def test_the_bags_clock_is_what_rclpy_serializes(t_ns: int) -> None:
    """The recorder writes /clock from the truth's stamps (topics.Topic.recorded_from): the same bytes
    as the Clock sim_node publishes to tools."""
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from membrane_sil import simtime

    msg = Clock()
    msg.clock.sec, msg.clock.nanosec = simtime.split_ns(t_ns)
    assert clock_cdr(t_ns) == serialize_message(msg)
    assert header_stamp_ns(clock_cdr(t_ns)) == t_ns


def test_offered_qos_profiles_are_recorded_as_rosbag2_does(tmp_path) -> None:
    """metadata.yaml (v9: a list of profiles per topic) and the MCAP channel metadata (the same list as
    a YAML string) both hold the profile the graph's publisher offers: rosnode.qos_for."""
    import yaml
    from mcap.reader import make_reader
    from rosbags.rosbag2 import Reader

    from membrane_sil.rosnode import qos_for

    path = tmp_path / "bag"
    BagWriter(path).close()
    meta = yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    in_meta = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in meta["topics_with_message_count"]}
    with open(path / "bag.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    in_mcap = {c.topic: yaml.safe_load(c.metadata["offered_qos_profiles"]) for c in summary.channels.values()}
    with Reader(path) as reader:
        in_rosbags = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    assert set(in_meta) == set(in_mcap) == set(in_rosbags) == {t.name for t in RECORDED}
    for topic in RECORDED:
        p = qos_for(topic)
        (q,) = in_meta[topic.name]["offered_qos_profiles"]
        assert in_mcap[topic.name] == [q]
        assert in_rosbags[topic.name] == [offered_qos(topic)]
        assert q["reliability"] == p.reliability.name.lower() == "reliable"
        assert q["durability"] == p.durability.name.lower()
        assert q["history"] == p.history.name.lower()
        assert q["depth"] == (0 if q["history"] == "keep_all" else p.depth)
        assert q["deadline"] == q["lifespan"] == {"sec": 0, "nsec": 0}  # the RMW default: infinite
    durability = {n: m["offered_qos_profiles"][0]["durability"] for n, m in in_meta.items()}
    latched = {n for n, d in durability.items() if d == "transient_local"}
    assert latched == {"/truth/membrane_reference", "/acs/mode_ack"}
    assert in_meta["/acs/mode_ack"]["offered_qos_profiles"][0]["depth"] == 100
    assert in_meta["/truth/state"]["offered_qos_profiles"][0]["history"] == "keep_all"
    assert meta["compression_mode"] == meta["compression_format"] == ""  # chunk compression is the storage's


def test_chunks_are_zstd_and_a_cut_bag_is_recovered(tmp_path) -> None:
    """The recorder's bag is chunk-compressed; a copy cut inside its data section (as a SIGKILLed
    recorder leaves it) is recovered up to its last complete chunk, compressed again."""
    from mcap.reader import make_reader

    from sil.bag_recovery import recover_bag

    run = tmp_path / "run"
    path = run / "bag"
    w = BagWriter(path)
    ts = w.typestore
    n = 2000  # 3.3 MiB of truth messages: three 1 MiB chunks and a last, short one
    for k in range(n):
        raw = ts.serialize_cdr(truth(ts, k, 60), "membrane_sil_interfaces/msg/TruthState")
        w.write_raw("/truth/state", raw)
    w.close()
    mcap = path / "bag.mcap"
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    chunks = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
    assert len(chunks) == 4 and {c.compression for c in chunks} == {"zstd"}
    assert sum(c.compressed_size for c in chunks) < 0.5 * sum(c.uncompressed_size for c in chunks)
    # cut in the middle of the third chunk: the first two survive
    cut = chunks[2].chunk_start_offset + chunks[2].chunk_length // 2
    mcap.write_bytes(mcap.read_bytes()[:cut])
    (path / "metadata.yaml").unlink()
    rec = recover_bag(path)
    assert rec.chunks == 2
    steps = [m.step for _, _, m in read_messages(path, ["/truth/state"])]
    assert steps == list(range(len(steps))) and 0 < len(steps) < n
    assert rec.counts == {"/truth/state": len(steps)} and rec.bytes_lost == cut - chunks[2].chunk_start_offset
    with open(path / "bag.mcap", "rb") as f:
        again = make_reader(f).get_summary()
    assert again is not None and {c.compression for c in again.chunk_indexes} == {"zstd"}


def test_bag_folder_takes_a_bag_a_run_or_a_cut_bag(tmp_path) -> None:
    run = tmp_path / "run"
    BagWriter(run / "bag").close()
    assert bag_folder(run) == run / "bag" and bag_folder(run / "bag") == run / "bag"
    cut = tmp_path / "cut"
    (cut / "bag").mkdir(parents=True)
    (cut / "bag" / "bag.mcap").write_bytes(b"\x89MCAP0\r\n")  # a recording killed early: recovered later
    assert bag_folder(cut) == cut / "bag"
    (tmp_path / "empty" / "bag").mkdir(parents=True)
    (tmp_path / "other").mkdir()
    for path, fragment in [
        (tmp_path / "missing", "bag not found"),
        (run / "bag" / "metadata.yaml", "is a file"),
        (tmp_path / "empty", "run folder whose bag/ holds no bag"),
        (tmp_path / "other", "neither a bag folder"),
    ]:
        with pytest.raises(BagError, match=fragment):
            bag_folder(path)
