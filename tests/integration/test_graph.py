"""The real four-node graph, started by `sil run`, asserted on what crossed the topics."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import pytest

from membrane_sil.ros_env import die_with_parent, graph_environment
from membrane_sil.topics import RECORDED
from sil.bag import topic_counts
from sil.campaign import code_sha256
from tests.integration.helpers import (
    DEMO,
    ROOT,
    child_pids_with,
    environ_of,
    messages,
    sil_command,
    sil_run,
    truth_tuple,
)

pytestmark = pytest.mark.ros


def test_lockstep_run_keeps_every_step(tmp_path: Path, ros_domain: int) -> None:
    # the fast stand-in plant: this tests the graph's mechanics; 80 s covers the t = 70 s command
    rc, output, s = sil_run(tmp_path / "run", ros_domain, "duration_s=80", "plant_model=standin", report=True)
    assert rc == 0, output
    for key in (
        "scenario",
        "seed",
        "sim_duration_s",
        "wall_time_s",
        "real_time_factor",
        "lockstep_misses",
        "exit_status",
        "final_mode",
    ):
        assert key in s
    assert s["exit_status"] == "completed" and s["lockstep_misses"] == 0
    assert s["sim_duration_s"] == pytest.approx(80.0)
    assert set(s["node_exit_codes"].values()) == {0}  # clean shutdown of every node
    assert s["final_mode"] == "MANEUVER"  # the timeline's command executed at t = 70 s

    bag = Path(s["bag"])
    counts = topic_counts(bag)
    assert set(counts) == {t.name for t in RECORDED}
    truth = [m for _, m in messages(bag, "/truth/state")]
    assert [m.step for m in truth] == list(range(801))
    commands = [m for _, m in messages(bag, "/acs/actuator_cmd")]
    assert [m.step for m in commands] == list(range(801))  # one per published state (last one unused)
    clock = [m.clock.sec * 10**9 + m.clock.nanosec for _, m in messages(bag, "/clock")]
    assert clock == [k * 100_000_000 for k in range(801)]  # strictly monotonic, exact steps
    applied = [(m.mtq_dipole_applied.x, m.mtq_dipole_applied.y, m.mtq_dipole_applied.z) for m in truth[1:]]
    sent = [(m.mtq_dipole.x, m.mtq_dipole.y, m.mtq_dipole.z) for m in commands[:-1]]
    assert applied == sent  # state k+1 was integrated with exactly the command stamped k
    for key in (
        "pointing_error_final_deg",
        "pointing_error_max_deg",
        "convergence_time_s",
        "corner_displacement_max_m",
        "actuator_saturation_time_s",
        "mode_changes",
    ):
        assert key in s, key
    assert s["mode_changes"] == 1
    assert s["code_sha256"] == code_sha256()  # the code version, as a campaign identifies it
    report = Path(s["report"])
    assert report.stat().st_size > 10_000  # html with the plots embedded
    for png in (
        "pointing_error",
        "euler_angles",
        "corner_displacement",
        "mtq_dipole",
        "loop_currents",
        "modes",
        "estimator_error",
    ):
        assert (report.parent / f"{png}.png").stat().st_size > 5_000
    # the scenario's criteria judge the 10 deg maneuver at 4000 s: 80 s cannot be signed as a pass
    page = report.read_text()
    assert "<div class='verdict NOT_EVALUATED'>NOT EVALUATED: no criterion failed, 2 of 6" in page
    assert s["code_sha256"] in page
    acks = [m for _, m in messages(bag, "/acs/mode_ack")]
    assert [(a.command_id, a.accepted, a.executed) for a in acks] == [(1, True, False), (1, True, True)]


def test_same_seed_same_truth_at_two_speeds(tmp_path: Path, ros_domain: int) -> None:
    """Same seed and options => bit-identical truth, whatever the pace, for both lockstep options."""
    runs, raw = [], []
    delay1 = "lockstep.actuation_delay_steps=1"
    cases = (
        ("a", ()),
        ("b", ("lockstep.max_speed=2",)),
        ("c", ("seed=2",)),
        ("d", (delay1,)),
        ("e", (delay1, "lockstep.max_speed=2")),
    )
    for name, sets in cases:
        rc, output, s = sil_run(tmp_path / name, ros_domain, "duration_s=15", *sets)
        assert rc == 0, output
        assert s["lockstep_misses"] == 0
        runs.append([truth_tuple(m) for _, m in messages(Path(s["bag"]), "/truth/state")])
        raw.append(_raw_per_step(Path(s["bag"])))
        if name in ("b", "e"):
            assert s["real_time_factor"] <= 2.1  # the speed limit was in force
    assert len(runs[0]) == len(runs[3]) == 151
    assert runs[0] == runs[1]  # same seed, different pace: bit-identical truth
    # ... and the same bag bytes for every per-step topic (the nodes write them with zeroed padding,
    # membrane_sil/cdr.py; rclpy's serialisation leaves memory in the alignment gaps)
    assert raw[0] == raw[1] and raw[3] == raw[4]
    # every other topic too, but the two that carry wall times; as multisets: /tf has two writers
    # (sim_node, acs_node) whose messages may interleave either way
    other = [_raw_others(tmp_path / name / "bag") for name in ("a", "b")]
    assert {"/tf", "/truth/membrane_reference", "/acs/mode_ack"} <= set(other[0]) and other[0] == other[1]
    assert runs[0] != runs[2]  # a different seed changes the sensor noise, hence the closed loop
    assert runs[3] == runs[4]  # pipelined: the same at any pace
    assert runs[0] != runs[3]  # the one-step actuation delay changes the closed loop


PER_STEP = (
    "/truth/state",
    "/sensors/frame",
    "/acs/actuator_cmd",
    "/acs/status",
    "/acs/attitude_estimate",
    "/clock",
)


def _raw_per_step(bag: Path) -> dict[str, list[bytes]]:
    from mcap.reader import make_reader

    out: dict[str, list[bytes]] = {t: [] for t in PER_STEP}
    with open(next(bag.glob("*.mcap")), "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=list(PER_STEP)):
            out[channel.topic].append(message.data)
    assert all(len(v) == 151 for v in out.values()), {t: len(v) for t, v in out.items()}
    return out


WALL_TIMES = ("/diagnostics", "/sim/diagnostics")  # wall time, real-time factor: never the same twice


def _raw_others(bag: Path) -> dict[str, list[bytes]]:
    from mcap.reader import make_reader

    out: dict[str, list[bytes]] = {}
    with open(next(bag.glob("*.mcap")), "rb") as f:
        for _, channel, message in make_reader(f).iter_messages():
            if channel.topic not in PER_STEP + WALL_TIMES:
                out.setdefault(channel.topic, []).append(message.data)
    return {t: sorted(v) for t, v in out.items()}


def test_pipelined_lockstep_applies_each_command_one_step_later(tmp_path: Path, ros_domain: int) -> None:
    """actuation_delay_steps = 1: the command computed from state k acts over [t_k+1, t_k+2]."""
    rc, output, s = sil_run(
        tmp_path / "run",
        ros_domain,
        "duration_s=80",
        "plant_model=standin",
        "lockstep.actuation_delay_steps=1",
    )
    assert rc == 0, output
    assert s["exit_status"] == "completed" and s["lockstep_misses"] == 0
    assert s["final_mode"] == "MANEUVER"
    bag = Path(s["bag"])
    truth = [m for _, m in messages(bag, "/truth/state")]
    commands = [m for _, m in messages(bag, "/acs/actuator_cmd")]
    assert [m.step for m in truth] == [m.step for m in commands] == list(range(801))
    applied = [(m.mtq_dipole_applied.x, m.mtq_dipole_applied.y, m.mtq_dipole_applied.z) for m in truth]
    sent = [(m.mtq_dipole.x, m.mtq_dipole.y, m.mtq_dipole.z) for m in commands]
    assert applied[1] == (0.0, 0.0, 0.0)  # nothing computed before the first state: no actuation
    assert applied[2:] == sent[:-2]  # state k+2 was integrated with exactly the command stamped k
    assert any(a != (0.0, 0.0, 0.0) for a in applied[700:])  # the maneuver did command the MTQ


def test_bad_key_is_refused_before_anything_starts(tmp_path: Path, ros_domain: int) -> None:
    out = tmp_path / "never"
    rc, output, _ = sil_run(out, ros_domain, "orbit.altitud_km=700")
    assert rc == 2
    assert "unknown key 'orbit.altitud_km'" in output
    assert not out.exists()


def test_bad_timeline_is_refused(tmp_path: Path, ros_domain: int) -> None:
    scenario = tmp_path / "bad.yaml"
    scenario.write_text("name: bad\nground:\n  timeline:\n    - {t: 5, mode: HOVER}\n")
    rc, output, _ = sil_run(tmp_path / "never", ros_domain, scenario=scenario)
    assert rc == 2 and "'ground.timeline[0].mode'" in output and "unknown mode 'HOVER'" in output


def test_free_running_mode_is_paced(tmp_path: Path, ros_domain: int) -> None:
    rc, output, s = sil_run(
        tmp_path / "free",
        ros_domain,
        "duration_s=10",
        "lockstep.mode=free",
        "lockstep.real_time_factor=5.0",
        "plant_model=standin",  # a pacing test needs a plant faster than the pace
    )
    assert rc == 0, output
    assert s["exit_status"] == "completed"
    assert 1.9 <= s["wall_time_s"] <= 4.0  # 10 s at 5x is 2 s of wall time
    assert topic_counts(Path(s["bag"]))["/truth/state"] == 101


def _start(out: Path, domain: int, duration: str = "duration_s=600") -> subprocess.Popen[str]:
    cmd = sil_command(
        "run",
        str(DEMO),
        "--out",
        str(out),
        "--domain-id",
        str(domain),
        "--quiet",
        "--set",
        duration,
        "--set",
        "plant_model=standin",  # shutdown semantics, not physics: start stepping at once
    )
    return subprocess.Popen(
        cmd,
        preexec_fn=die_with_parent,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=graph_environment(domain),
        cwd=ROOT,
    )


def _wait_stepping(out: Path, timeout: float = 60.0) -> None:
    log = out / "logs" / "sim_node.log"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if log.exists() and "graph ready" in log.read_text():
            time.sleep(2.0)
            return
        time.sleep(0.1)
    raise AssertionError("graph never became ready")


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_cleanly_and_keeps_the_bag(tmp_path: Path, ros_domain: int, signum: int) -> None:
    out = tmp_path / "int"
    p = _start(out, ros_domain)
    _wait_stepping(out)
    pids = child_pids_with(str(out / "params"))
    assert len(pids) == 4
    for pid in pids:  # the project set the environment, not the test's shell
        env = environ_of(pid)
        assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
        assert env["ROS_DOMAIN_ID"] == str(ros_domain)
    p.send_signal(signum)
    output, _ = p.communicate(timeout=60)
    assert p.returncode == 130, output
    s = json.loads((out / "summary.json").read_text())
    assert s["exit_status"] == "interrupted"
    assert set(s["node_exit_codes"].values()) == {0}
    counts = topic_counts(Path(s["bag"]))  # the bag is closed intact and readable
    assert counts["/truth/state"] > 10
    assert len(messages(Path(s["bag"]), "/truth/state")) == counts["/truth/state"]


def test_node_crash_is_reported_and_the_bag_kept(tmp_path: Path, ros_domain: int) -> None:
    out = tmp_path / "crash"
    p = _start(out, ros_domain)
    _wait_stepping(out)
    [acs] = [
        pid
        for pid in child_pids_with(str(out / "params"))
        if "acs_node" in Path(f"/proc/{pid}/cmdline").read_text()
    ]
    import os

    os.kill(acs, signal.SIGKILL)
    output, _ = p.communicate(timeout=60)
    assert p.returncode == 1, output
    s = json.loads((out / "summary.json").read_text())
    assert s["exit_status"].startswith("node_crashed: acs_node")
    assert topic_counts(Path(s["bag"]))["/truth/state"] > 10


def test_sil_cmd_against_a_running_graph(tmp_path: Path, ros_domain: int) -> None:
    out = tmp_path / "cmd"
    p = _start(out, ros_domain)
    try:
        _wait_stepping(out)

        def cmd(*args: str) -> subprocess.CompletedProcess[str]:
            return subprocess.run(
                sil_command("cmd", *args, "--domain-id", str(ros_domain)),
                capture_output=True,
                text=True,
                timeout=60,
                env=graph_environment(ros_domain),
                cwd=ROOT,
            )

        ok = cmd("nominal")
        assert ok.returncode == 0, ok.stdout + ok.stderr
        assert "accepted by the ACS: executed: NOMINAL" in ok.stdout
        bad = cmd("maneuver", "--frame", "eci", "--direction", "0", "0", "2")
        assert bad.returncode == 2 and "not a unit vector" in bad.stderr
        later = cmd("safe", "--at", "1e6")
        assert later.returncode == 0 and "queued for t=1e+06 s" in later.stdout
    finally:
        p.send_signal(signal.SIGINT)
        p.communicate(timeout=60)
    events = [json.loads(line) for line in (out / "ground_telemetry.jsonl").read_text().splitlines()]
    assert any(e["event"] == "mode" and e["mode"] == "NOMINAL" for e in events)
    assert any(e["event"] == "telemetry" for e in events)
    s = json.loads((out / "summary.json").read_text())
    assert s["message_counts"]["/ground/mode_cmd"] == 3  # timeline command + two interactive ones


def test_sil_cmd_without_a_graph(ros_domain: int) -> None:
    p = subprocess.run(
        sil_command("cmd", "safe", "--domain-id", str(ros_domain), "--timeout", "2"),
        capture_output=True,
        text=True,
        timeout=60,
        env=graph_environment(ros_domain),
        cwd=ROOT,
    )
    assert p.returncode == 2 and "no running graph answered" in p.stderr


def test_injected_faults_go_safe_with_the_reason_and_ground_recovers(tmp_path: Path, ros_domain: int) -> None:
    scenario = tmp_path / "faults.yaml"
    scenario.write_text(
        "name: faults\nduration_s: 420.0\nplant_model: standin\n"
        "orbit: {inclination_deg: 0.0, phase_deg: 90.0}\ninitial: {base_attitude: lvlh, tilt_deg: 0.0}\n"
        "actuator_faults: [{t: 100.0, actuator: mtq, axis: y, kind: stuck, value_am2: -400.0,"
        " duration_s: 50.0}]\n"
        "acs: {fdir: {star_tracker_timeout_s: 20.0}}\n"
        "sensors: {faults: [{t: 250.0, sensor: star_tracker, fault: 'off', duration_s: 60.0}]}\n"
        "ground: {timeline: [{t: 0.0, mode: NOMINAL}, {t: 120.0, mode: NOMINAL},"
        " {t: 200.0, mode: NOMINAL, uplink_t: 190.0}, {t: 290.0, mode: NOMINAL, uplink_t: 280.0},"
        " {t: 400.0, mode: NOMINAL, uplink_t: 390.0}]}\n"
    )
    rc, output, s = sil_run(tmp_path / "run", ros_domain, scenario=scenario)
    assert rc == 0, output
    events = [json.loads(x) for x in (tmp_path / "run" / "ground_telemetry.jsonl").read_text().splitlines()]
    modes = [(e["t"], e["mode"], e["reason"]) for e in events if e["event"] == "mode"]
    assert [m for _, m, _ in modes] == ["NOMINAL", "SAFE", "NOMINAL", "SAFE", "NOMINAL"]
    assert modes[1][2].startswith("FDIR: actuator fault: MTQ y axis") and 100.0 <= modes[1][0] <= 101.0
    assert modes[2][2] == "ground command 3" and modes[2][0] == 200.0  # sent after the fault had cleared
    assert modes[3][2].startswith("FDIR: star tracker lost") and 269.0 <= modes[3][0] <= 272.0
    assert modes[4][2] == "ground command 5" and modes[4][0] == 400.0
    acks = {e["command_id"]: e for e in events if e["event"] == "ack" and not e["accepted"]}
    assert set(acks) == {2, 4}
    # command 2, queued at t = 0 for 120 s, would have left the SAFE FDIR entered at 100 s: cancelled
    assert acks[2]["reason"].startswith("cancelled: FDIR entered SAFE at t=100.") and acks[2]["t"] < 101.0
    # command 4 comes due while the tracker is still off (250-310 s): refused, SAFE held
    assert "refused: FDIR holds SAFE" in acks[4]["reason"] and "star tracker lost" in acks[4]["reason"]
    assert s["final_mode"] == "NOMINAL" and s["fdir_events"] == 2


def _complete_chunks(mcap: Path) -> int:
    """Chunk records wholly on disk in an MCAP file being written (they are compressed: the file's
    size does not tell how many there are)."""
    if not mcap.exists():
        return 0
    data = mcap.read_bytes()
    count, off = 0, 8  # after the magic
    while off + 9 <= len(data):
        length = int.from_bytes(data[off + 1 : off + 9], "little")
        if off + 9 + length > len(data):
            break
        count += data[off] == 0x06
        off += 9 + length
    return count


def test_a_killed_runner_leaves_a_bag_that_report_and_replay_recover(tmp_path: Path, ros_domain: int) -> None:
    """SIGKILL of `sil run` itself: its nodes die with it (PR_SET_PDEATHSIG), the MCAP file ends inside
    the data section. `sil report` recovers it up to the last complete chunk (1 MiB of messages before
    compression) and says so; the
    flight-software re-run on the recovered part is identical."""
    out = tmp_path / "killed"
    p = _start(out, ros_domain)
    _wait_stepping(out)
    mcap = out / "bag" / "bag.mcap"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and _complete_chunks(mcap) < 2:
        time.sleep(0.2)
    pids = child_pids_with(str(out / "params"))
    p.kill()
    p.communicate(timeout=30)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(Path(f"/proc/{pid}").exists() for pid in pids):
        time.sleep(0.2)
    assert not any(Path(f"/proc/{pid}").exists() for pid in pids), "nodes outlived the runner"
    assert not (out / "summary.json").exists() and not (out / "bag" / "metadata.yaml").exists()

    r = subprocess.run(sil_command("report", str(out)), capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "recovered a cut bag" in r.stderr and "complete chunks, up to t = " in r.stderr
    assert (out / "bag.cut" / "bag.mcap").is_file() and (out / "report" / "report.html").is_file()
    counts = topic_counts(out / "bag")
    assert counts["/truth/state"] > 100
    assert len(messages(out / "bag", "/truth/state")) == counts["/truth/state"]
    r = subprocess.run(
        sil_command("replay", str(out), "--acs"), capture_output=True, text=True, timeout=600, cwd=ROOT
    )
    assert r.returncode == 0 and "identical" in r.stdout, r.stdout + r.stderr
