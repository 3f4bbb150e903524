"""The live view's server and port checks, without ROS: a real Foxglove WebSocket server on
127.0.0.1 and a protocol client (tests/foxglove_client.py)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from membrane_sil.topics import RECORDED
from sil.bag import make_typestore
from sil.cli import main
from sil.live_view import LiveView, LiveViewError, check_port_free, parse_port
from tests.foxglove_client import FoxgloveClient, free_port

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = str(ROOT / "scenarios" / "maneuver_10deg.yaml")


@pytest.fixture(scope="module")
def typestore() -> Any:
    return make_typestore()


@pytest.fixture
def listener() -> Iterator[int]:
    """A port on 127.0.0.1 held by another listener."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        yield int(s.getsockname()[1])


def _clock(ts: Any, sec: int, nanosec: int) -> bytes:
    t = ts.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)
    return bytes(ts.serialize_cdr(ts.types["rosgraph_msgs/msg/Clock"](clock=t), "rosgraph_msgs/msg/Clock"))


def _reference(ts: Any) -> bytes:
    T = ts.types
    header = T["std_msgs/msg/Header"](
        stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id="body"
    )
    msgtype = "membrane_sil_interfaces/msg/MembraneReference"
    msg = T[msgtype](
        header=header,
        membrane_size_m=15.0,
        cells_per_side=10,
        particle_count=2,
        reference_positions_body=np.arange(6, dtype=np.float64),
        corner_indices=np.array([0, 1], dtype=np.uint32),
        edge_indices=np.array([0, 1], dtype=np.uint32),
    )
    return bytes(ts.serialize_cdr(msg, msgtype))


def test_parse_port_takes_1_to_65535_and_names_a_bad_value() -> None:
    assert parse_port("8765") == 8765 and parse_port("1") == 1 and parse_port("65535") == 65535
    with pytest.raises(LiveViewError, match=r"port 'abc' is not a number"):
        parse_port("abc")
    with pytest.raises(LiveViewError, match=r"port '87.5' is not a number"):
        parse_port("87.5")
    for bad in ("0", "65536", "-1"):
        with pytest.raises(LiveViewError, match=rf"port {int(bad)} is out of range"):
            parse_port(bad)


def test_check_port_free_names_a_port_in_use(listener: int) -> None:
    with pytest.raises(LiveViewError, match=rf"port {listener} on 127.0.0.1 is already in use"):
        check_port_free(listener)
    check_port_free(free_port())  # no error


def test_sil_run_refuses_a_non_numeric_port_before_anything_starts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "never"
    with pytest.raises(SystemExit) as e:
        main(["run", SCENARIO, "--out", str(out), "--foxglove", "http"])
    assert e.value.code == 2
    assert "argument --foxglove: port 'http' is not a number" in capsys.readouterr().err
    assert not out.exists()


def test_sil_run_refuses_a_port_in_use_before_anything_starts(
    tmp_path: Path, listener: int, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "never"
    assert main(["run", SCENARIO, "--out", str(out), "--foxglove", str(listener)]) == 2
    assert f"sil run: --foxglove: port {listener} on 127.0.0.1 is already in use" in capsys.readouterr().err
    assert not out.exists()


def test_the_server_refuses_a_port_in_use(typestore: Any, listener: int) -> None:
    with pytest.raises(LiveViewError, match=rf"port {listener} on 127.0.0.1: cannot start"):
        LiveView(listener, typestore)


def test_every_topic_is_a_cdr_channel_with_its_ros2msg_schema_and_bytes_pass_unchanged(
    typestore: Any,
) -> None:
    port = free_port()
    live = LiveView(port, typestore, name="test")
    try:
        with FoxgloveClient.connect(live.url) as client:
            assert client.wait_for(lambda: len(client.channels) == len(RECORDED), 10), client.channels
            assert client.server_info["name"] == "test" and "time" in client.server_info["capabilities"]
            for t in RECORDED:
                ch = client.channels[t.name]
                assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"]) == (
                    "cdr",
                    "ros2msg",
                    t.msgtype,
                )
                assert (
                    ch["schema"] == typestore.generate_msgdef(t.msgtype, ros_version=2)[0]
                )  # the bag's text
            client.subscribe(["/clock"])
            raw = _clock(typestore, 12, 345)
            assert client.wait_for(lambda: live.forward("/clock", raw) or bool(client.frames), 10)
            frame = client.frames[0]
            assert (frame.topic, frame.log_time_ns, frame.payload) == ("/clock", 12_000_000_345, raw)
            assert client.wait_for(lambda: 12_000_000_345 in client.server_times, 5)  # server time: sim time
        assert live.errors == 0 and live.forwarded >= 1
    finally:
        live.close()


