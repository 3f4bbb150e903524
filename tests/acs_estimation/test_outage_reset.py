"""Star-tracker outage ridden through on magnetometer + gyro; divergence detection and reset."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from tests.acs_estimation.harness import Run, nees, run

ARCSEC = math.pi / 180.0 / 3600.0


@pytest.fixture(scope="module")
def outage() -> Run:
    return run(1250.0, faults=[{"t": 300.0, "sensor": "star_tracker", "fault": "off", "duration_s": 600.0}])


def _outage_stats(r: Run) -> tuple[np.ndarray, np.ndarray]:
    """Attitude NEES (3 dof, tracker frame, every 10 s) and magnetometer NIS over the outage."""
    t, _v, e, P = r.arrays()
    idx = np.nonzero((t >= 310.0) & (t < 900.0))[0][::100]
    mag = np.array([n for (tt, k, n, ok) in r.est.nis_log if k == "magnetometer" and 310e9 <= tt < 900e9])
    return nees(e[idx], P[idx], slice(0, 3)), mag


def _bounds(n: int) -> tuple[float, float]:
    return round(float(chi2.ppf(0.025, 3 * n) / n), 3), round(float(chi2.ppf(0.975, 3 * n) / n), 3)


def test_600s_star_tracker_outage(outage: Run) -> None:
    r = outage
    t, v, e, P = r.arrays()
    assert v[t > 10].all() and r.est.reset_count == 0
    out = (t >= 310.0) & (t < 900.0)
    err = np.linalg.norm(e[out, 0:3], axis=1)
    print(
        f"outage: max attitude error {err.max() / ARCSEC:.0f} arcsec, final 1 sigma "
        f"{np.sqrt(np.diag(P[out][-1])[0:3]) / ARCSEC}"
    )
    assert err.max() < 0.1 * math.pi / 180.0  # bounded: < 0.1 deg over 600 s
    x, mag = _outage_stats(r)
    print(f"outage attitude NEES mean {x.mean():.2f} (N={len(x)}, 95% {_bounds(len(x))})")
    print(f"outage magnetometer NIS mean {mag.mean():.3f} over {len(mag)} (3 dof; 95% {_bounds(len(mag))})")
    assert len(mag) > 5000
    assert x.mean() <= _bounds(len(x))[1] and mag.mean() <= _bounds(len(mag))[1]  # not optimistic
    after = t >= 1000.0
    assert np.abs(e[after, 0:2]).max() < 100 * ARCSEC and np.abs(e[after, 2]).max() < 600 * ARCSEC


@pytest.mark.xfail(
    strict=True,
    reason="conservative in backup (known, not tuned away): magnetometer_sigma_t 2.5e-7 T is the white "
    "equivalent of the correlated calibration residual measured on the i = 0 noon blind spell; on this "
    "i = 99.5 deg stand-in spinner the outage attitude NEES is 1.52 (95% lower 2.41, N = 59) and the "
    "magnetometer NIS 0.19",
)
def test_600s_star_tracker_outage_not_conservative(outage: Run) -> None:
    """The lower halves of the two-sided bounds of the outage NEES and magnetometer NIS."""
    x, mag = _outage_stats(outage)
    assert x.mean() >= _bounds(len(x))[0] and mag.mean() >= _bounds(len(mag))[0]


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


def test_after_a_large_tracker_frame_error_the_filter_recovers_the_true_frame() -> None:
    """A 10 deg frame error about x for 100 s: the spin (0.1 rad/s about z) seen through the wrong frame
    looks like a rate error of 1.7e-2 rad/s, 85 bias prior sigmas. The filter diverges and resets while
    it lasts; its resets must not keep that "bias" (reset_calibration_gate_sigma), or it would diverge
    after the tracker is right again (the graph finding of docs/faults.md)."""
    fault = {"t": 100.0, "sensor": "star_tracker", "fault": "bias_step", "value": [0.17453, 0.0, 0.0]}
    r = run(400.0, faults=[fault | {"duration_s": 100.0}])
    t, v, e, _P = r.arrays()
    assert r.est.reset_count >= 1
    assert any("prior sigmas off: not kept" in text for _, text in r.est.events)
    resets = [tt * 1e-9 for tt, text in r.est.events if text.startswith("estimator diverged")]
    assert max(resets) < 230.0  # none once the tracker is right again (200 s) and the filter settled
    assert v[t > 260.0].all()
    assert np.abs(e[t > 300.0, 0:3]).max() < 100 * ARCSEC
    prior = 5.0 * float(r.est.params["initial_bias_sigma_radps"])
    assert np.abs(r.est.gyro_bias).max() < prior


def test_a_magnetometer_spike_is_rejected_by_the_field_magnitude_check() -> None:
    """One 3e-5 T sample (more than the field itself; after the 60 s GPS warm start, so the position
    is known): rejected, so the magnetometer calibration the
    filter learns against the tracker stays as without the spike; unchecked, it would learn it."""
    spike = {"t": 62.0, "sensor": "magnetometer", "fault": "spike", "value": [3.0e-5, 0.0, 0.0]}
    gated = run(70.0, faults=[spike])
    clean = run(70.0)
    unchecked = run(70.0, faults=[spike], est_params={"magnetometer_magnitude_gate_t": 0.0})
    assert gated.est.magnetometer_rejections == 1 and clean.est.magnetometer_rejections == 0
    assert unchecked.est.magnetometer_rejections == 0
    shift_gated = np.linalg.norm(gated.est.mag_cal.bias - clean.est.mag_cal.bias)
    shift_unchecked = np.linalg.norm(unchecked.est.mag_cal.bias - clean.est.mag_cal.bias)
    print(f"calibration shift by the spike: {shift_gated:.3g} T checked, {shift_unchecked:.3g} T unchecked")
    assert shift_gated < 0.1 * shift_unchecked
