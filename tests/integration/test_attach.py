"""Tools attached to a running graph (an echo, Foxglove, a second recorder) only read: the run
completes with the same truth and no lockstep miss; only a second *publisher* on a graph topic (a
foreign graph in the domain) makes sim_node refuse the run (test_nodes.py)."""

from __future__ import annotations

import json
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from membrane_sil.ros_env import graph_environment
from membrane_sil.topics import TOPICS
from tests.integration.helpers import DEMO, ROOT, messages, sil_command, truth_tuple

pytestmark = pytest.mark.ros

# the stand-in plant, slowed to 10x so that the probe joins mid-run (8 s of stepping: a probe takes
# ~1 s to start, several on a loaded machine); 80 s crosses the t = 70 s MANEUVER command, so status,
# acks and the target change while the probe reads
SETS = ("plant_model=standin", "duration_s=80")
ATTACHED_PACE = "lockstep.max_speed=10"
# published only before the probe can join (the timeline's upload at start): volatile, not seen
BEFORE_ATTACH = {"/ground/mode_cmd"}


def _start_run(out: Path, domain: int, *sets: str) -> subprocess.Popen[str]:
    cmd = sil_command("run", str(DEMO), "--out", str(out), "--domain-id", str(domain), "--quiet")
    for s in SETS + sets:
        cmd += ["--set", s]
    return subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=graph_environment(domain),
        cwd=ROOT,
    )


def _wait_for(path: Path, text: str, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if path.exists() and text in path.read_text(errors="replace"):
            return
        time.sleep(0.1)
    raise AssertionError(f"{text!r} not in {path} after {timeout_s:g} s")


def _wait_for_line(p: subprocess.Popen[str], text: str, timeout_s: float) -> None:
    assert p.stdout is not None
    ready, _, _ = select.select([p.stdout], [], [], timeout_s)
    line = p.stdout.readline() if ready else ""
    assert line.strip() == text, f"the probe printed {line!r}, not {text!r}, within {timeout_s:g} s"


def test_a_subscriber_attached_mid_run_on_every_topic_changes_nothing(
    tmp_path: Path, ros_domain: int
) -> None:
    run = _start_run(tmp_path / "attached", ros_domain, ATTACHED_PACE)
    probe = None
    try:
        _wait_for(tmp_path / "attached" / "logs" / "sim_node.log", "graph ready", 120.0)
        time.sleep(1.0)  # stepping: the probe joins a running lockstep
        probe = subprocess.Popen(
            [sys.executable, "-m", "tests.integration.attach_probe"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=graph_environment(ros_domain),
            cwd=ROOT,
        )
        _wait_for_line(probe, "attached", 30.0)
        # a probe that attached after the last step would make the counts below meaningless
        assert run.poll() is None, "the run ended before the probe attached: the machine is too loaded"
        output, _ = run.communicate(timeout=300)
        assert run.returncode == 0, output
        assert f"export ROS_DOMAIN_ID={ros_domain} " in output.splitlines()[0]  # the first line
    finally:
        if run.poll() is None:
            run.kill()
        if probe is not None:
            probe.send_signal(signal.SIGINT)
    assert probe is not None
    probe_out, probe_err = probe.communicate(timeout=30)
    counts = json.loads(probe_out.strip().splitlines()[-1])
    s = json.loads((tmp_path / "attached" / "summary.json").read_text())
    assert s["exit_status"] == "completed" and s["lockstep_misses"] == 0
    seen = {name for name, n in counts.items() if n > 0}
    assert seen == {t.name for t in TOPICS} - BEFORE_ATTACH, (counts, probe_err)
    # joined mid-run: it saw part of the steps, and the latched reference from before it joined
    assert 0 < counts["/truth/state"] < 801 and counts["/truth/membrane_reference"] == 1

    ref = _start_run(tmp_path / "alone", ros_domain)  # unpaced: the truth is the same at every speed
    out, _ = ref.communicate(timeout=300)
    assert ref.returncode == 0, out
    a = [truth_tuple(m) for _, m in messages(tmp_path / "attached" / "bag", "/truth/state")]
    b = [truth_tuple(m) for _, m in messages(tmp_path / "alone" / "bag", "/truth/state")]
    assert len(a) == 801 and a == b
