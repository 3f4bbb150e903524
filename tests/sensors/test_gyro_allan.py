"""Allan-deviation statistics of the gyro: ARW, bias instability floor, rate random walk."""

from __future__ import annotations

import numpy as np

from sensors_node.models.allan import FLICKER_FLOOR, allan_deviation, gauss_markov_avar
from sensors_node.models.errors import FlickerBank
from sensors_node.models.gyro import ARW_UNIT, BI_UNIT, RRW_UNIT, GyroModel
from tests.sensors.conftest import rng


def _gyro(p: dict, **over: float) -> GyroModel:
    g = dict(p["gyro"])
    g.update(over)
    return GyroModel(g, rng(0))


def test_arw_from_allan_deviation_at_1s(params: dict) -> None:
    """3 h at 10 Hz, default gyro: slope −1/2 for τ in [0.2, 10] s and σ_A(1 s) = N within 10 %.

    With the default 0.004 deg/s quantisation the dithered rounding adds q²τ0/12 to N²
    (+4.8 %), so the default case is held to 10 % and the unquantised case to 3 %."""
    N = params["gyro"]["arw_deg_rthr"] * ARW_UNIT
    for q, tol in ((params["gyro"]["quantization_radps"], 0.10), (0.0, 0.03)):
        g = _gyro(params, quantization_radps=q)
        y = g.simulate(np.zeros((3 * 3600 * 10, 3)), 0.1)
        tau, ad = allan_deviation(y, 0.1, [2, 5, 10, 20, 50, 100])
        at1 = ad[tau == 1.0][0]
        assert np.all(np.abs(at1 / N - 1.0) < tol), (q, at1 / N)
        slope = np.polyfit(np.log(tau), np.log(ad.mean(axis=1)), 1)[0]
        assert abs(slope + 0.5) < 0.05, slope


def test_bias_instability_floor(params: dict) -> None:
    """Flicker floor 0.664 B within 10 % over τ = 100..1000 s (48 h at 1 Hz, default band).

    ARW and RRW are switched off: with the default ARW the N/√τ line meets the floor only at
    τ ≈ (N / 0.664 B)² ≈ 4000 s, which would need days of data to see."""
    B = params["gyro"]["bias_instability_deg_hr"] * BI_UNIT
    g = _gyro(params, quantization_radps=0.0, arw_deg_rthr=0.0, rrw_deg_hr_rthr=0.0, rate_hz=1.0)
    y = g.simulate(np.zeros((48 * 3600, 3)), 1.0)
    tau, ad = allan_deviation(y, 1.0, [100, 200, 500, 1000])
    ratio = ad / (FLICKER_FLOOR * B)
    assert abs(ratio.mean() - 1.0) < 0.10, ratio
    assert np.all(np.abs(ratio.mean(axis=1) - 1.0) < 0.10), ratio
    slope = np.polyfit(np.log(tau), np.log(ad.mean(axis=1)), 1)[0]
    assert abs(slope) < 0.1, slope  # flat


def test_flicker_bank_analytic_floor() -> None:
    """The Gauss–Markov bank's analytic Allan deviation is 0.664 B (−5 %) from 10 T_min to T_max/10."""
    bank = FlickerBank(1.0, 10.0, 1.0e4, 2)
    tau = np.logspace(2, 3, 11)
    adev = np.sqrt(sum(gauss_markov_avar(tau, bank.sigma**2, tc) for tc in bank.taus))
    assert np.all(np.abs(adev / FLICKER_FLOOR - 1.0) < 0.05), adev / FLICKER_FLOOR


def test_rate_random_walk_slope(params: dict) -> None:
    """RRW only: σ_A = K √(τ/3) (slope +1/2) within 10 % for τ = 10..300 s (24 h at 1 Hz)."""
    K = params["gyro"]["rrw_deg_hr_rthr"] * RRW_UNIT
    g = _gyro(params, quantization_radps=0.0, arw_deg_rthr=0.0, bias_instability_deg_hr=0.0, rate_hz=1.0)
    y = g.simulate(np.zeros((24 * 3600, 3)), 1.0)
    tau, ad = allan_deviation(y, 1.0, [10, 30, 100, 300])
    ratio = ad.mean(axis=1) / (K * np.sqrt(tau / 3.0))
    assert np.all(np.abs(ratio - 1.0) < 0.10), ratio
    slope = np.polyfit(np.log(tau), np.log(ad.mean(axis=1)), 1)[0]
    assert abs(slope - 0.5) < 0.05, slope


def test_batch_equals_single_samples(params: dict) -> None:
    a, b = _gyro(params), _gyro(params)
    w = np.tile([0.01, -0.02, 0.1], (200, 1))
    batch = a.simulate(w, 0.1)
    single = np.vstack([b.simulate(w[k : k + 1], 0.1) for k in range(200)])
    assert np.array_equal(batch, single)
