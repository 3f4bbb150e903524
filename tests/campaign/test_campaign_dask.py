"""`sil campaign` on Dask distributed, through real `sil run`s (stand-in plant, 8 s each): a scheduler
and two workers started with the `dask` CLI on 127.0.0.1, one worker SIGKILLed while its run is in
progress (the run is re-done on the other), rows as they arrive, resume, stale-folder refusal. (The
same draws for the same seed in any campaign: tests/campaign/test_dispersions.py.)"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DASK = Path(sys.executable).with_name("dask")
SCENARIO = """\
name: campaign_smoke
duration_s: 8.0
plant_model: standin
initial: {tilt_deg: 10.0}
dispersions:
  initial.tilt_deg: {dist: truncnormal, sigma: 2.0, low: 5.0, high: 15.0}
  knowledge.hub_inertia_fraction[2]: {dist: uniform, low: -0.05, high: 0.05}
criteria:
  checks: ["exit_status == completed", "lockstep_misses == 0", "spin_rate_final_radps >= 0.09"]
  success_probability: 0.2
"""

pytestmark = [pytest.mark.ros, pytest.mark.timeout(900)]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = tmp_path / "dask_logs"
    logs.mkdir()
    common = {"cwd": ROOT, "stdin": subprocess.DEVNULL}
    sched = subprocess.Popen(
        [str(DASK), "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        stdout=open(logs / "scheduler.log", "w"),
        stderr=subprocess.STDOUT,
        **common,  # type: ignore[arg-type]
    )
    workers = [
        subprocess.Popen(
            [
                str(DASK),
                "worker",
                address,
                "--nworkers",
                "1",
                "--nthreads",
                "1",
                "--no-nanny",
                "--no-dashboard",
                "--host",
                "127.0.0.1",
                "--name",
                f"w{i}",
            ],
            stdout=open(logs / f"worker{i}.log", "w"),
            stderr=subprocess.STDOUT,
            **common,  # type: ignore[arg-type]
        )
        for i in range(2)
    ]
    try:
        yield address, workers
    finally:
        for p in [*workers, sched]:
            if p.poll() is None:
                p.terminate()
        for p in [*workers, sched]:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def _campaign(scenario: Path, out: Path, *args: str, background: bool = False):  # type: ignore[no-untyped-def]
    cmd = [
        sys.executable,
        "-m",
        "sil.cli",
        "campaign",
        str(scenario),
        "--out",
        str(out),
        "--no-report",
        *args,
    ]
    if background:
        return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)


def _attempts(out: Path) -> list[dict]:
    f = out / "attempts.jsonl"
    return [json.loads(x) for x in f.read_text().splitlines()] if f.is_file() else []


def test_campaign_on_dask_survives_a_killed_worker_and_resumes(
    tmp_path: Path, cluster: tuple[str, list[subprocess.Popen[bytes]]]
) -> None:
    address, workers = cluster
    scenario = tmp_path / "smoke.yaml"
    scenario.write_text(SCENARIO)
    out = tmp_path / "mc"
    proc = _campaign(scenario, out, "--runs", "4", "--scheduler", address, background=True)
    # kill the worker of the first run while that run is in progress (its graph is up and stepping)
    deadline = time.monotonic() + 240
    victim = None
    while time.monotonic() < deadline and victim is None:
        assert proc.poll() is None, proc.communicate()[0]
        started = _attempts(out)
        if started and (out / "runs" / f"seed_{started[0]['seed']:04d}" / "ground_telemetry.jsonl").exists():
            victim = started[0]
        time.sleep(0.2)
    assert victim is not None, "no run started"
    pids = {w.pid: w for w in workers}
    assert victim["worker_pid"] in pids
    os.kill(victim["worker_pid"], signal.SIGKILL)
    stdout, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, stdout

    rows = json.loads((out / "campaign_rows.json").read_text())
    assert [r["seed"] for r in rows] == [1, 2, 3, 4]
    assert all(r["exit_status"] == "completed" and r["criteria_met"] for r in rows), rows
    by_seed = {r["seed"]: r for r in rows}
    assert by_seed[victim["seed"]]["attempts"] >= 2  # re-done after its worker died
    assert len((out / "runs.jsonl").read_text().splitlines()) == 4  # one row per finished run, as it came
    summary = json.loads((out / "campaign_summary.json").read_text())
    assert summary["verdict"]["successes"] == 4 and summary["verdict"]["passed"]
    assert summary["verdict"]["interval"][0] == pytest.approx(0.025**0.25, rel=1e-9)
    # the draws are in each run's scenario.yaml, they differ between seeds and repeat for a seed
    tilts = [
        yaml.safe_load((Path(r["run_dir"]) / "scenario.yaml").read_text())["initial"]["tilt_deg"]
        for r in rows
    ]
    assert tilts == [r["initial.tilt_deg"] for r in rows] and len(set(tilts)) == 4
    assert all(5.0 <= t <= 15.0 for t in tilts)

    # the same folder without --resume, or with another scenario: refused, nothing touched
    before = (out / "campaign_rows.json").read_text()
    p = _campaign(scenario, out, "--runs", "4", "--scheduler", address)
    assert p.returncode == 2 and "--resume" in p.stderr
    p = _campaign(scenario, out, "--runs", "4", "--resume", "--set", "duration_s=9", "--scheduler", address)
    assert p.returncode == 2 and "another campaign" in p.stderr
    assert (out / "campaign_rows.json").read_text() == before

    # resume with one more run: the four are taken as they are, only seed 5 runs
    p = _campaign(scenario, out, "--runs", "5", "--resume", "--scheduler", address)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "(4 already done), 1 on" in p.stdout
    rows5 = json.loads((out / "campaign_rows.json").read_text())
    assert rows5[:4] == [r | {"attempts": by_seed[r["seed"]]["attempts"]} for r in rows]
    assert [a["seed"] for a in _attempts(out)].count(5) == 1


def test_bad_campaign_input_is_refused_before_anything_runs(tmp_path: Path) -> None:
    scenario = tmp_path / "bad.yaml"
    scenario.write_text(
        SCENARIO.replace("initial.tilt_deg: {dist: truncnormal", "initial.tilt_deg: {dist: lognormal")
    )
    p = _campaign(scenario, tmp_path / "o", "--runs", "2")
    assert p.returncode == 2 and "dispersions.initial.tilt_deg.dist" in p.stderr
    assert not (tmp_path / "o").exists()
    scenario.write_text(SCENARIO.replace("low: 5.0, high: 15.0", "low: -50.0, high: -40.0"))  # tilt < 0
    p = _campaign(scenario, tmp_path / "o", "--runs", "2")
    assert p.returncode == 2 and "seed 1" in p.stderr and "initial.tilt_deg" in p.stderr
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x.txt").write_text("a user's file")
    scenario.write_text(SCENARIO)
    p = _campaign(scenario, tmp_path / "full", "--runs", "2")
    assert p.returncode == 2 and "holds no campaign" in p.stderr
