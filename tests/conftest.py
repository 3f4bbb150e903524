"""Shared fixtures. Integration tests (marker `ros`) get their own ROS domain each."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # before anything imports rclpy


def reserve_domain() -> contextlib.AbstractContextManager[int]:
    from membrane_sil.ros_env import reserve_domain as reserve

    return reserve()


def _descendants(root: int) -> list[int]:
    """PIDs of every live descendant of `root` (from /proc/*/stat)."""
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])  # field 4; the name in (...) may hold spaces
        children.setdefault(ppid, []).append(int(entry.name))
    found, todo = [], [root]
    while todo:
        for pid in children.get(todo.pop(), []):
            found.append(pid)
            todo.append(pid)
    return found


def _in_domain(pid: int, domain: int) -> bool:
    try:
        env = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    except OSError:
        return False
    return f"ROS_DOMAIN_ID={domain}".encode() in env


def reap_domain(domain: int, grace_s: float = 10.0) -> list[int]:
    """Stop every process this test session started in `domain` (SIGTERM, then SIGKILL after
    `grace_s`) and return their PIDs. Called before a domain is released: a node left running there
    would join the graph of whichever test is given the domain next (CI, session 4: a test's
    deliberately stale sensors node was still being terminated after its domain had been released,
    and the next run in that domain refused to start, `foreign_graph_in_domain`)."""
    pids = [p for p in _descendants(os.getpid()) if _in_domain(p, domain)]
    for pid in pids:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGTERM)  # a clean exit tells the other participants it left
    deadline = time.monotonic() + grace_s
    alive = list(pids)
    while alive and time.monotonic() < deadline:
        time.sleep(0.05)
        alive = [p for p in alive if _alive(p)]
    for pid in alive:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    return pids


def _alive(pid: int) -> bool:
    """Running and not a zombie (a zombie has left the domain; its parent reaps it)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@contextlib.contextmanager
def reserved_domain() -> Iterator[int]:
    """A ROS domain reserved machine-wide; every process started in it is stopped before release."""
    with reserve_domain() as did:
        try:
            yield int(did)
        finally:
            reap_domain(int(did))


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """A ROS domain reserved machine-wide for this test (safe under pytest-xdist)."""
    with reserved_domain() as did:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(did))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        yield did
