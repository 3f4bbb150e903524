"""Shared fixtures. Integration tests (marker `ros`) get their own ROS domain each."""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # before anything imports rclpy


class _Rotating:
    """Domain selector for domain_coordinator that does not hand out a just-released domain
    again at once: a participant killed a moment ago can still be in the others' discovery data."""

    _next = (os.getpid() * 7919 + time.time_ns()) % 100

    def __call__(self) -> int:
        _Rotating._next = (_Rotating._next + 1) % 100
        return _Rotating._next + 1


def reserve_domain() -> contextlib.AbstractContextManager[int]:
    from domain_coordinator import domain_id

    return domain_id(_Rotating())  # type: ignore[no-any-return]


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """A ROS domain reserved machine-wide for this test (safe under pytest-xdist)."""
    with reserve_domain() as did:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(did))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        yield int(did)
