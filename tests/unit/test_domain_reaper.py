"""The test domain fixture stops what a test left running in its domain before releasing it."""

from __future__ import annotations

import os
import subprocess
import sys

from tests.conftest import reap_domain


def _sleeper(domain: int, ignore_term: bool = False) -> subprocess.Popen[bytes]:
    code = "import signal, time\n"
    if ignore_term:
        code += "signal.signal(signal.SIGTERM, signal.SIG_IGN)\n"
    code += "print('up', flush=True)\ntime.sleep(60)\n"
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    p = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE)
    assert p.stdout is not None and p.stdout.readline() == b"up\n"  # handler installed
    return p


def test_processes_left_in_the_domain_are_stopped_and_others_kept() -> None:
    mine = _sleeper(231)
    stubborn = _sleeper(231, ignore_term=True)
    other = _sleeper(230)
    try:
        reaped = reap_domain(231, grace_s=1.0)
        assert sorted(reaped) == sorted([mine.pid, stubborn.pid])
        assert mine.wait(5) == -15  # SIGTERM first
        assert stubborn.wait(5) == -9  # SIGKILL after the grace period
        assert other.poll() is None
    finally:
        for p in (mine, stubborn, other):
            p.kill()
            p.wait()
