"""Process environment for every ROS process the project starts.

DDS discovery would otherwise multicast out of the machine's network interface
(measured: 19 packets out of eth0 in a 3 s pub/sub run), so the discovery range is forced to
LOCALHOST here, in the project's own code, before rclpy is initialised, and each run gets its own domain.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import socket
import sys
from collections.abc import Iterator, Mapping
from pathlib import Path

DISCOVERY_RANGE = "LOCALHOST"
FASTDDS_PROFILE = Path(__file__).resolve().parent / "fastdds_profile.xml"
_PROFILE_VARS = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def venv_prefix() -> Path:
    """The venv the interfaces were installed into (the running interpreter's prefix)."""
    return Path(sys.prefix)


def ensure_localhost_discovery() -> None:
    """Call at the top of every entry point, before `rclpy.init`."""
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = DISCOVERY_RANGE
    os.environ.pop("ROS_LOCALHOST_ONLY", None)  # deprecated, and it overrides the range
    os.environ.setdefault("AMENT_PREFIX_PATH", str(venv_prefix()))
    for var in _PROFILE_VARS:
        os.environ[var] = str(FASTDDS_PROFILE)


def die_with_parent() -> None:
    """Popen preexec_fn: the child gets SIGTERM when the process that started it dies (Linux
    prctl PR_SET_PDEATHSIG), so a killed `sil` or test never leaves nodes running in its domain."""
    import ctypes
    import signal

    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    PR_SET_PDEATHSIG = 1
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def graph_environment(domain_id: int, base: Mapping[str, str] | None = None) -> dict[str, str]:
    """Environment for a child process of a run in ROS domain `domain_id`."""
    if not 0 <= domain_id <= 232:
        raise ValueError(f"ROS_DOMAIN_ID {domain_id} out of range 0..232")
    env = child_environment(base)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    return env


def child_environment(base: Mapping[str, str] | None = None) -> dict[str, str]:
    """Environment for any process the project starts (the graph's nodes, and the flight-software
    re-run of `sil replay --acs`, which must compute as acs_node does): localhost-only discovery and
    the nodes' numerics."""
    env = dict(os.environ if base is None else base)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = DISCOVERY_RANGE
    env.pop("ROS_LOCALHOST_ONLY", None)
    env.setdefault("AMENT_PREFIX_PATH", str(venv_prefix()))
    env["PYTHONUNBUFFERED"] = "1"
    for var in _PROFILE_VARS:
        env[var] = str(FASTDDS_PROFILE)
    # Bit-for-bit determinism: a multi-threaded BLAS sums in an order that depends on its thread
    # count, which depends on the cores the process may use (lockstep.cpu_affinity pins the chain to
    # one). Seen: the plant's equilibrium (numpy/LAPACK) differed in the last bits between a pinned
    # and an unpinned run. One BLAS thread everywhere makes the numbers independent of placement.
    for var in _BLAS_THREAD_VARS:
        env[var] = "1"
    return env


_BLAS_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


# Domains in the order they are tried: from a per-process pseudo-random one onwards, shared by the
# process's reservations, so a domain released a moment ago (its processes may still be leaving) is
# not handed out again at once.
_FIRST_DOMAIN = (os.getpid() * 7919 + int.from_bytes(os.urandom(2), "little")) % 100 + 1
_DOMAINS = itertools.cycle([*range(_FIRST_DOMAIN, 101), *range(1, _FIRST_DOMAIN)])


@contextlib.contextmanager
def reserve_domain() -> Iterator[int]:
    """A ROS domain (1..100) reserved machine-wide for as long as it is held: the port
    domain_coordinator.PORT_BASE + domain bound on 127.0.0.1, as launch_testing's domain_coordinator
    does (so the two respect each other's reservations). Not domain_coordinator.domain_id itself: it
    yields inside `except OSError`, so an OSError raised in the caller's block (a full disk, a
    refused path) is swallowed and turns into "generator didn't stop after throw()"."""
    from domain_coordinator.impl import PORT_BASE

    for _ in range(100):
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        domain = next(_DOMAINS)
        try:
            s.bind(("127.0.0.1", PORT_BASE + domain))
        except OSError:
            s.close()
            continue
        try:
            yield domain
        finally:
            s.close()
        return
    raise RuntimeError("no free ROS domain: all of 1..100 are reserved on this machine")
