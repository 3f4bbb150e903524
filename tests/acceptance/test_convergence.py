"""Acceptance through the whole graph (issue 4/6): the sensors and the filter in the loop, the
thesis plant, realistic actuator limits. Long: gated by MEMBRANE_SIL_SLOW=1 until the graph runs
fast enough for CI (the 4000 s maneuver takes about 12 min at the present ~5x real time).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.integration.helpers import ROOT, sil_run

pytestmark = [
    pytest.mark.ros,
    pytest.mark.slow,
    pytest.mark.skipif(
        os.environ.get("MEMBRANE_SIL_SLOW") != "1", reason="long runs: set MEMBRANE_SIL_SLOW=1"
    ),
]


def test_maneuver_from_10deg_converges(tmp_path: Path, ros_domain: int) -> None:
    rc, output, s = sil_run(
        tmp_path / "m", ros_domain, scenario=ROOT / "scenarios" / "maneuver_10deg.yaml", timeout=3600
    )
    assert rc == 0, output
    assert s["pointing_error_final_deg"] < 0.1
    assert s["convergence_time_s"] is not None and s["convergence_time_s"] <= 4000.0
    assert s["corner_displacement_max_m"] < 0.015 * 15.0
    assert s["lockstep_misses"] == 0


def test_nominal_equatorial_keeps_nadir_over_one_orbit(tmp_path: Path, ros_domain: int) -> None:
    rc, output, s = sil_run(
        tmp_path / "n", ros_domain, scenario=ROOT / "scenarios" / "earth_pointing_eq.yaml", timeout=5400
    )
    assert rc == 0, output
    assert s["pointing_error_max_deg"] < 0.5
    assert s["corner_displacement_max_m"] < 0.015 * 15.0
