"""Published attitude covariance against the hub's TRUE attitude: the tracker alignment as a consider term.

The filter estimates the star tracker's frame; the tracker's residual mounting error δ (drawn per seed,
sensors.yaml `star_tracker.misalignment_std_rad` = σ_a) is unobservable with one attitude sensor, so the
published covariance adds G σ_a² I Gᵀ (docs/estimator.md). δ is constant over a run: one run's
time-averaged NEES is dominated by δᵀ(P + σ_a² I)⁻¹δ, about one chi2(3) draw. Consistency is therefore
tested over an ensemble of seeds (vehicles): each seed's time mean (samples every 10 s from 100 s) is at
most as variable as one chi2(3) sample, so the mean of S seeds is tested against the two-sided 95 %
quantiles of chi2(3S)/S (conservative).
"""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.estimation import AttitudeEstimator
from acs_node.estimation.mekf import skew
from tests.acs_estimation.harness import nees, run

pytestmark = pytest.mark.xdist_group("alignment_runs")

SEEDS = tuple(range(1, 17))  # 16 vehicles
DUR = 300.0
T0 = 100.0


def bounds(n: int, dof: int) -> tuple[float, float]:
    from scipy.stats import chi2

    return chi2.ppf(0.025, n * dof) / n, chi2.ppf(0.975, n * dof) / n


def test_published_covariance_adds_the_alignment_consider_term() -> None:
    est = AttitudeEstimator()
    sig = float(est.params["star_tracker_alignment_sigma_rad"][0])  # vehicle.yaml's stated sigma
    assert sig > 0 and est.params["star_tracker_alignment_sigma_rad"] == [sig] * 3
    q = np.array([0.0, 0.0, 0.0, 1.0])
    est.gyro(0, [1e-3, -2e-3, 0.1])
    est.star_tracker(0, q, True, np.array([4e-5, 4e-5, 3e-4]))
    est.gyro(100_000_000, [1e-3, -2e-3, 0.1])
    G = np.vstack([-np.eye(3), skew(est.rate_body)])
    np.testing.assert_allclose(est.covariance - est.tracker_frame_covariance, sig**2 * G @ G.T, atol=1e-24)
    off = AttitudeEstimator({"star_tracker_alignment_sigma_rad": 0.0})
    assert np.array_equal(off.covariance, off.tracker_frame_covariance)


@pytest.fixture(scope="module")
def ensemble():
    return [run(DUR, seed=s) for s in SEEDS]


def _check_over_seeds(runs, body: bool, dof: int, label: str) -> np.ndarray:
    """Each seed's time-mean NEES (samples every 10 s from T0); their mean inside chi2(dof S)/S, 95 %."""
    x = []
    for r in runs:
        t, v, e, P = r.body_arrays() if body else r.arrays()
        idx = np.nonzero(v & (t >= T0))[0][::100]
        x.append(nees(e[idx], P[idx], slice(0, dof)).mean())
    lo, hi = bounds(len(x), dof)
    print(
        f"{label} NEES{dof} per seed {np.round(x, 2).tolist()}; mean {np.mean(x):.2f}, "
        f"95% [{lo:.2f}, {hi:.2f}]"
    )
    assert lo <= np.mean(x) <= hi
    return np.array(x)


@pytest.mark.timeout(3600)  # the fixture: 16 runs of 300 s (~4 min unloaded)
def test_attitude_nees_against_hub_truth_over_seeds(ensemble) -> None:
    th = np.array([r.suite.models["star_tracker"].theta_mis for r in ensemble])
    print(f"drawn |delta| rms {np.sqrt((th**2).sum(axis=1).mean()) * 206264.8:.1f} arcsec")
    _check_over_seeds(ensemble, True, 3, "hub-truth")


@pytest.mark.timeout(3600)
def test_nees6_against_hub_truth_over_seeds(ensemble) -> None:
    """Attitude and the body-frame effective bias: the alignment also moves the rate by ω × δ."""
    _check_over_seeds(ensemble, True, 6, "hub-truth")


@pytest.mark.timeout(3600)
def test_tracker_frame_nees_over_seeds(ensemble) -> None:
    """The filter's own covariance against the frame it estimates (no alignment in it)."""
    _check_over_seeds(ensemble, False, 3, "tracker-frame")
