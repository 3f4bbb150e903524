"""The machine-wide ROS domain reservation (membrane_sil.ros_env.reserve_domain): two live
reservations never share a domain, domain_coordinator's (launch_testing's) reservations and ours
exclude each other, the domain is free again once released, and an error raised while it is held
comes out as itself."""

from __future__ import annotations

import socket

import pytest
from domain_coordinator import domain_id
from domain_coordinator.impl import PORT_BASE

from membrane_sil.ros_env import reserve_domain


def test_live_reservations_never_share_a_domain_and_a_released_one_is_free() -> None:
    with reserve_domain() as a, reserve_domain() as b, reserve_domain() as c:
        assert len({a, b, c}) == 3 and all(1 <= d <= 100 for d in (a, b, c))
    with socket.socket() as s:
        s.bind(("127.0.0.1", PORT_BASE + a))  # released
    with reserve_domain() as d:
        pass
    with reserve_domain() as e:  # free again, but not handed out at once: its processes may be leaving
        assert e != d


def test_domain_coordinator_and_ours_exclude_each_other() -> None:
    with reserve_domain() as ours, pytest.raises(RuntimeError, match="unique ROS domain"):
        with domain_id(lambda: ours):  # it may only try the one we hold
            pass
    with domain_id() as theirs, socket.socket() as s, pytest.raises(OSError):
        s.bind(("127.0.0.1", PORT_BASE + theirs))  # what reserve_domain tries for that domain


def test_an_error_in_the_block_is_not_swallowed() -> None:
    with pytest.raises(OSError, match="no space left"), reserve_domain():
        raise OSError("no space left on device")
