"""`sil faults` end to end on the graph faults (the rigid stand-in plant, so it is quick): a node
killed and a node stalled, each run through the whole graph and tabulated from its own records; a bad
fault entry and a bad `--set` refused before anything starts."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from membrane_sil.ros_env import graph_environment
from tests.integration.helpers import ROOT, sil_command

pytestmark = pytest.mark.ros

BASE = (
    "duration_s: 60.0\nplant_model: standin\nseed: 1\n"
    "orbit: {inclination_deg: 0.0, phase_deg: 90.0}\ninitial: {base_attitude: lvlh, tilt_deg: 0.0}\n"
    "sensors: {gps: {power_on_s: -60.0}}\nground: {timeline: [{t: 0.0, mode: NOMINAL}]}\n"
)


def test_killed_and_stalled_nodes_through_sil_faults(tmp_path: Path, ros_domain: int) -> None:
    killed, stalled = tmp_path / "killed.yaml", tmp_path / "stalled.yaml"
    killed.write_text("name: killed\n" + BASE + "process_faults: [{t: 20.0, node: acs_node, kind: kill}]\n")
    stalled.write_text(
        "name: stalled\n"
        + BASE
        + "lockstep: {timeout_s: 4.0}\n"
        + "process_faults: [{t: 20.0, node: sensors_node, kind: stall, duration_s: 5.0}]\n"
    )
    out = tmp_path / "matrix"
    cmd = sil_command("faults", str(killed), str(stalled), "--out", str(out), "--domain-id", str(ros_domain))
    cmd += ["--set", "lockstep.startup_timeout_s=90"]  # reaches every run; changes nothing here
    p = subprocess.run(
        cmd, capture_output=True, text=True, timeout=600, env=graph_environment(ros_domain), cwd=ROOT
    )
    assert p.returncode == 0, p.stdout + p.stderr
    rows = {r["scenario"]: r for r in json.loads((out / "faults.json").read_text())}
    k = rows["killed"]
    assert k["exit_status"] == "node_crashed: acs_node killed by SIGKILL (see logs/acs_node.log)"
    assert k["detected_by"] == "sil run: the node's exit" and k["detected_s"] == 20.0
    summary = json.loads((out / "killed" / "summary.json").read_text())
    # at an exact step (sim_node holds there for the injector): the truth of t = 20 s is the last one
    assert summary["node_exit_codes"]["acs_node"] == -9 and summary["sim_duration_s"] == 20.0
    assert summary["process_faults_injected"][0]["step"] == 200
    assert (
        summary["message_counts"]["/acs/status"] == 200 and summary["message_counts"]["/truth/state"] == 201
    )
    for run in ("killed", "stalled"):
        assert "startup_timeout_s: 90.0" in (out / run / "scenario.yaml").read_text()
    s = rows["stalled"]
    assert (
        s["exit_status"] == "completed_with_lockstep_misses"
        and s["detected_by"] == "sim_node: lockstep timeout (4 s wall)"
    )
    summary = json.loads((out / "stalled" / "summary.json").read_text())
    # 5 s stopped against a 4 s timeout: one miss, or two when the first samples after the node
    # continues take their ~3 s (docs/faults.md, "Graph faults"); never the three that end the run
    assert 1 <= summary["lockstep_misses"] <= 2 and summary["sim_duration_s"] == pytest.approx(60.0)
    assert summary["lockstep_missed_steps"][0] == 200  # the stalled node missed the first step it held
    assert "| `killed` |" in (out / "faults.md").read_text()
    assert "--set lockstep.startup_timeout_s=90 --out DIR" in (out / "faults.md").read_text()
    # a second call tabulates the same runs without running them again
    again = subprocess.run(
        [*cmd, "--reuse"],
        capture_output=True,
        text=True,
        timeout=120,
        env=graph_environment(ros_domain),
        cwd=ROOT,
    )
    assert again.returncode == 0 and "running" not in again.stderr
    assert json.loads((out / "faults.json").read_text()) == list(rows.values())


def test_a_bad_fault_entry_is_refused_before_any_run(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\n" + BASE + "sensors: {faults: [{t: 70.0, sensor: gyro, fault: 'off'}]}\n")
    p = subprocess.run(
        sil_command("faults", str(bad), "--out", str(tmp_path / "out")),
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert p.returncode == 2
    assert "sensors.faults[0].t: 70 s is not before the end of the run (60 s)" in p.stderr
    assert not (tmp_path / "out").exists()
    run = subprocess.run(
        sil_command("run", str(bad), "--out", str(tmp_path / "run")),
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert run.returncode == 2 and "sensors.faults[0].t" in run.stderr


def test_a_bad_set_is_refused_before_any_run(tmp_path: Path) -> None:
    p = subprocess.run(
        sil_command("faults", "--out", str(tmp_path / "out"), "--set", "lockstep.actuation_delay_steps=2"),
        capture_output=True,
        text=True,
        timeout=60,
        cwd=ROOT,
    )
    assert p.returncode == 2 and "'lockstep.actuation_delay_steps': 2" in p.stderr
    assert not (tmp_path / "out").exists()
