"""Record -> replay round trips, replay timing and QoS, the open-loop ACS replay across a mode change,
the recorded bag read with a second library (mcap, decoding from the embedded schemas), and bad bags."""

from __future__ import annotations

import re
import shutil
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from membrane_sil.ros_env import graph_environment
from sil.bag import BagWriter, topic_counts
from tests.integration.helpers import ROOT, messages, sil_command, sil_run, truth_tuple

pytestmark = [pytest.mark.ros, pytest.mark.xdist_group("replay_recorded")]  # the recorded run, once


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from tests.conftest import reserved_domain

    out = tmp_path_factory.mktemp("rec") / "run"
    with reserved_domain() as did:
        rc, output, s = sil_run(out, int(did), "duration_s=12")
    assert rc == 0, output
    return Path(s["bag"])


@pytest.fixture(scope="module")
def maneuver(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run folder of the maneuver scenario past its MANEUVER command (t = 70 s, step 700): the
    flight software crosses a mode change and starts re-pointing (PID, modal model) in it."""
    from tests.conftest import reserved_domain

    out = tmp_path_factory.mktemp("maneuver") / "run"
    with reserved_domain() as did:
        # the stand-in plant: the flight software is the same, and the re-run's numerics differ from
        # the nodes' in MANEUVER whatever the plant (a 90 s stand-in run: DIFFER from step 700)
        rc, output, s = sil_run(out, int(did), "duration_s=75", "plant_model=standin")
    assert rc == 0, output
    assert s["final_mode"] == "MANEUVER" and s["mode_changes"] == 1, s
    return out


def _replay(bag: Path, domain: int, *args: str) -> subprocess.CompletedProcess[str]:
    cmd = sil_command("replay", str(bag), "--domain-id", str(domain), *args)
    return subprocess.run(
        cmd, capture_output=True, text=True, timeout=120, env=graph_environment(domain), cwd=ROOT
    )


@pytest.mark.parametrize("rate", [1.0, 10.0])
def test_replay_round_trip_and_timing(recorded: Path, tmp_path: Path, ros_domain: int, rate: float) -> None:
    from sil.recorder import Recorder

    copy = tmp_path / "copy"
    probe = Recorder(BagWriter(copy), ros_domain)  # the project's recorder, listening to the replay
    try:
        time.sleep(1.0)
        t0 = time.monotonic()
        p = _replay(recorded, ros_domain, "--rate", str(rate), "--wait-subscribers", "20", "--delay", "1.0")
        wall = time.monotonic() - t0
    finally:
        probe.close()
    assert p.returncode == 0, p.stderr
    span = 12.0
    # replay paces to the bag's stamps: 12 s of sim time in 12 s (1x) or 1.2 s (10x), no message
    # sent more than 0.5 s after its due time, as it reports (start-up, subscriber matching and the
    # final acknowledgements apart: those vary with the machine's load)
    paced = re.search(r"s of bag in ([0-9.]+) s \(rate [0-9.]+\), max lag ([0-9.]+) ms", p.stdout)
    assert paced is not None, p.stdout
    assert float(paced.group(1)) >= span / rate and float(paced.group(2)) <= 500.0
    assert span / rate <= wall <= span / rate + 60.0
    original, replayed = topic_counts(recorded), topic_counts(copy)
    assert replayed == original
    a = [truth_tuple(m) for _, m in messages(recorded, "/truth/state")]
    b = [truth_tuple(m) for _, m in messages(copy, "/truth/state")]
    assert a == b


def test_acs_replay_identity_and_diff(maneuver: Path, tmp_path: Path) -> None:
    """Unchanged code re-run on the run (given as its run folder, as a new user would) is identical
    through the MANEUVER start, where the re-pointing law's matrix products begin: the re-run computes
    with the nodes' one BLAS thread, whatever the calling process has (here pytest's environment)."""
    same = subprocess.run(
        sil_command("replay", str(maneuver), "--acs"), capture_output=True, text=True, cwd=ROOT
    )
    assert same.returncode == 0, same.stdout + same.stderr
    assert "751 steps, outputs identical" in same.stdout
    report = tmp_path / "diff.json"
    changed = subprocess.run(
        sil_command(
            "replay",
            str(maneuver / "bag"),
            "--acs",
            "--set",
            "acs.control.safe.nutation_gain_per_s=0.5",
            "--json",
            str(report),
        ),
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert changed.returncode == 1
    import json

    diff = json.loads(report.read_text())
    assert not diff["identical"]
    cmd = next(
        d for d in diff["differences"] if d["topic"] == "/acs/actuator_cmd" and d["field"] == "mtq_dipole"
    )
    assert cmd["first_step"] <= 5  # the SAFE law acts from the first magnetometer samples on
    assert cmd["max_abs"] > 0
    pointing = subprocess.run(
        sil_command("replay", str(maneuver), "--acs", "--set", "acs.control.maneuver.gain_scale=0.5"),
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert pointing.returncode == 1 and "DIFFER" in pointing.stdout, pointing.stdout + pointing.stderr
    first = [line.split() for line in pointing.stdout.splitlines() if "mtq_dipole" in line]
    assert first and int(first[0][2]) == 700  # a MANEUVER gain changes nothing before the MANEUVER


def test_acs_replay_on_a_recovered_cut_bag(maneuver: Path, tmp_path: Path) -> None:
    """The run's bag cut inside its third chunk, as a killed recorder leaves it: replay recovers the
    first two chunks (zstd) and the re-run on them is identical; a cut inside a step (its sensors
    kept, some of its outputs lost) leaves that step out of the comparison and says so."""
    from mcap.reader import make_reader

    run = tmp_path / "cut"
    shutil.copytree(maneuver, run, ignore=shutil.ignore_patterns("report", "summary.json"))
    mcap = run / "bag" / "bag.mcap"
    with open(mcap, "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    third = sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset)[2]
    mcap.write_bytes(mcap.read_bytes()[: third.chunk_start_offset + third.chunk_length // 2])
    (run / "bag" / "metadata.yaml").unlink()
    p = subprocess.run(sil_command("replay", str(run), "--acs"), capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0 and "outputs identical" in p.stdout, p.stdout + p.stderr
    assert "recovered a cut bag" in p.stderr and "in 2 complete chunks" in p.stderr, p.stderr


def test_the_bag_decodes_with_the_mcap_library(maneuver: Path) -> None:
    """Every channel of the recorded bag decodes from its embedded schema with mcap + mcap-ros2-support
    (no ROS, no rosbags), and agrees with rosbags' reading; chunks are zstd; latched topics carry
    transient-local offered QoS in the channel metadata."""
    import yaml
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    from membrane_sil.topics import RECORDED

    bag = maneuver / "bag"
    decoded: dict[str, list[tuple[int, object]]] = {}
    with open(bag / "bag.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert summary is not None
        assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
        durability = {
            c.topic: yaml.safe_load(c.metadata["offered_qos_profiles"])[0]["durability"]
            for c in summary.channels.values()
        }
        for _, channel, message, msg in reader.iter_decoded_messages():
            decoded.setdefault(channel.topic, []).append((message.log_time, msg))
    assert set(decoded) == {t.name for t in RECORDED} == set(topic_counts(bag))  # every topic has messages
    assert {t for t, d in durability.items() if d == "transient_local"} == {
        "/truth/membrane_reference",
        "/acs/mode_ack",
    }
    for topic, n in topic_counts(bag).items():
        assert len(decoded[topic]) == n, topic
    truth = messages(bag, "/truth/state")
    assert [t for t, _ in truth] == [t for t, _ in decoded["/truth/state"]]
    for (_, a), (_, b) in zip(truth[::150], decoded["/truth/state"][::150], strict=False):
        assert truth_tuple(a) == truth_tuple(b)  # bit for bit
    status = messages(bag, "/acs/status")
    assert [m.mode for _, m in status] == [m.mode for _, m in decoded["/acs/status"]]
    assert [m.mode_reason for _, m in status] == [m.mode_reason for _, m in decoded["/acs/status"]]
    (_, ref_a), (_, ref_b) = (
        messages(bag, "/truth/membrane_reference")[0],
        decoded["/truth/membrane_reference"][0],
    )
    assert list(ref_a.corner_indices) == list(ref_b.corner_indices)
    cmd_a, cmd_b = messages(bag, "/ground/mode_cmd")[0][1], decoded["/ground/mode_cmd"][0][1]
    assert (cmd_a.mode, cmd_a.target_frame) == (cmd_b.mode, cmd_b.target_frame)
    assert (cmd_a.target_direction.z, cmd_b.target_direction.z) == (1.0, 1.0)
    size = (bag / "bag.mcap").stat().st_size  # the truth's float64 membrane array compresses least
    assert size < 0.7 * sum(c.uncompressed_size for c in summary.chunk_indexes)


def test_bad_bags_and_arguments(recorded: Path, tmp_path: Path, ros_domain: int) -> None:
    truncated = tmp_path / "truncated"
    shutil.copytree(recorded, truncated)
    mcap = next(truncated.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "metadata.yaml").write_text("not: a bag\n")
    empty_run = tmp_path / "empty_run"
    (empty_run / "bag").mkdir(parents=True)
    (tmp_path / "nothing").mkdir()
    cases = [
        ([str(tmp_path / "nothing")], "neither a bag folder (metadata.yaml, .mcap file) nor a run folder"),
        ([str(empty_run)], "run folder whose bag/ holds no bag"),
        ([str(recorded / "metadata.yaml")], "is a file; give its bag folder"),
        ([str(tmp_path / "nothing"), "--acs"], "neither a bag folder"),
        ([str(truncated)], "truncated"),
        ([str(truncated), "--acs"], "unreadable"),
        ([str(foreign)], "not a readable rosbag2 bag"),
        ([str(tmp_path / "missing")], "not found"),
        ([str(recorded), "--rate", "0"], "--rate must be"),
        ([str(recorded), "--rate", "nan"], "--rate must be"),
        ([str(recorded), "--topics", "/nope"], "not in the bag: /nope"),
        ([str(recorded), "--acs", "--set", "acs.control.safe.kpp=1"], "unknown key 'acs.control.safe.kpp'"),
        ([str(recorded), "--acs", "--set", "sensors.gyro.rate_hz=1"], "only acs.* keys"),
    ]
    for args, fragment in cases:
        p = subprocess.run(
            sil_command("replay", *args, "--domain-id", str(ros_domain)),
            capture_output=True,
            text=True,
            cwd=ROOT,
            env=graph_environment(ros_domain),
            timeout=60,
        )
        assert p.returncode == 2, (args, p.stdout, p.stderr)
        assert fragment in p.stderr, (args, p.stderr)
    assert topic_counts(recorded)["/truth/state"] == 121  # the original is untouched


def _latched_bag(path: Path) -> Path:
    """A bag of three topics at t = 0 and 4 s: the table's latched /truth/membrane_reference with no
    QoS recorded (a bag of older code), a foreign topic recorded as transient local, and a volatile
    marker."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
    from rosbags.rosbag2 import StoragePlugin, Writer

    from sil.bag import make_typestore

    ts = make_typestore()
    T = ts.types

    def qos(durability: QosDurability) -> Qos:
        zero = QosTime(0, 0)
        return Qos(
            QosHistory.KEEP_LAST,
            1,
            QosReliability.RELIABLE,
            durability,
            zero,
            zero,
            QosLiveliness.AUTOMATIC,
            zero,
            False,
        )

    w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    ref = w.add_connection(
        "/truth/membrane_reference", "membrane_sil_interfaces/msg/MembraneReference", typestore=ts
    )
    latched = w.add_connection(
        "/ext/latched",
        "std_msgs/msg/String",
        typestore=ts,
        offered_qos_profiles=[qos(QosDurability.TRANSIENT_LOCAL)],
    )
    marker = w.add_connection(
        "/ext/marker", "std_msgs/msg/String", typestore=ts, offered_qos_profiles=[qos(QosDurability.VOLATILE)]
    )
    Header, Time = T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
    reference = T["membrane_sil_interfaces/msg/MembraneReference"](
        header=Header(stamp=Time(sec=0, nanosec=0), frame_id="body"),
        membrane_size_m=15.0,
        cells_per_side=1,
        particle_count=1,
        reference_positions_body=np.zeros(3),
        corner_indices=np.array([0, 0, 0, 0], dtype=np.uint32),
        edge_indices=np.zeros(0, dtype=np.uint32),
    )

    def text(value: str) -> bytes:
        return bytes(ts.serialize_cdr(T["std_msgs/msg/String"](data=value), "std_msgs/msg/String"))

    w.write(ref, 0, bytes(ts.serialize_cdr(reference, "membrane_sil_interfaces/msg/MembraneReference")))
    w.write(latched, 0, text("latched"))
    w.write(marker, 0, text("start"))
    w.write(marker, 4_000_000_000, text("end"))
    w.close()
    return path


