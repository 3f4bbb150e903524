"""Shared fixtures. Integration tests (marker `ros`) get their own ROS domain each."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"  # before anything imports rclpy


def reserve_domain() -> contextlib.AbstractContextManager[int]:
    from membrane_sil.ros_env import reserve_domain as reserve

    return reserve()  # type: ignore[no-any-return]


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """A ROS domain reserved machine-wide for this test (safe under pytest-xdist)."""
    with reserve_domain() as did:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(did))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        yield int(did)
