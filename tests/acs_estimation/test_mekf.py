"""MEKF with the real sensor suite on the stand-in rigid spinner (0.1 rad/s): consistency and accuracy.

Time-averaged NEES/NIS (Bar-Shalom): the mean over N samples of a chi2(d) quantity is tested against the
two-sided 95 % bounds chi2(N d)/N. NEES is sampled every 10 s (the attitude/bias error is correlated over
several seconds: consecutive 0.1 s samples are not independent) and averaged over three seeds. NEES here
is the filter's own: tracker frame, filter covariance (harness.py); against hub truth with the published
covariance: test_alignment_consider.py (an ensemble of seeds, the alignment being one draw per run).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.acs_estimation.harness import nees, run

# one worker computes the module fixture once (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("mekf_runs")

ARCSEC = math.pi / 180.0 / 3600.0
SEEDS = (1, 2, 3)
DUR = 450.0
WIN = (150.0, 450.0)


def bounds(n: int, dof: int) -> tuple[float, float]:
    from scipy.stats import chi2  # here, not at collection: scipy.stats takes seconds to import

    return chi2.ppf(0.025, n * dof) / n, chi2.ppf(0.975, n * dof) / n


@pytest.fixture(scope="module")
def runs():
    return [run(DUR, seed=s, timed=(s == 1)) for s in SEEDS]


def _window(r, t0: float, t1: float, every: int = 100):
    t, v, e, P = r.arrays()
    idx = np.nonzero(v & (t >= t0) & (t < t1))[0][::every]
    return e[idx], P[idx]


def test_nees_6dof_inside_95pct(runs) -> None:
    vals = []
    for r in runs:
        e, P = _window(r, *WIN)
        vals.append(nees(e, P))
    x = np.concatenate(vals)
    lo, hi = bounds(len(x), 6)
    print(f"NEES6 mean {x.mean():.2f} over {len(x)} samples, 95% bounds [{lo:.2f}, {hi:.2f}]")
    assert lo <= x.mean() <= hi


@pytest.mark.parametrize("kind", ["star_tracker"])
def test_nis_inside_95pct(runs, kind) -> None:
    for r in runs:
        x = np.array([n for (t, k, n, ok) in r.est.nis_log if k == kind and WIN[0] * 1e9 <= t < WIN[1] * 1e9])
        lo, hi = bounds(len(x), 3)
        print(f"{kind} NIS mean {x.mean():.2f} over {len(x)}, 95% bounds [{lo:.2f}, {hi:.2f}]")
        assert lo <= x.mean() <= hi


def test_attitude_within_3_sigma_of_star_tracker(runs) -> None:
    st = runs[0].suite.models["star_tracker"]
    g = st.smear_factor(np.array([0.0, 0.0, 0.1]))
    sig = st.sigma_s * g  # 42" cross, 283" about the boresight at 0.1 rad/s
    for r in runs:
        e, _ = _window(r, 100.0, DUR, every=1)
        worst = np.abs(e[:, 0:3]).max(axis=0)
        rms = np.sqrt((e[:, 0:3] ** 2).mean(axis=0))
        print(f"attitude error rms {rms / ARCSEC} max {worst / ARCSEC} arcsec; ST 1 sigma {sig / ARCSEC}")
        assert np.all(worst < 3.0 * sig)
        # against hub truth: the tracker-frame error plus this vehicle's alignment residual (drawn)
        raw = np.array(r.err_raw)[np.array(r.t) >= 100.0]
        delta = float(np.linalg.norm(r.suite.models["star_tracker"].theta_mis))
        assert raw.max() <= np.linalg.norm(e[:, 0:3], axis=1).max() + delta + 1e-9


def test_gyro_bias_converges(runs) -> None:
    for r in runs:
        t, v, e, P = r.arrays()
        e0 = np.linalg.norm(e[np.argmax(v), 3:6])
        late = np.abs(e[t >= 300.0, 3:6]).max()
        print(f"bias error at init {e0:.2e} rad/s, max after 300 s {late:.2e} rad/s")
        assert e0 > 5e-5 and late < 0.1 * e0
        assert np.all(np.sqrt(np.diagonal(P[-1])[3:6]) < 3e-6)


def test_step_time_budget(runs) -> None:
    w = np.array(runs[0].step_wall_s) * 1e3
    print(
        f"estimator step (all messages of a 0.1 s step): median {np.median(w):.3f} ms, p99 "
        f"{np.percentile(w, 99):.3f} ms"
    )
    assert np.median(w) < 5.0
    assert runs[0].est.reset_count == 0
