"""Overlapping Allan deviation of a rate record (IEEE Std 952), vectorised.

For rates ω_k sampled every τ0, θ_k = τ0 Σ_{j<k} ω_j and, for τ = m τ0,

    σ²(τ) = Σ_k (θ_{k+2m} − 2 θ_{k+m} + θ_k)² / (2 τ² (N − 2m))

Noise terms: angle random walk N gives N/√τ, bias instability B a floor of B √(2 ln 2/π) ≈ 0.664 B,
rate random walk K gives K √(τ/3).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
FLICKER_FLOOR = math.sqrt(2.0 * math.log(2.0) / math.pi)  # 0.6643


def allan_deviation(rate: ArrayLike, tau0_s: float, m_values: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(τ, σ(τ)) for cluster sizes m; rate (N,) or (N, k) (columns processed independently)."""
    w = np.asarray(rate, dtype=float)
    theta = np.concatenate([np.zeros((1, *w.shape[1:])), np.cumsum(w, axis=0) * tau0_s])
    n = w.shape[0]
    taus, adev = [], []
    for m in np.unique(np.asarray(m_values, dtype=int)):
        if m < 1 or 2 * m >= n:
            continue
        d = theta[2 * m :] - 2.0 * theta[m:-m] + theta[: -2 * m]
        tau = m * tau0_s
        taus.append(tau)
        adev.append(np.sqrt(np.sum(d * d, axis=0) / (2.0 * tau * tau * d.shape[0])))
    return np.asarray(taus), np.asarray(adev)


def gauss_markov_avar(tau: ArrayLike, variance: float, corr_time_s: float) -> FloatArray:
    """Analytic Allan variance of a first-order Gauss–Markov rate (stationary variance, correlation time):
    σ²(τ) = s² (T/τ)² (2τ/T − 3 + 4 e^{−τ/T} − e^{−2τ/T})."""
    x = np.asarray(tau, dtype=float) / corr_time_s
    return variance * (2.0 * x - 3.0 + 4.0 * np.exp(-x) - np.exp(-2.0 * x)) / x**2
