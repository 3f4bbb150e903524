"""Issue 4: NOMINAL Earth pointing at i = 0, the zenith star tracker Sun-blinded ~1050 s near local noon.

Kinematic Earth-pointing spinner (harness.EarthPointingTruth: spin axis on nadir, 0.1 rad/s, NOMINAL
feed-forward MTQ 490 A m^2 / loops 2.2 A, whose field the magnetometer sees and the flight software
compensates) -> real SensorSuite (sensors.yaml) -> AttitudeEstimator, with the FDIR of acs.yaml run on
its outputs. The field (dipole, i = 0) stays on the orbit normal, perpendicular to the spin axis: the
rotation about it is observable from the gyro only over the blind spell.

Before the fix (gyro samples propagated as interval means, magnetometer bias learned in backup, 1e-6 T
white magnetometer sigma): error 930 arcsec at the end of the blind spell with a 1-sigma of 150 arcsec,
8 gated-out tracker solutions on its return, divergence, FDIR -> SAFE.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from acs_node.estimation.mekf import quat_exp, quat_mul
from membrane_sil import quaternion as Q
from tests.acs_estimation.harness import EarthPointingTruth, nees, run

# one worker computes the module fixture once (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("noon_blind_spell_runs")

ARCSEC = math.pi / 180.0 / 3600.0
ST_SIGMA = np.array([42.0, 42.0, 283.0]) * ARCSEC  # tracker 1 sigma at 0.1 rad/s (smear), body x, y, z


def _blind(r) -> tuple[float, float]:
    t, st = np.array(r.t), np.array(r.st_valid)
    off = np.nonzero(~st & (t > 10.0))[0]
    return float(t[off[0]]), float(t[off[-1]])


@pytest.fixture(scope="module")
def noon():
    return run(2000.0, seed=1, truth=EarthPointingTruth(blind_start_s=700.0))


def test_blind_spell_ridden_through_consistently(noon) -> None:
    r = noon
    t, v, e, P = r.arrays()
    t0, t1 = _blind(r)
    print(f"tracker blind {t0:.0f}-{t1:.0f} s; events {list(r.est.events)}; FDIR {r.fdir_events}")
    assert t1 - t0 >= 1000.0
    assert v[t > 10.0].all() and r.est.reset_count == 0 and not r.fdir_events
    sel = np.nonzero((t > t0 + 10.0) & (t <= t1))[0]
    x = nees(e[sel], P[sel], slice(0, 3))
    err = np.linalg.norm(e[sel, 0:3], axis=1)
    sig = np.sqrt(np.einsum("nii->ni", P[sel][:, 0:3, 0:3]))
    # every sample: attitude NEES (3 dof) below the chi2(3) 0.999 quantile (16.3)
    print(
        f"backup: max error {err.max() / ARCSEC:.0f} arcsec, "
        f"max |e_i|/sigma_i {(np.abs(e[sel, 0:3]) / sig).max():.2f}, "
        f"NEES3 max {x.max():.1f}, final 1 sigma {sig[-1] / ARCSEC} arcsec"
    )
    assert x.max() < chi2.ppf(0.999, 3)
    # time average: samples every 100 s (~ the error's correlation time over the outage, N ~ 10) against
    # the two-sided 95 % bounds chi2(3N)/N
    xs = x[::1000]
    lo, hi = chi2.ppf(0.025, 3 * len(xs)) / len(xs), chi2.ppf(0.975, 3 * len(xs)) / len(xs)
    print(
        f"backup NEES3 mean {xs.mean():.2f} (N={len(xs)}, 95% [{lo:.2f}, {hi:.2f}]); "
        f"mean every 1 s {x[::10].mean():.2f}"
    )
    assert lo <= xs.mean() <= hi
    assert err.max() < 600.0 * ARCSEC  # was 930 arcsec


def test_tracker_return_reconverges(noon) -> None:
    r = noon
    t, _v, e, _P = r.arrays()
    _t0, t1 = _blind(r)
    st = [(tt * 1e-9, ok) for (tt, k, _n, ok) in r.est.nis_log if k == "star_tracker" and tt * 1e-9 > t1]
    assert st[0][1], "the first returning tracker solution is inside the gate"
    after = t > t1 + 5.0
    worst = np.abs(e[after, 0:3]).max(axis=0)
    print(
        f"after return (+5 s): max error {worst / ARCSEC} arcsec; "
        f"limit 3 x tracker 1 sigma {3 * ST_SIGMA / ARCSEC}"
    )
    assert np.all(worst < 3.0 * ST_SIGMA)


def test_magnetometer_calibration_learned(noon) -> None:
    """The misalignment/scale columns the spin excites (field in the body x-y plane) are learned."""
    r = noon
    m = r.suite.models["magnetometer"]
    q_mis = r.suite.models["star_tracker"].q_mis  # calibration is relative to the tracker frame
    true = m.lin.matrix @ Q.to_matrix(q_mis)
    est = r.est.mag_cal.matrix
    err = np.abs(est[:, 0:2] - true[:, 0:2])
    print(f"E error (x, y columns) {err.max():.1e} of {np.abs(true[:, 0:2] - np.eye(3)[:, 0:2]).max():.1e}")
    assert err.max() < 3e-4
    np.testing.assert_allclose(r.est.mag_cal.bias, m.hard_iron + m.b_rw, atol=1.5e-8)


def test_returning_tracker_reinitialises_instead_of_diverging() -> None:
    """A wrong estimate at the tracker's return (0.5 deg about the unobservable orbit normal, injected in
    the blind spell): consistent gated-out solutions re-initialise the attitude; no reset, no FDIR."""
    truth = EarthPointingTruth(blind_start_s=300.0)

    def kick(k: int, _t: float, est, _suite) -> None:
        if k == 9000:
            dq = quat_exp(Q.rotate_inverse(est.filter.q, np.array([0.0, 0.0, math.radians(0.5)])))
            est.filter.q = quat_mul(est.filter.q, dq)
            for ev in est._events:
                ev.before.q = quat_mul(ev.before.q, dq)

    r = run(1450.0, seed=2, truth=truth, hook=kick)
    t, v, e, _P = r.arrays()
    _t0, t1 = _blind(r)
    print(f"events {list(r.est.events)}; FDIR {r.fdir_events}")
    assert r.est.reacquisitions == 1 and r.est.reset_count == 0 and not r.fdir_events
    assert "re-acquired" in r.est.last_event and v[t > 10.0].all()
    assert np.all(np.abs(e[t > t1 + 10.0, 0:3]).max(axis=0) < 3.0 * ST_SIGMA)