def test_a_late_subscriber_gets_the_latched_reference(typestore: Any) -> None:
    live = LiveView(free_port(), typestore)
    try:
        raw = _reference(typestore)
        live.forward("/truth/membrane_reference", raw)  # published once, before any client
        with FoxgloveClient.connect(live.url) as client:
            assert client.wait_for(lambda: "/truth/membrane_reference" in client.channels, 10)
            client.subscribe(["/truth/membrane_reference"])
            assert client.wait_for(lambda: bool(client.frames), 10)
            assert client.frames[0].payload == raw
    finally:
        live.close()


def test_a_bad_message_is_counted_not_raised(typestore: Any) -> None:
    live = LiveView(free_port(), typestore)
    try:
        live.forward("/clock", b"\x00\x01")  # too short for a stamp
        live.forward("/no/such/topic", _clock(typestore, 1, 0))
        assert live.errors == 2 and live.forwarded == 0
        assert "/no/such/topic" in live.last_error
    finally:
        live.close()


def test_sil_and_the_recorder_do_not_import_foxglove_without_the_flag() -> None:
    code = (
        "import sys; import sil.cli, sil.runner, sil.recorder; sil.cli.build_parser(); "
        "sys.exit(any(m == 'foxglove' or m.startswith('foxglove.') for m in sys.modules))"
    )
    assert subprocess.run([sys.executable, "-c", code], cwd=ROOT).returncode == 0


def test_a_port_taken_after_the_check_still_stops_the_run_before_any_node(
    tmp_path: Path, listener: int, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import sil.live_view

    monkeypatch.setattr(sil.live_view, "check_port_free", lambda port: None)  # as if taken just after it
    out = tmp_path / "run"
    cores, handler = os.sched_getaffinity(0), signal.getsignal(signal.SIGINT)
    assert main(["run", SCENARIO, "--out", str(out), "--foxglove", str(listener), "--quiet"]) == 2
    assert f"port {listener} on 127.0.0.1: cannot start the Foxglove server" in capsys.readouterr().err
    assert not (out / "bag").exists() and not any((out / "logs").iterdir())  # no bag, no node started
    # the caller's process as it was (the run had moved it off the chain's core and taken the signals)
    assert os.sched_getaffinity(0) == cores and signal.getsignal(signal.SIGINT) is handler


@pytest.mark.parametrize("failing", ["sil.bag.BagWriter", "sil.recorder.Recorder"])
def test_a_bag_or_recorder_that_cannot_start_closes_the_live_view(
    tmp_path: Path, failing: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import importlib

    module, name = failing.rsplit(".", 1)

    def refuse(*_args: Any, **_kwargs: Any) -> None:
        raise OSError(f"{name}: no space left on device")

    monkeypatch.setattr(importlib.import_module(module), name, refuse)
    port = free_port()
    assert main(["run", SCENARIO, "--out", str(tmp_path / "run"), "--foxglove", str(port), "--quiet"]) == 1
    assert f"sil run: the run failed: {name}: no space left on device" in capsys.readouterr().err
    # the server was stopped: its port is free again (the SDK's listener closes on its own thread)
    for _ in range(50):
        try:
            check_port_free(port)
            break
        except LiveViewError:
            time.sleep(0.1)
    else:
        check_port_free(port)
    assert not any((tmp_path / "run" / "logs").iterdir())  # no node started
