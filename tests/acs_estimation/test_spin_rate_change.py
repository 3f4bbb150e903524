"""Issue 5: NOMINAL at i = 10 deg, the spin rate changing under control (0.097 -> 0.167 rad/s).

Full-graph run (scenarios/earth_pointing_10deg.yaml): the tracker valid all the time, yet the roll error
grew to ~110 arcsec (1-sigma ~30) and the windowed tracker NIS declared a divergence at t = 2830 s
(FDIR -> SAFE). Cause: the gyro's triad misalignment and z scale factor make a rate error M ω; with the
spin rate changing by 0.07 rad/s the recorded gyro error changed by (32, 67, 8) µrad/s in ~1000 s
(slope ≈ (0.5, 1.1, 0.13)e-3 per rad/s of ω_z), a bias ramp of up to 7e-8 rad/s² that the bias random
walk (σ_u = 3e-8 rad/s^1.5, ~1e-6 rad/s per 1000 s) cannot follow. The fix estimates k = M[:, 2] (the
spin-rate coefficient, 3 states).

Here: the kinematic Earth-pointing spinner (harness.EarthPointingTruth, i = 10 deg, no blind spell in the
run) with the spin rate ramped 0.10 -> 0.17 rad/s over 1000 s, real SensorSuite, FDIR of acs.yaml.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.stats import chi2

from membrane_sil import quaternion as Q
from sim_node.standin_plant import dipole_field_eci
from tests.acs_estimation.harness import EarthPointingTruth, EarthTruth, Run, nees, run

# one worker computes the module fixture once (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("spin_rate_change_runs")

ARCSEC = math.pi / 180.0 / 3600.0
T_RAMP, RAMP_S, W0, W1 = 300.0, 1000.0, 0.10, 0.17  # s, s, rad/s, rad/s (the full-graph run's range)


class SpinRampTruth(EarthPointingTruth):
    """EarthPointingTruth with ω_s(t): W0 until T_RAMP, linear to W1 over RAMP_S, then W1.

    q(t) = C_lvlh(t) ⊗ exp(φ(t) ẑ), φ = ∫ω_s dt,  ω_body = ω_s ẑ + n_o Rz(−φ) x̂.
    """

    def __init__(self) -> None:
        super().__init__(inclination_deg=10.0, blind_start_s=4000.0, spin_radps=W0)

    def _spin(self, t: float) -> tuple[float, float]:
        """(ω_s, φ) at t."""
        a = (W1 - W0) / RAMP_S
        if t <= T_RAMP:
            return W0, W0 * t
        if t <= T_RAMP + RAMP_S:
            d = t - T_RAMP
            return W0 + a * d, W0 * t + 0.5 * a * d * d
        return W1, W0 * t + 0.5 * a * RAMP_S**2 + (W1 - W0) * (t - T_RAMP - RAMP_S)

    def truth(self) -> EarthTruth:
        base = super().truth()  # constant-spin sample: replace the spin phase, rate and body field
        ws, phi = self._spin(self.t)
        q = Q.multiply(base.hub_attitude_eci, Q.from_axis_angle([0.0, 0.0, 1.0], phi - self.spin * self.t))
        return dataclasses.replace(
            base,
            hub_attitude_eci=q,
            hub_angular_velocity_body=np.array([self.n * math.cos(phi), -self.n * math.sin(phi), ws]),
            magnetic_field_body=Q.rotate_inverse(q, dipole_field_eci(base.position_eci, self.m_e, self.sign)),
        )


def _run(sigma_k: float | None) -> Run:
    params = None if sigma_k is None else {"gyro_spin_coefficient_sigma": sigma_k}
    return run(T_RAMP + RAMP_S + 200.0, seed=1, truth=SpinRampTruth(), est_params=params)


@pytest.fixture(scope="module")
def ramp() -> Run:
    return _run(None)


def test_spin_rate_change_consistent(ramp: Run) -> None:
    r = ramp
    t, v, e, P = r.arrays()
    sel = np.nonzero(t >= 150.0)[0]
    x = nees(e[sel], P[sel], slice(0, 3))
    sig = np.sqrt(np.einsum("nii->ni", P[sel][:, 0:3, 0:3]))
    z = np.abs(e[sel, 0:3]) / sig
    st = np.array([n for (_t, k, n, ok) in r.est.nis_log if k == "star_tracker" and ok])
    # in the tracker frame the filter estimates: (I+S)C z - R(q_mis)^T z = M z + delta x z (the alignment
    # adds (delta_y, -delta_x, 0), ~1e-4 here)
    R_mis = Q.to_matrix(r.suite.models["star_tracker"].q_mis)
    k_true = r.suite.models["gyro"].lin.matrix[:, 2] - R_mis.T[:, 2]
    print(
        f"events {list(r.est.events)}; FDIR {r.fdir_events}; max |e|/sigma {z.max(axis=0)}; "
        f"NEES3 mean {x[::100].mean():.2f} max {x.max():.1f}; tracker NIS {st.mean():.2f}; "
        f"k {r.est.spin_rate_coefficient} true {k_true}"
    )
    assert v[t > 10.0].all() and r.est.reset_count == 0 and not r.fdir_events
    xs = x[::1000]  # ~100 s apart (the roll error's correlation time)
    n = len(xs)
    print(
        f"NEES3 every 100 s: mean {xs.mean():.2f} (N={n}, 95% [{chi2.ppf(0.025, 3 * n) / n:.2f}, "
        f"{chi2.ppf(0.975, 3 * n) / n:.2f}])"
    )
    assert chi2.ppf(0.025, 3 * n) / n <= xs.mean() <= chi2.ppf(0.975, 3 * n) / n
    assert x.max() < chi2.ppf(0.99999, 3)  # ~13500 correlated samples
    m = len(st)  # tracker innovations: white if the filter is consistent
    print(
        f"tracker NIS mean {st.mean():.3f} (N={m}, 95% [{chi2.ppf(0.025, 3 * m) / m:.3f}, "
        f"{chi2.ppf(0.975, 3 * m) / m:.3f}])"
    )
    assert chi2.ppf(0.025, 3 * m) / m <= st.mean() <= chi2.ppf(0.975, 3 * m) / m
    # the spin column of the gyro error matrix is learned from the ramp (misalignment ~1e-3)
    np.testing.assert_allclose(r.est.spin_rate_coefficient, k_true, atol=2e-4)


def test_bias_only_filter_is_inconsistent_on_a_spin_ramp() -> None:
    """Without k (the filter before the fix) the same ramp drives the attitude error out of its 1-sigma."""
    r = _run(0.0)
    t, _v, e, P = r.arrays()
    sel = np.nonzero(t >= 150.0)[0]
    x = nees(e[sel], P[sel], slice(0, 3))
    print(f"bias-only: NEES3 mean {x.mean():.1f} max {x.max():.1f}; resets {r.est.reset_count}")
    assert x.mean() > 2.0 * 3.0 or r.est.reset_count > 0
