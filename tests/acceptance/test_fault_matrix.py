"""The fault matrix through the whole graph (issue 16): every `scenarios/fault_*.yaml` on the membrane
plant, each one `sil run`, its row tabulated by `sil faults` (sil/faults.py) and asserted: who detected
the fault and how fast, the mode that followed, the ground commands refused, the recovery, how the run
ended and that the bag is readable. ~13 min for all on two cores.

MEMBRANE_SIL_FAULT_RUNS=DIR asserts on the runs of an earlier `sil faults --out DIR` instead of running
them again (the same rows; what docs/faults.md shows).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

from sil.analysis import load_run
from sil.faults import tabulate
from tests.integration.helpers import ROOT, sil_run

pytestmark = [pytest.mark.ros, pytest.mark.acceptance]

# scenario -> (detector, latency bounds s, mode after, refused, recovery prefix, FDIR events, exit status)
EXPECTED: dict[str, dict[str, Any]] = {
    "fault_star_tracker_off": dict(
        by="FDIR fault: star_tracker",
        latency=(1199.0, 1202.0),
        mode="SAFE",
        refused=1,
        recovery="NOMINAL at 1750 s",
        exit="completed",
    ),
    "fault_tracker_bias_step": dict(
        by="FDIR fault: estimator",
        latency=(0.0, 5.0),
        mode="SAFE",
        refused=1,
        recovery="NOMINAL at 1100 s",
        exit="completed",
    ),
    "fault_gyro_stuck": dict(
        by="FDIR fault: gyro_stuck",
        latency=(4.0, 5.5),
        mode="SAFE",
        refused=1,
        recovery="NOMINAL at 700 s",
        exit="completed",
    ),
    "fault_magnetometer_spike": dict(
        by="FDIR warning: magnetometer",
        latency=(0.0, 0.25),
        mode="NOMINAL",
        refused=0,
        recovery="not needed",
        exit="completed",
        events=0,
    ),
    "fault_magnetometer_bias": dict(
        by="FDIR fault: attitude_check",
        latency=(1.0, 60.0),
        mode="SAFE",
        refused=1,
        recovery="NOMINAL at 650 s",
        exit="completed",
    ),
    "fault_mtq_stuck": dict(
        by="FDIR fault: mtq",
        latency=(0.0, 1.0),
        mode="SAFE",
        refused=2,
        recovery="NOMINAL at 1050 s",
        exit="completed",
    ),
    "fault_loop_open": dict(
        by="FDIR fault: loop",
        latency=(0.0, 1.0),
        mode="SAFE",
        refused=0,
        recovery="NOMINAL at 800 s",
        exit="completed",
        events=2,
    ),
    "fault_gps_loss": dict(
        by="FDIR warning: gps",
        latency=(59.0, 62.0),
        mode="NOMINAL",
        refused=0,
        recovery="not needed",
        exit="completed",
        events=0,
    ),
    "fault_node_killed": dict(
        by="sil run: the node's exit",
        latency=(0.0, 0.0),  # it lands at an exact step (docs/faults.md, "Graph faults")
        mode=None,
        refused=0,
        recovery="—",
        exit="node_crashed: acs_node killed by SIGKILL (see logs/acs_node.log)",
    ),
    "fault_node_stall": dict(
        by="sim_node: lockstep timeout (10 s wall)",
        latency=(0.0, 0.15),  # the first step on a held command: 300.0 s, pipelined 300.1 s
        mode=None,
        refused=0,
        recovery="—",
        exit="completed_with_lockstep_misses",
    ),
}
SCENARIOS = sorted(p.stem for p in (ROOT / "scenarios").glob("fault_*.yaml"))


def test_every_fault_scenario_has_its_expected_row() -> None:
    assert SCENARIOS == sorted(EXPECTED)


def _detectors(detected_by: str) -> set[str]:
    """The monitors of a detection ("FDIR fault: estimator, gyro_stuck" -> {estimator, gyro_stuck}).
    The expected one must be among them: another may trip in the same 0.1 s step. The stuck gyro's
    monitor trips at 304.8 s, and on some CPUs the estimator's NIS crosses its threshold in that step
    too (seen on a Zen 3 guest, the code before and after the sensor frame alike; the row's other
    columns unchanged but the response text and the ground's refusal, which is not compared)."""
    head, _, tail = detected_by.partition(": ")
    return {m.strip() for m in tail.split(",")} if tail else {head}


@pytest.mark.timeout(2400)
@pytest.mark.parametrize("name", SCENARIOS)
def test_fault_matrix_row(name: str, tmp_path: Path, ros_domain: int) -> None:
    reuse = os.environ.get("MEMBRANE_SIL_FAULT_RUNS")
    if reuse:
        run = Path(reuse) / name
    else:
        run = tmp_path / name
        sil_run(run, ros_domain, scenario=ROOT / "scenarios" / f"{name}.yaml", timeout=2300, report=True)
    row = tabulate(run)
    want = EXPECTED[name]
    print(row)
    assert (
        _detectors(row.detected_by) >= _detectors(want["by"])
        and row.detected_by.split(":")[0] == (want["by"].split(":")[0])
    ), row.detected_by
    assert row.latency_s is not None and want["latency"][0] <= row.latency_s <= want["latency"][1]
    if want["mode"] is not None:
        assert row.response.startswith(want["mode"])
    assert row.commands_refused == want["refused"]
    assert row.recovery.startswith(want["recovery"])
    if "events" in want:
        assert row.fdir_events == want["events"]
    assert row.exit_status == want["exit"]
    if want["mode"] == "NOMINAL":  # a warning only: the mode was never left
        assert row.final_mode == "NOMINAL"
    data = load_run(run / "bag")  # the bag is closed and readable, also after a killed node
    assert len(data.truth_t) > 1000 and len(data.status_t) > 1000
