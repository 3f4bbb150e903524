"""Multiplicative EKF (Lefferts–Markley–Shuster; JAXA-SP-05-025 §7.4) for attitude + gyro bias.

Conventions (ours, membrane_sil.quaternion): q = (x, y, z, w), Hamilton, active, body -> eci, so
v_eci = R(q) v_body. The text's Shuster quaternion is the conjugate of ours (`Q.from_shuster`); its
attitude matrix A = R(q)^T (eci -> body).

State: q̂ (body -> eci), the gyro bias b̂ (rad/s, body) and the spin-rate coefficient k̂ (body, see
`Mekf`). Error (9): δx = [δθ, δb, δk] with
    q = q̂ ⊗ exp(δθ)   (δθ: small rotation in body axes; = 2 δq13 of the text),   δb = b − b̂,  δk = k − k̂.

Gyro model (§5.2 plus the scale-factor/misalignment column of the spin axis):
    u = ω + b + k ω_z + η_v,  ḃ = η_u,  k̇ = 0,  E[η_v η_vᵀ] = σ_v² δ(t) I, E[η_u η_uᵀ] = σ_u² δ(t) I.
The formulas below are the 6-state ones with ω̂ = u − b̂ − k̂ u_z; the k block adds Φ13 = u_z Φ12, H = [.., 0].

Propagation over Δt with ω̂ = u − b̂ held over the interval (u = the interval-mean rate of the
integrating gyro):  q̂ ← q̂ ⊗ exp(ω̂ Δt) (exact for a constant rate),
    F = [[−[ω̂×], −I], [0, 0]],   Φ = exp(F Δt) = [[Φ11, Φ12], [0, I]] in closed form,
    Φ11 = I − (sin θ/w) W + ((1−cos θ)/w²) W²,  Φ12 = −(Δt I − ((1−cos θ)/w²) W + ((θ−sin θ)/w³) W²),
    W = [ω̂×], w = |ω̂|, θ = w Δt; discrete Q = ∫ Φ G Qc Gᵀ Φᵀ (Crassidis & Junkins closed form):
    Q11 = σ_v² Δt I + σ_u² (Δt³/3 I + ((θ³/3 + 2 sin θ − 2θ)/w⁵) W²),
    Q12 = −σ_u² (Δt²/2 I − ((θ − sin θ)/w³) W + ((θ²/2 + cos θ − 1)/w⁴) W²),   Q22 = σ_u² Δt I,
    P ← Φ P Φᵀ + Q, then symmetrised. Series forms of the coefficients for θ < 0.1 (no cancellation).

Updates (residual r, Jacobian H = ∂r/∂δx, noise R, S = H P Hᵀ + R, NIS = rᵀ S⁻¹ r):
    attitude quaternion q_m (star tracker):  r = Log(q̂* ⊗ q_m) (body axes),  H = [I, 0]
    body vector b_m of a known eci vector b_ref (magnetometer):  b̂ = R(q̂)ᵀ b_ref,  r = b_m − b̂,
        H = [[b̂×], 0]  (b = exp(−[δθ×]) b̂ ≈ b̂ + [b̂×] δθ)
    K = P Hᵀ S⁻¹, δx = K r, Joseph form P = (I−KH) P (I−KH)ᵀ + K R Kᵀ, then fold-in and reset:
    q̂ ← q̂ ⊗ exp(δθ) (renormalised), b̂ ← b̂ + δb, δx ← 0, P ← T P Tᵀ with T = diag(I − ½[δθ×], I)
    (the reset Jacobian of the attitude error; the bias error needs none).
A measurement whose NIS exceeds `gate` is rejected (no state or covariance change).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from membrane_sil import quaternion as Q

FloatArray = NDArray[np.float64]
I3 = np.eye(3)
N_STATE = 9  # [δθ, δb, δk]


def skew(v: ArrayLike) -> FloatArray:
    x, y, z = (float(c) for c in np.asarray(v, dtype=float))
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def quat_exp(phi: FloatArray) -> FloatArray:
    """exp(φ) as a quaternion (x, y, z, w), series near zero."""
    x, y, z = float(phi[0]), float(phi[1]), float(phi[2])
    a2 = x * x + y * y + z * z
    if a2 < 1e-12:
        s, c = 0.5 - a2 / 48.0, 1.0 - a2 / 8.0
    else:
        a = math.sqrt(a2)
        s, c = math.sin(0.5 * a) / a, math.cos(0.5 * a)
    return np.array([s * x, s * y, s * z, c])


def quat_mul(p: FloatArray, q: FloatArray) -> FloatArray:
    """Hamilton p ⊗ q, (x, y, z, w) (same as Q.multiply, without the array conversions)."""
    px, py, pz, pw = float(p[0]), float(p[1]), float(p[2]), float(p[3])
    qx, qy, qz, qw = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    return np.array(
        [
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz,
        ]
    )


def quat_log(q: FloatArray) -> FloatArray:
    """Rotation vector of q (shortest: sign fixed so w >= 0)."""
    x, y, z, w = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-9:
        k = 2.0 / w if w > 0 else 2.0
    else:
        k = 2.0 * math.atan2(s, w) / s
    return np.array([k * x, k * y, k * z])


def transition(omega: FloatArray, dt: float, sigma_v: float, sigma_u: float) -> tuple[FloatArray, FloatArray]:
    """Discrete Φ and Q (6×6) for a constant estimated rate ω̂ over dt (closed form above)."""
    w = math.sqrt(float(omega @ omega))
    th = w * dt
    W = skew(omega)
    W2 = W @ W
    if th < 0.1:
        t2, t4 = th * th, th**4
        s1 = dt * (1.0 - t2 / 6.0 + t4 / 120.0)  # sin θ / w
        s2 = dt**2 * (0.5 - t2 / 24.0 + t4 / 720.0)  # (1 − cos θ)/w²
        s3 = dt**3 * (1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0)  # (θ − sin θ)/w³
        c2 = dt**4 * (1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0)  # (θ²/2 + cos θ − 1)/w⁴
        c3 = dt**5 * (1.0 / 60.0 - t2 / 2520.0 + t4 / 181440.0)  # (θ³/3 + 2 sin θ − 2θ)/w⁵
    else:
        s, c = math.sin(th), math.cos(th)
        s1, s2, s3 = s / w, (1.0 - c) / w**2, (th - s) / w**3
        c2, c3 = (0.5 * th * th + c - 1.0) / w**4, (th**3 / 3.0 + 2.0 * s - 2.0 * th) / w**5
    phi = np.eye(6)
    phi[0:3, 0:3] = I3 - s1 * W + s2 * W2
    phi[0:3, 3:6] = -(dt * I3 - s2 * W + s3 * W2)
    vu, uu = sigma_v * sigma_v, sigma_u * sigma_u
    q = np.empty((6, 6))
    q11 = vu * dt * I3 + uu * (dt**3 / 3.0 * I3 + c3 * W2)
    q12 = -uu * (0.5 * dt * dt * I3 - s3 * W + c2 * W2)
    q[0:3, 0:3] = q11
    q[0:3, 3:6] = q12
    q[3:6, 0:3] = q12.T
    q[3:6, 3:6] = uu * dt * I3
    return phi, 0.5 * (q + q.T)


class Mekf:
    """The filter core: state, covariance, propagation and the two update types (no scheduling).

    Spin-rate coefficient k (rad/s per rad/s, body): the gyro's scale factor and triad misalignment make
    the rate error M ω (M ~ 1e-3); with ω dominated by the spin about body z, its varying part is k ω_z,
    k = M[:, 2]. The filter subtracts b̂ + k̂ u_z (u_z: measured z rate of the interval), so
    δω = −δb − u_z δk − η_v and Φ13 = u_z Φ12 (k constant: no process noise, Q13 = Q23 = Q33 = 0).
    k is unobservable (merged with b) while ω_z is constant and learned when the spin rate changes;
    without it a spin-rate change Δω_z is a bias change M Δω_z that the random walk σ_u cannot follow.
    """

    def __init__(self, sigma_v: float, sigma_u: float) -> None:
        self.sigma_v = float(sigma_v)
        self.sigma_u = float(sigma_u)
        self.q = np.array([0.0, 0.0, 0.0, 1.0])
        self.b = np.zeros(3)
        self.k = np.zeros(3)
        self.P = np.eye(N_STATE)
        self.last_residual = np.zeros(3)

    def initialise(self, q: ArrayLike, b: ArrayLike, P: ArrayLike, k: ArrayLike | None = None) -> None:
        """P: 9×9 [δθ, δb, δk] (a 6×6 P gets k = 0 with zero variance: the bias-only filter)."""
        self.q = Q.normalize(q)
        self.b = np.array(b, dtype=float)
        self.k = np.zeros(3) if k is None else np.array(k, dtype=float)
        P6 = np.array(P, dtype=float)
        self.P = np.zeros((N_STATE, N_STATE))
        self.P[: P6.shape[0], : P6.shape[1]] = P6

    def reinitialise_attitude(self, q: ArrayLike, P_att: ArrayLike) -> None:
        """New attitude and attitude covariance; bias, k and their covariance kept, cross terms dropped."""
        self.q = Q.normalize(q)
        P = self.P.copy()
        P[0:3, :] = 0.0
        P[:, 0:3] = 0.0
        P[0:3, 0:3] = np.asarray(P_att, dtype=float)
        self.P = 0.5 * (P + P.T)

    def rate_error(self, rate_meas: FloatArray) -> FloatArray:
        """Effective gyro bias b̂ + k̂ u_z subtracted from a measured rate (rad/s)."""
        return self.b + self.k * float(rate_meas[2])

    def effective_bias_covariance(self, rate_meas: FloatArray) -> FloatArray:
        """6×6 covariance of [δθ, δb + u_z δk] (the bias-only interface) at the measured rate."""
        J = np.zeros((6, N_STATE))
        J[0:6, 0:6] = np.eye(6)
        J[3:6, 6:9] = float(rate_meas[2]) * I3
        return J @ self.P @ J.T

    def copy_state(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        return self.q.copy(), self.b.copy(), self.P.copy(), self.k.copy()

    def restore(self, state: tuple[FloatArray, ...]) -> None:
        self.q, self.b, self.P = state[0].copy(), state[1].copy(), state[2].copy()
        self.k = state[3].copy() if len(state) > 3 else np.zeros(3)

    def propagate(self, rate_meas: FloatArray, dt: float) -> None:
        """Advance by dt (s) with the measured (interval-mean) gyro rate."""
        if dt <= 0.0:
            return
        omega = rate_meas - self.rate_error(rate_meas)
        self.q = quat_mul(self.q, quat_exp(omega * dt))
        self.q /= math.sqrt(float(self.q @ self.q))
        phi6, qd6 = transition(omega, dt, self.sigma_v, self.sigma_u)
        phi = np.eye(N_STATE)
        phi[0:6, 0:6] = phi6
        phi[0:3, 6:9] = float(rate_meas[2]) * phi6[0:3, 3:6]
        qd = np.zeros((N_STATE, N_STATE))
        qd[0:6, 0:6] = qd6
        p = phi @ self.P @ phi.T + qd
        self.P = 0.5 * (p + p.T)

    def _update(self, r: FloatArray, H: FloatArray, R: FloatArray, gate: float) -> tuple[float, bool]:
        PHt = self.P @ H.T
        S = H @ PHt + R
        S = 0.5 * (S + S.T)
        try:
            Sinv_r = np.linalg.solve(S, r)
        except np.linalg.LinAlgError:
            return math.inf, False
        nis = float(r @ Sinv_r)
        if not math.isfinite(nis) or nis > gate:
            return nis, False
        K = np.linalg.solve(S, PHt.T).T  # P Hᵀ S⁻¹ (S symmetric)
        dx = K @ r
        IKH = np.eye(N_STATE) - K @ H
        p = IKH @ self.P @ IKH.T + K @ R @ K.T
        dth = dx[0:3]
        self.q = quat_mul(self.q, quat_exp(dth))
        self.q /= math.sqrt(float(self.q @ self.q))
        self.b = self.b + dx[3:6]
        self.k = self.k + dx[6:9]
        T = np.eye(N_STATE)
        T[0:3, 0:3] -= 0.5 * skew(dth)
        p = T @ p @ T.T
        self.P = 0.5 * (p + p.T)
        return nis, True

    def update_attitude(self, q_meas: FloatArray, sigma_body: FloatArray, gate: float) -> tuple[float, bool]:
        """Attitude-quaternion measurement (body -> eci) with 1σ (rad) about body x, y, z.
        The residual (body axes, before the update) is kept in `last_residual`."""
        r = quat_log(quat_mul(np.array([-self.q[0], -self.q[1], -self.q[2], self.q[3]]), q_meas))
        self.last_residual = r
        H = np.zeros((3, N_STATE))
        H[0:3, 0:3] = I3
        return self._update(r, H, np.diag(np.asarray(sigma_body, dtype=float) ** 2), gate)

    def predicted_body(self, v_eci: FloatArray) -> FloatArray:
        return Q.to_matrix(self.q).T @ v_eci

    def update_vector(
        self, b_meas: FloatArray, v_eci: FloatArray, sigma: float, gate: float
    ) -> tuple[float, bool]:
        """Body-frame measurement of a known eci vector (any magnitude), isotropic 1σ."""
        bh = self.predicted_body(v_eci)
        H = np.zeros((3, N_STATE))
        H[0:3, 0:3] = skew(bh)
        return self._update(b_meas - bh, H, sigma * sigma * I3, gate)
