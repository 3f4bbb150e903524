"""`sil run --foxglove PORT`: the real graph served live; a Foxglove WebSocket client connects, sees
every channel and receives the messages the recorder records, and the bag is the one the same run
records without the live view."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from membrane_sil.ros_env import die_with_parent, graph_environment
from membrane_sil.topics import RECORDED
from sil.bag import header_stamp_ns, make_typestore
from sil.live_view import check_port_free, url
from tests.foxglove_client import FoxgloveClient, free_port
from tests.integration.helpers import DEMO, ROOT, sil_command, sil_run

pytestmark = pytest.mark.ros

WATCHED = ["/clock", "/truth/state", "/acs/status", "/tf"]
SETS = ("duration_s=30", "plant_model=standin", "lockstep.max_speed=5")  # ~6 s of stepping: time to subscribe


def _bag_bytes(bag: Path) -> dict[str, list[tuple[int, bytes]]]:
    """Every message, re-serialised by rosbags: the values, with the CDR alignment padding zeroed
    (the ROS serializer leaves padding bytes as it finds them in its reused buffers)."""
    from rosbags.rosbag2 import Reader

    ts = make_typestore()
    out: dict[str, list[tuple[int, bytes]]] = {}
    with Reader(bag) as reader:
        for conn, t, raw in reader.messages():
            canonical = ts.serialize_cdr(ts.deserialize_cdr(raw, conn.msgtype), conn.msgtype)
            out.setdefault(conn.topic, []).append((t, bytes(canonical)))
    return out


def test_a_client_sees_every_channel_and_receives_the_graph_live(tmp_path: Path, ros_domain: int) -> None:
    port = free_port()
    out = tmp_path / "live"
    console = tmp_path / "console.txt"
    cmd = sil_command(
        "run", str(DEMO), "--out", str(out), "--domain-id", str(ros_domain), "--quiet", "--no-report",
        *[a for kv in SETS for a in ("--set", kv)], "--foxglove", str(port),
    )  # fmt: skip
    with open(console, "w") as f:
        p = subprocess.Popen(
            cmd, stdout=f, stderr=subprocess.STDOUT, env=graph_environment(ros_domain), cwd=ROOT,
            preexec_fn=die_with_parent,
        )  # fmt: skip
        try:
            with FoxgloveClient.connect(url(port), timeout_s=90) as client:
                assert client.wait_for(lambda: len(client.channels) == len(RECORDED), 30), client.channels
                assert client.server_info["name"] == "membrane_sil: maneuver_10deg"
                for topic in WATCHED:
                    ch = client.channels[topic]
                    assert (ch["encoding"], ch["schemaEncoding"]) == ("cdr", "ros2msg"), ch
                client.subscribe(WATCHED)
                got_all = client.wait_for(lambda: all(client.frames_of(t) for t in WATCHED), 90)
                assert got_all, {t: len(client.frames_of(t)) for t in WATCHED}
                client.wait_for(lambda: len(client.frames_of("/acs/status")) >= 20, 30)
        finally:
            rc = p.wait(timeout=180)
    output = console.read_text()
    assert rc == 0, output
    assert f"live view on ws://127.0.0.1:{port}" in output
    s = json.loads((out / "summary.json").read_text())
    assert s["exit_status"] == "completed" and s["lockstep_misses"] == 0
    assert s["live_view"]["errors"] == 0
    assert s["live_view"]["forwarded"] == sum(s["message_counts"].values())  # every recorded message
    check_port_free(port)  # the server stopped with the run

    ts = make_typestore()
    status = client.frames_of("/acs/status")
    for f in status:  # the recorder's bytes, stamped with their own header time (sim time)
        msg = ts.deserialize_cdr(f.payload, "membrane_sil_interfaces/msg/AcsStatus")
        assert (
            f.log_time_ns
            == header_stamp_ns(f.payload)
            == msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
        )
    for f in client.frames_of("/tf"):  # stamped by its (only) transform, not its sequence length
        (transform,) = ts.deserialize_cdr(f.payload, "tf2_msgs/msg/TFMessage").transforms
        assert f.log_time_ns == transform.header.stamp.sec * 10**9 + transform.header.stamp.nanosec
    steps = [ts.deserialize_cdr(f.payload, "membrane_sil_interfaces/msg/AcsStatus").step for f in status]
    assert steps == list(range(steps[0], steps[0] + len(steps)))  # in order, none lost
    clock = [f.log_time_ns for f in client.frames_of("/clock")]
    assert all(t % 100_000_000 == 0 for t in clock) and clock == sorted(clock)
    assert client.server_times and client.server_times[-1] <= 30 * 10**9  # the server's time is sim time

    # the same run without the live view records the same bag, message for message (sim_node's
    # diagnostics hold wall-clock figures)
    rc, output, plain = sil_run(tmp_path / "plain", ros_domain, *SETS)
    assert rc == 0, output
    live_bag, plain_bag = _bag_bytes(Path(s["bag"])), _bag_bytes(Path(plain["bag"]))
    assert set(live_bag) == set(plain_bag) == {t.name for t in RECORDED}
    # several writers: equal stamps in arrival order
    shared = {t.name for t in RECORDED if t.also_published_by}
    for topic in sorted(set(live_bag) - {"/sim/diagnostics", "/diagnostics"}):
        a, b = live_bag[topic], plain_bag[topic]
        assert (sorted(a) == sorted(b)) if topic in shared else (a == b), topic
    # sim_node's entries on /diagnostics hold its wall-clock figures, as /sim/diagnostics does
    assert _node_diagnostics(live_bag["/diagnostics"]) == _node_diagnostics(plain_bag["/diagnostics"])


def _node_diagnostics(rows: list[tuple[int, bytes]]) -> list[tuple[int, bytes]]:
    return sorted((t, raw) for t, raw in rows if b"sim_node" not in raw[:64])
