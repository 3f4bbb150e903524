"""CPU placement of one graph (`lockstep.cpu_affinity`, docs/architecture.md "Speed").

A lockstep step is a serial chain: sim_node -> sensors_node -> acs_node -> sim_node. On these
KVM machines a wake-up across vCPUs costs ~0.3 ms, so the chain runs fastest on ONE core while the
off-chain work (recorder in the `sil` process, ground_node) uses the others. Measured with
`sil bench graph --duration 300`: 17.6x with the chain on one core and recorder/ground on the other,
16.3x unplaced, 14.2x with sim_node and sensors/ACS on different cores.

With the chain on one core its processes also run under SCHED_BATCH (`chain_policy_batch`): no
wake-up preemption, so each runs until it blocks instead of being cut at every message it sends
(20.4-20.7x against 17.7-19.5x, docs/architecture.md "Speed").

`auto` reserves a core machine-wide (a lock file per core, so that concurrent graphs — a campaign,
pytest-xdist — take different cores); with no free core, or a single core, nothing is pinned.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

LOCK_DIR = Path(tempfile.gettempdir()) / "membrane_sil_cores"
CHAIN_NODES = ("sim_node", "sensors_node", "acs_node")


@contextlib.contextmanager
def reserve_chain_core(mode: str) -> Iterator[int | None]:
    """The core this graph's lockstep chain runs on (None: leave placement to the OS)."""
    available = sorted(os.sched_getaffinity(0))
    if mode != "auto" or len(available) < 2:
        yield None
        return
    LOCK_DIR.mkdir(exist_ok=True)
    for core in available:
        handle = open(LOCK_DIR / f"{core}.lock", "w")  # held for the whole run
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            continue
        try:
            yield core
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
            handle.close()
        return
    yield None


def node_cores(
    node: str, chain_core: int | None, all_cores: set[int], pipelined: bool = False
) -> set[int] | None:
    """The cores a node process may run on (None: unchanged). `sil` itself (the recorder) takes the
    off-chain set too: `off_chain_cores`.

    Pipelined lockstep (`actuation_delay_steps: 1`): sim_node alone on the reserved core, integrating
    step k+1 while sensors_node and acs_node work on step k on the other cores."""
    if chain_core is None:
        return None
    on_chain = node == "sim_node" if pipelined else node in CHAIN_NODES
    return {chain_core} if on_chain else off_chain_cores(chain_core, all_cores)


PIPELINED_BATCH_NODES = ("sensors_node", "acs_node", "ground_node")


def chain_policy_batch(node: str, chain_core: int | None, pipelined: bool = False) -> bool:
    """Whether `node` runs under SCHED_BATCH: the chain's processes when they share a core (serial:
    all three on the reserved core), and in the pipelined lockstep every process on the other core
    (sensors_node, acs_node, ground_node; the recorder's `sil` process too: `pipelined_recorder_batch`).
    There a woken recorder or ground_node, both readers of every step, no longer preempts sensors_node
    or acs_node before the step's command is out: 27.7, 26.9, 21.0x against 23.9, 22.1, 18.8x
    (`sil bench graph --duration 600 --set lockstep.actuation_delay_steps=1`, alternated)."""
    if chain_core is None:
        return False
    return node in (PIPELINED_BATCH_NODES if pipelined else CHAIN_NODES)


def pipelined_recorder_batch(chain_core: int | None, pipelined: bool) -> bool:
    """Whether the `sil` process (the recorder's threads) runs under SCHED_BATCH, as
    `chain_policy_batch` says for the nodes beside it."""
    return chain_core is not None and pipelined


def off_chain_cores(chain_core: int, all_cores: set[int]) -> set[int]:
    return (all_cores - {chain_core}) or {chain_core}


def child_setup(cores: set[int] | None, batch: bool = False) -> Callable[[], None]:
    """A Popen preexec_fn: die with the parent (ros_env.die_with_parent), then take `cores` (and the
    SCHED_BATCH policy if `batch`: the lockstep chain's processes, see `chain_policy_batch`)."""
    from membrane_sil.ros_env import die_with_parent

    def setup() -> None:
        die_with_parent()
        if cores is not None:
            os.sched_setaffinity(0, cores)
        if batch:
            # SCHED_BATCH: a woken chain process does not preempt the one running (CFS wake-up
            # preemption off), so each runs until it blocks: sensors_node publishes a step's
            # messages in one go and acs_node then takes them in one go, instead of a switch per
            # message. 20.4-20.7x against 17.7-19.5x (`sil bench graph --duration 300`, alternating).
            # Inherited by every thread the process creates later (DDS included); no privilege needed.
            os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))

    return setup
