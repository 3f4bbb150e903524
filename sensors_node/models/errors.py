"""The shared sensor error chain: fixed linear errors, bias processes, quantisation, saturation, faults.

Every model in this package builds its output from the same pieces:

* **Scale factor and misalignment** (fixed, from parameters). The sensor axes are the body axes turned
  by a small rotation vector θ (misalignment); each axis has a scale-factor error s_i (ppm):

      x_m = (I + S) C(θ) x,   S = diag(s) · 1e-6,   C(θ) = exp(-[θ×]) ≈ I - [θ×]

  so the brief's form (I + S + M) x holds with M = C(θ) - I ≈ -[θ×] to first order. `C(θ)` maps body
  vectors into the (mis-aligned) sensor axes; the sensor reports its axes as if they were body axes.
* **Bias**: constant b0, plus a random walk b_{k+1} = b_k + σ_u √Δt N(0, 1) (rate random walk,
  magnetometer hard-iron drift), plus optionally a bank of first-order Gauss–Markov processes that
  approximates flicker (1/f) noise, i.e. the "bias instability" floor of an Allan plot (see `FlickerBank`).
* **White noise** σ·N(0, 1), σ multiplied by the `noise_scale` fault factor.
* **Saturation** (clip to ± range) then **quantisation** q·round(x/q) (q = 0: none).
* **Faults** (`Fault`): off, stuck, bias_step, spike, noise_scale, switchable during a run.

All random numbers come from the sensor's own `numpy.random.Generator`; every function here takes the
standard normals it needs as an argument, so the draw order is fixed by the caller (one row per sample)
and a batch of n samples consumes exactly the numbers of n single samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

FAULT_KINDS = ("off", "stuck", "bias_step", "spike", "noise_scale")
FAULT_PARAMS: dict[str, set[str]] = {
    "off": set(),
    "stuck": {"axis"},
    "bias_step": {"value", "velocity"},
    "spike": {"value", "velocity"},
    "noise_scale": {"factor"},
}


def skew(v: ArrayLike) -> FloatArray:
    """[v×], so that skew(a) @ b = a × b."""
    x, y, z = np.asarray(v, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotation_matrix(rotvec: ArrayLike) -> FloatArray:
    """Active rotation R(φ) = exp([φ×]) (Rodrigues): R v turns v by |φ| about φ."""
    phi = np.asarray(rotvec, dtype=float)
    a = float(np.linalg.norm(phi))
    if a < 1e-12:
        return np.eye(3) + skew(phi)
    k = skew(phi / a)
    return np.eye(3) + math.sin(a) * k + (1.0 - math.cos(a)) * (k @ k)


def frame_from_boresight(boresight_body: ArrayLike) -> FloatArray:
    """R_bs (columns = sensor x, y, z in body axes) with sensor z = the boresight.

    The shortest rotation taking body z onto the boresight (for a boresight along -z: a half turn about
    body x). Used for the star tracker's per-axis noise and the sun sensor's cone.
    """
    b = np.asarray(boresight_body, dtype=float)
    n = float(np.linalg.norm(b))
    if not np.isfinite(n) or n == 0.0:
        raise ValueError(f"boresight must be a non-zero vector, got {boresight_body!r}")
    b = b / n
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, b)
    s, c = float(np.linalg.norm(axis)), float(z @ b)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    return rotation_matrix(axis / s * math.atan2(s, c))


@dataclass(frozen=True)
class LinearErrors:
    """x_m = (I + S) C(θ) x: scale factor (ppm per sensor axis) and misalignment θ (rad, body axes)."""

    scale_factor_ppm: FloatArray
    misalignment_rad: FloatArray

    @cached_property
    def matrix(self) -> FloatArray:
        c = rotation_matrix(self.misalignment_rad).T  # body -> mis-aligned sensor axes
        return (np.eye(3) + np.diag(np.asarray(self.scale_factor_ppm, dtype=float) * 1e-6)) @ c

    def apply(self, x: ArrayLike) -> FloatArray:
        """Works on (3,) or (n, 3)."""
        return np.asarray(x, dtype=float) @ self.matrix.T


def quantize(x: ArrayLike, step: float) -> FloatArray:
    """q·round(x/q) (round half to even); step <= 0 returns x unchanged."""
    x = np.asarray(x, dtype=float)
    return x if step <= 0.0 else step * np.round(x / step)


def saturate(x: ArrayLike, limit: float) -> FloatArray:
    """Clip each component to [-limit, limit]; limit <= 0 or inf means no limit."""
    x = np.asarray(x, dtype=float)
    return x if not (0.0 < limit < math.inf) else np.clip(x, -limit, limit)


def random_walk(b0: FloatArray, sigma_rts: float, dt: FloatArray, z: FloatArray) -> FloatArray:
    """Samples b_k, k = 1..n, of b_k = b_{k-1} + σ_u √Δt_k z_k starting from b0 (3,); z (n, 3)."""
    inc = (sigma_rts * np.sqrt(dt))[:, None] * z
    return b0 + (inc if len(inc) == 1 else np.cumsum(inc, axis=0))  # one sample (a node's step): its sum


@dataclass
class FlickerBank:
    """Bias instability as a sum of first-order Gauss–Markov processes (flicker-noise approximation).

    Flicker (1/f) rate noise of coefficient B (IEEE Std 952: S(f) = B²/(2π f)) gives an Allan-deviation
    floor σ_A = B √(2 ln 2 / π) ≈ 0.664 B. It is approximated by M Gauss–Markov processes with correlation
    times T_i log-spaced by the ratio ρ between T_min and T_max:

        x_i,k+1 = φ_i x_i,k + σ_i √(1 − φ_i²) N(0, 1),   φ_i = exp(−Δt/T_i),   σ_i² = B² ln ρ / π

    (σ_i² follows from matching Σ_i 4 σ_i² T_i / (1 + (2π f T_i)²) to the one-sided flicker PSD B²/(π f)
    over the band). With two states per decade the analytic Allan deviation is then 0.664 B to within
    −4 % … −1.4 % for τ between 10 T_min and T_max/10 (checked against the analytic GM Allan variance in
    the tests; the band edges pull it slightly low).
    The states start from their stationary distribution, so the process is stationary from t = 0.
    """

    b_coefficient: float  # B, same unit as the output
    tau_min_s: float
    tau_max_s: float
    per_decade: int
    taus: FloatArray = field(init=False)
    sigma: float = field(init=False)
    state: FloatArray = field(init=False)  # (M, 3)

    def __post_init__(self) -> None:
        if self.b_coefficient > 0.0:
            if not (0.0 < self.tau_min_s < self.tau_max_s) or self.per_decade < 1:
                raise ValueError("bias instability band needs 0 < tau_min < tau_max and per_decade >= 1")
            n = max(1, round(self.per_decade * math.log10(self.tau_max_s / self.tau_min_s))) + 1
            self.taus = np.logspace(math.log10(self.tau_min_s), math.log10(self.tau_max_s), n)
            rho = 10.0 ** (1.0 / self.per_decade)
            self.sigma = self.b_coefficient * math.sqrt(math.log(rho) / math.pi)
        else:
            self.taus, self.sigma = np.zeros(0), 0.0
        self.state = np.zeros((len(self.taus), 3))

    @property
    def size(self) -> int:
        """Standard normals needed per sample (3 per state)."""
        return 3 * len(self.taus)

    def initialise(self, z: FloatArray) -> None:
        """Draw the stationary initial state from z (size,)."""
        self.state = self.sigma * np.asarray(z, dtype=float).reshape(len(self.taus), 3)

    def step(self, dt: FloatArray, z: FloatArray) -> FloatArray:
        """Sum of the states at the n new samples: (n, 3). z (n, size). dt (n,) (uniform dt is vectorised)."""
        n = len(dt)
        if self.size == 0:
            return np.zeros((n, 3))
        z = z.reshape(n, len(self.taus), 3)
        phi = np.exp(-dt[:, None] / self.taus[None, :])  # (n, M)
        drive = self.sigma * np.sqrt(1.0 - phi * phi)[:, :, None] * z  # (n, M, 3)
        if n > 1 and np.all(dt == dt[0]):
            from scipy.signal import lfilter  # batch draws only: the nodes' step-by-step path needs no scipy

            x = np.empty_like(drive)
            for i in range(len(self.taus)):
                zi = phi[0, i] * self.state[i][None, :]
                x[:, i, :], _ = lfilter([1.0], [1.0, -phi[0, i]], drive[:, i, :], axis=0, zi=zi)
        else:  # same arithmetic as lfilter: s_k = φ s_k-1 + drive_k
            x = np.empty_like(drive)
            s = self.state
            for k in range(n):
                s = phi[k][:, None] * s + drive[k]
                x[k] = s
        self.state = x[-1].copy()
        out = x.sum(axis=1)
        return out


@dataclass
class Fault:
    """An active fault. kind: off | stuck | bias_step | spike | noise_scale.

    params: bias_step {value: vector}, spike {value: vector}, noise_scale {factor: float},
    stuck {axis: x | y | z (optional: that component of the sensor's main vector only)}.
    The vector is in the sensor's output unit and frame (rad for the attitude sensors: a body rotation
    vector; m for GPS position, with an optional `velocity` vector in m/s).
    """

    kind: str
    params: dict[str, Any] = field(default_factory=dict)
    tag: object = None  # who set it (timeline entry), so a timeline clear does not remove a newer fault

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise ValueError(f"unknown fault '{self.kind}', expected one of {', '.join(FAULT_KINDS)}")
        unknown = sorted(set(self.params) - FAULT_PARAMS[self.kind])
        if unknown:
            known = ", ".join(sorted(FAULT_PARAMS[self.kind])) or "none"
            raise ValueError(f"fault '{self.kind}' has no parameter '{unknown[0]}' (its parameters: {known})")
        if self.kind == "stuck" and self.params.get("axis", "x") not in ("x", "y", "z"):
            raise ValueError(f"fault 'stuck': axis must be x, y or z, got {self.params['axis']!r}")
        if self.kind in ("bias_step", "spike"):
            if "value" not in self.params:
                raise ValueError(f"fault '{self.kind}' needs a 'value' vector")
        if self.kind == "noise_scale":
            f = self.params.get("factor")
            if not isinstance(f, (int, float)) or not f >= 0.0:
                raise ValueError("fault 'noise_scale' needs 'factor' >= 0")

    @property
    def noise_factor(self) -> float:
        return float(self.params["factor"]) if self.kind == "noise_scale" else 1.0


def noise_factor(fault: Fault | None) -> float:
    return 1.0 if fault is None else fault.noise_factor
