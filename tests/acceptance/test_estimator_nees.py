"""Attitude NEES against the hub's TRUE attitude through the whole graph (issue 13 item 4).

The published attitude covariance includes the consider covariance of the star tracker's alignment
residual δ (docs/estimator.md, tracker alignment). δ is one draw per vehicle (sensors.yaml
`star_tracker.misalignment_std_rad`, from the seed), so one run's time-averaged NEES is dominated by
δᵀ(P + σ_a² I)⁻¹δ, about one chi2(3)-like draw, whatever its length: a 4000 s run of one seed cannot
test the mean. The check is an ensemble of vehicles (seeds) over a short window of the maneuver
(membrane plant, every node in lockstep), NEES from 100 s (sil.analysis.NEES_SETTLE_S) to the end.

Bounds: each seed's time mean is at most as variable as one chi2(3) sample (the δ part is one draw, the
filter part averages down), so the mean over S seeds is tested against the two-sided 95 % quantiles of
chi2(3S)/S: conservative (wide), not tuned.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.integration.helpers import ROOT, sil_run

pytestmark = [pytest.mark.ros, pytest.mark.acceptance]

SEEDS = tuple(range(1, 9))  # 8 vehicles
DURATION_S = 300.0  # maneuver from 70 s; NEES over 100-300 s


@pytest.mark.timeout(3600)
def test_attitude_nees_against_hub_truth_over_seeds(tmp_path: Path, ros_domain: int) -> None:
    from scipy.stats import chi2

    means = []
    for s in SEEDS:
        rc, output, summ = sil_run(
            tmp_path / f"s{s}",
            ros_domain,
            f"duration_s={DURATION_S}",
            f"seed={s}",
            scenario=ROOT / "scenarios" / "maneuver_10deg.yaml",
            timeout=1500,
        )
        assert rc == 0, output
        assert summ["fdir_events"] == 0 and summ["estimator_attitude_nees_samples"] > 1900
        means.append(summ["estimator_attitude_nees_mean"])
    m = float(np.mean(means))
    n = len(means)
    lo, hi = chi2.ppf(0.025, 3 * n) / n, chi2.ppf(0.975, 3 * n) / n
    print(f"per-seed NEES3 means {np.round(means, 2).tolist()}; mean {m:.2f}, 95% [{lo:.2f}, {hi:.2f}]")
    assert lo <= m <= hi
