import os
from pathlib import Path

import pytest

from sil import cpu_affinity
from sil.cpu_affinity import node_cores, reserve_chain_core


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs 2 cores")
def test_concurrent_graphs_take_different_chain_cores(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(cpu_affinity, "LOCK_DIR", tmp_path)  # not the machine-wide locks of live runs
    cores = set(os.sched_getaffinity(0))
    with reserve_chain_core("auto") as first, reserve_chain_core("auto") as second:
        assert first is not None and second is not None and first != second
        if len(cores) == 2:
            with reserve_chain_core("auto") as third:
                assert third is None  # no free core: the OS places that graph
    with reserve_chain_core("off") as none:
        assert none is None


def test_chain_nodes_share_one_core_and_the_rest_take_the_others() -> None:
    cores = {0, 1}
    assert node_cores("sim_node", 1, cores) == node_cores("acs_node", 1, cores) == {1}
    assert node_cores("sensors_node", 1, cores) == {1}
    assert node_cores("ground_node", 1, cores) == {0}
    assert node_cores("ground_node", None, cores) is None


def test_pipelined_chain_puts_the_plant_alone_on_the_reserved_core() -> None:
    cores = {0, 1}
    assert node_cores("sim_node", 1, cores, pipelined=True) == {1}
    assert node_cores("sensors_node", 1, cores, pipelined=True) == {0}
    assert node_cores("acs_node", 1, cores, pipelined=True) == {0}
    assert cpu_affinity.chain_policy_batch("acs_node", 1, pipelined=True)
    assert not cpu_affinity.chain_policy_batch("sim_node", 1, pipelined=True)  # alone on its core
    # everything on the other core is batch: the step's readers wait until the chain blocks
    assert cpu_affinity.chain_policy_batch("ground_node", 1, pipelined=True)
    assert cpu_affinity.pipelined_recorder_batch(1, True)
    assert not cpu_affinity.pipelined_recorder_batch(1, False)
    assert not cpu_affinity.pipelined_recorder_batch(None, True)


def test_the_run_gives_the_caller_its_scheduling_policy_back() -> None:
    import os

    from sil.runner import _caller_process_kept

    policy, cores = os.sched_getscheduler(0), os.sched_getaffinity(0)
    with _caller_process_kept(lambda *_: None):
        os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))  # as a pipelined run does
        os.sched_setaffinity(0, {min(cores)})
    assert os.sched_getscheduler(0) == policy and os.sched_getaffinity(0) == cores


def test_chain_nodes_run_batch_only_when_they_share_a_reserved_core() -> None:
    assert cpu_affinity.chain_policy_batch("sim_node", 1)
    assert cpu_affinity.chain_policy_batch("acs_node", 0)
    assert not cpu_affinity.chain_policy_batch("ground_node", 1)
    assert not cpu_affinity.chain_policy_batch("sim_node", None)  # placement off: the OS decides


def test_child_setup_applies_sched_batch_in_the_child() -> None:
    """The preexec function runs in the child: affinity and SCHED_BATCH are the child's, not ours."""
    import os
    import subprocess
    import sys

    core = sorted(os.sched_getaffinity(0))[0]
    out = subprocess.run(
        [sys.executable, "-c", "import os; print(os.sched_getscheduler(0), sorted(os.sched_getaffinity(0)))"],
        preexec_fn=cpu_affinity.child_setup({core}, batch=True),
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split(maxsplit=1)
    assert int(out[0]) == os.SCHED_BATCH
    assert out[1].strip() == str([core])
    assert os.sched_getscheduler(0) == os.SCHED_OTHER
