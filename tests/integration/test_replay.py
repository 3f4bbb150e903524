"""Record -> replay round trips, replay timing, the open-loop ACS replay, and bad bags."""

from __future__ import annotations

import shutil
import subprocess
import time
from pathlib import Path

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
    # replay paces to the bag's stamps: 12 s of sim time in 12 s (1x) or 1.2 s (10x), plus start-up
    assert span / rate <= wall <= span / rate + 8.0
    original, replayed = topic_counts(recorded), topic_counts(copy)
    assert replayed == original
    a = [truth_tuple(m) for _, m in messages(recorded, "/truth/state")]
    b = [truth_tuple(m) for _, m in messages(copy, "/truth/state")]
    assert a == b


def test_acs_replay_identity_and_diff(recorded: Path, tmp_path: Path) -> None:
    same = subprocess.run(
        sil_command("replay", str(recorded), "--acs"), capture_output=True, text=True, cwd=ROOT
    )
    assert same.returncode == 0, same.stdout + same.stderr
    assert "identical" in same.stdout
    report = tmp_path / "diff.json"
    changed = subprocess.run(
        sil_command(
            "replay",
            str(recorded),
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


def test_bad_bags_and_arguments(recorded: Path, tmp_path: Path, ros_domain: int) -> None:
    truncated = tmp_path / "truncated"
    shutil.copytree(recorded, truncated)
    mcap = next(truncated.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "metadata.yaml").write_text("not: a bag\n")
    cases = [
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
