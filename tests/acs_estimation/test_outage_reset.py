"""Star-tracker outage ridden through on magnetometer + gyro; divergence detection and reset."""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import chi2

from tests.acs_estimation.harness import nees, run

ARCSEC = math.pi / 180.0 / 3600.0


def test_600s_star_tracker_outage() -> None:
    r = run(1250.0, faults=[{"t": 300.0, "sensor": "star_tracker", "fault": "off", "duration_s": 600.0}])
    t, v, e, P = r.arrays()
    assert v[t > 10].all() and r.est.reset_count == 0
    out = (t >= 310.0) & (t < 900.0)
    err = np.linalg.norm(e[out, 0:3], axis=1)
    print(
        f"outage: max attitude error {err.max() / ARCSEC:.0f} arcsec, final 1 sigma "
        f"{np.sqrt(np.diag(P[out][-1])[0:3]) / ARCSEC}"
    )
    assert err.max() < 0.1 * math.pi / 180.0  # bounded: < 0.1 deg over 600 s
    idx = np.nonzero(out)[0][::100]
    x = nees(e[idx], P[idx], slice(0, 3))
    hi = chi2.ppf(0.975, len(x) * 3) / len(x)
    print(f"outage attitude NEES mean {x.mean():.2f} (N={len(x)}, 95% upper {hi:.2f})")
    assert x.mean() < hi
    mag = np.array([n for (tt, k, n, ok) in r.est.nis_log if k == "magnetometer" and 310e9 <= tt < 900e9])
    print(f"outage magnetometer NIS mean {mag.mean():.3f} over {len(mag)} (3 dof; conservative sigma)")
    assert len(mag) > 5000 and mag.mean() < chi2.ppf(0.975, 3 * len(mag)) / len(mag)
    after = t >= 1000.0
    assert np.abs(e[after, 0:2]).max() < 100 * ARCSEC and np.abs(e[after, 2]).max() < 600 * ARCSEC


def _corrupt(k: int, t: float, est, suite) -> None:
    if k == 1500:  # 150 s: kick the estimate by 1 deg about x
        from acs_node.estimation.mekf import quat_exp, quat_mul

        kick = quat_exp(np.array([math.radians(1.0), 0.0, 0.0]))
        est.filter.q = quat_mul(est.filter.q, kick)
        for ev in est._events:  # also the replay history, or the next late quaternion undoes the kick
            ev.before.q = quat_mul(ev.before.q, kick)


def test_bad_state_detected_and_reset() -> None:
    r = run(200.0, hook=_corrupt)
    t, v, e, _P = r.arrays()
    assert r.est.reset_count == 1
    assert not v[(t > 150.0) & (t < 156.0)].all()  # invalid while waiting for the next quaternion
    assert v[t > 160.0].all()
    assert np.abs(e[t > 170.0, 0:2]).max() < 100 * ARCSEC


def test_star_tracker_bias_step_resets_to_new_frame() -> None:
    step = [0.0, 0.01, 0.0]  # rad
    r = run(200.0, faults=[{"t": 100.0, "sensor": "star_tracker", "fault": "bias_step", "value": step}])
    t, v, e, _P = r.arrays()
    assert r.est.reset_count == 1
    # after the reset the filter follows the (stepped) tracker frame: e = true - est ~ -step
    late = e[t > 150.0, 0:3]
    assert np.abs(late.mean(axis=0)[1] + 0.01) < 5e-4 and v[t > 150.0].all()
