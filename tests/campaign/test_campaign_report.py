"""The campaign report from a table of rows (no runs): verdict, dispersions, percentiles, the figures,
and the failed runs listed first with links to their folders."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sil.campaign_report import write_report
from sil.criteria import parse_criteria, percentile_table, verdict


def test_report_lists_failed_runs_first_with_their_figures(tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    crit = parse_criteria(
        {
            "checks": ["pointing_error_final_deg <= 0.1", "convergence_time_s <= 4000"],
            "success_probability": 0.95,
            "confidence": 0.95,
        }
    )
    rows = []
    for seed in range(1, 31):
        tilt = 10.0 + rng.normal()
        summary = {
            "pointing_error_final_deg": 0.2 if seed == 7 else 0.05 + 0.01 * rng.normal(),
            "convergence_time_s": None if seed == 7 else 3600.0 + 100.0 * (tilt - 10.0),
            "real_time_factor": 3.0,
            "exit_status": "completed",
        }
        failed = crit.failed_checks(summary)
        rows.append(
            {
                "seed": seed,
                "initial.tilt_deg": tilt,
                "knowledge.hub_inertia_fraction": list(rng.normal(0, 0.04, 3)),
                **summary,
                "criteria_met": not failed,
                "failed_checks": failed,
                "run_dir": str(tmp_path / "runs" / f"seed_{seed:04d}"),
            }
        )
    v = verdict(crit, rows)
    result = {
        "scenario": "synthetic",
        "campaign_sha256": "ab" * 32,
        "runs": len(rows),
        "wall_time_s": 10.0,
        "runs_per_hour": 3.0,
        "workers": 2,
        "verdict": v.as_dict(),
        "percentiles": percentile_table(rows),
        "dispersions": {
            "initial.tilt_deg": {"dist": "normal", "sigma": 1.0},
            "knowledge.hub_inertia_fraction": {"dist": "normal", "sigma": 0.04},
        },
    }
    page = write_report(tmp_path, rows, result, crit)
    text = page.read_text()
    assert "FAIL: 29/30 runs meet every criterion" in text
    assert text.index("<td>7</td>") < text.index("Every run")  # the failed seed is listed
    assert "runs/seed_0007" in text and "convergence_time_s &lt;= 4000" in text
    for png in ("histograms.png", "inputs_convergence_time_s.png", "inputs_pointing_error_final_deg.png"):
        assert (tmp_path / "report" / png).stat().st_size > 5000
    assert "knowledge.hub_inertia_fraction" in text and "p95" in text