def test_replay_republishes_latched_topics_for_late_subscribers(tmp_path: Path, ros_domain: int) -> None:
    """A subscriber that joins after a latched topic's message went out still gets it: the replay
    publishes with the QoS recorded in the bag (a foreign transient-local topic) or, for a bag without
    recorded QoS, the topics table's (/truth/membrane_reference)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from membrane_sil import rosnode

    bag = _latched_bag(tmp_path / "latched")
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_domain, signal_handler_options=rosnode.SignalHandlerOptions.NO)
    node = rclpy.create_node("late_subscriber", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    got: dict[str, list[object]] = {}

    def listen(topic: str, durability: DurabilityPolicy) -> None:
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=durability)
        cls = rosnode.msg_class(
            "membrane_sil_interfaces/msg/MembraneReference"
            if topic.startswith("/truth")
            else "std_msgs/msg/String"
        )
        node.create_subscription(cls, topic, lambda m: got.setdefault(topic, []).append(m), qos)

    def spin_until(done: Any, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        while not done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)

    try:
        listen("/ext/marker", DurabilityPolicy.VOLATILE)  # tells when the t = 0 messages have gone out
        p = subprocess.Popen(
            sil_command("replay", str(bag), "--domain-id", str(ros_domain), "--delay", "3.0"),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=graph_environment(ros_domain),
            cwd=ROOT,
        )
        try:
            spin_until(lambda: "/ext/marker" in got, 60.0)
            assert [m.data for m in got.get("/ext/marker", [])] == ["start"]  # type: ignore[attr-defined]
            listen("/ext/latched", DurabilityPolicy.TRANSIENT_LOCAL)
            listen("/truth/membrane_reference", DurabilityPolicy.TRANSIENT_LOCAL)
            spin_until(lambda: len(got) == 3 and len(got["/ext/marker"]) == 2, 30.0)
            out, err = p.communicate(timeout=30)
        finally:
            if p.poll() is None:
                p.kill()
                p.communicate()
        assert p.returncode == 0, out + err
        assert [m.data for m in got["/ext/latched"]] == ["latched"]  # type: ignore[attr-defined]
        assert [m.membrane_size_m for m in got["/truth/membrane_reference"]] == [15.0]  # type: ignore[attr-defined]
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
