"""Compiled fixed-step integrators. The reference is classical RK4 at 5e-4 s (thesis Table 4-1).

A whole advance (one lockstep period, thousands of steps) runs inside one compiled call: crossing
Python -> numba per force evaluation would cost ~12 us against ~13 us of physics.

Caching: numba's on-disk cache is keyed on the defining file only, so a cached integrator would keep
running the force code it was compiled against after forces.py changed (observed: a stale cache ran
5x slower old code). Kernels and integrators therefore cache into a directory keyed by the source of
the whole package (numba_cache.py): any edit compiles afresh; unchanged code loads in well under a
second instead of compiling for seconds.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from sim_node.plant.forces import KernelModel, rhs
from sim_node.plant.numba_cache import CACHE

FloatArray = NDArray[np.float64]

STATUS_OK = 0
STATUS_NON_FINITE = 1


@njit(cache=CACHE, error_model="numpy")
def _all_finite(y: FloatArray) -> bool:
    for v in y:
        if not math.isfinite(v):
            return False
    return True


@njit(cache=CACHE, error_model="numpy")
def _normalise_quaternion(y: FloatArray, offset: int) -> None:
    n = math.sqrt(y[offset] ** 2 + y[offset + 1] ** 2 + y[offset + 2] ** 2 + y[offset + 3] ** 2)
    if n > 0.0:
        for c in range(4):
            y[offset + c] /= n


@njit(cache=CACHE, error_model="numpy")
def rk4_step(
    t: float,
    h: float,
    y: FloatArray,
    model: KernelModel,
    mtq: FloatArray,
    currents: FloatArray,
    k1: FloatArray,
    k2: FloatArray,
    k3: FloatArray,
    k4: FloatArray,
    ytmp: FloatArray,
    pos: FloatArray,
    vel: FloatArray,
    frc: FloatArray,
) -> None:
    """One classical RK4 step of y in place (quaternion re-normalised afterwards)."""
    n = y.size
    rhs(t, y, k1, model, mtq, currents, pos, vel, frc)
    for i in range(n):
        ytmp[i] = y[i] + 0.5 * h * k1[i]
    rhs(t + 0.5 * h, ytmp, k2, model, mtq, currents, pos, vel, frc)
    for i in range(n):
        ytmp[i] = y[i] + 0.5 * h * k2[i]
    rhs(t + 0.5 * h, ytmp, k3, model, mtq, currents, pos, vel, frc)
    for i in range(n):
        ytmp[i] = y[i] + h * k3[i]
    rhs(t + h, ytmp, k4, model, mtq, currents, pos, vel, frc)
    sixth = h / 6.0
    for i in range(n):
        y[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    _normalise_quaternion(y, 6 * model.free.size + 6)


@njit(cache=CACHE, error_model="numpy")
def rk4_advance(
    y: FloatArray,
    t0: float,
    h: float,
    n_steps: int,
    h_last: float,
    model: KernelModel,
    mtq: FloatArray,
    currents: FloatArray,
    check_interval: int,
) -> int:
    """n_steps RK4 steps of size h from t0 (t_k = t0 + k h, no accumulation), then one of h_last > 0.

    Returns STATUS_OK or STATUS_NON_FINITE (checked every `check_interval` steps and at the end).
    """
    n = y.size
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    ytmp = np.empty(n)
    pos = np.zeros((model.n_particles, 3))
    vel = np.zeros((model.n_particles, 3))
    frc = np.zeros((model.n_particles, 3))
    for s in range(n_steps):
        rk4_step(t0 + s * h, h, y, model, mtq, currents, k1, k2, k3, k4, ytmp, pos, vel, frc)
        if (s + 1) % check_interval == 0 and not _all_finite(y):
            return STATUS_NON_FINITE
    if h_last > 0.0:
        rk4_step(t0 + n_steps * h, h_last, y, model, mtq, currents, k1, k2, k3, k4, ytmp, pos, vel, frc)
    if not _all_finite(y):
        return STATUS_NON_FINITE
    return STATUS_OK


@njit(cache=CACHE, error_model="numpy")
def evaluate_rhs(
    t: float, y: FloatArray, model: KernelModel, mtq: FloatArray, currents: FloatArray, n_repeat: int
) -> FloatArray:
    """dy/dt at (t, y), evaluated n_repeat times inside compiled code (for benchmarks and tests)."""
    dy = np.empty(y.size)
    pos = np.zeros((model.n_particles, 3))
    vel = np.zeros((model.n_particles, 3))
    frc = np.zeros((model.n_particles, 3))
    for _ in range(n_repeat):
        rhs(t, y, dy, model, mtq, currents, pos, vel, frc)
    return dy


@njit(cache=CACHE, error_model="numpy")
def _rotate_by_body_rate(y: FloatArray, offset: int, h: float) -> None:
    """q <- q (x) exp([omega h / 2]) with omega the body rate at y[offset + 4 : offset + 7]: the
    exact attitude update for a body rate held over h (Hamilton, scalar last)."""
    w0, w1, w2 = y[offset + 4], y[offset + 5], y[offset + 6]
    wn = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
    half_angle = 0.5 * wn * h
    if wn > 0.0:
        s = math.sin(half_angle) / wn
    else:
        s = 0.5 * h
    px, py, pz, pw = s * w0, s * w1, s * w2, math.cos(half_angle)
    qx, qy, qz, qw = y[offset], y[offset + 1], y[offset + 2], y[offset + 3]
    y[offset] = qw * px + qx * pw + qy * pz - qz * py
    y[offset + 1] = qw * py - qx * pz + qy * pw + qz * px
    y[offset + 2] = qw * pz + qx * py - qy * px + qz * pw
    y[offset + 3] = qw * pw - qx * px - qy * py - qz * pz


@njit(cache=CACHE, error_model="numpy")
def leapfrog_step(
    t: float,
    h: float,
    y: FloatArray,
    dy: FloatArray,
    model: KernelModel,
    mtq: FloatArray,
    currents: FloatArray,
    v_half: FloatArray,
    pos: FloatArray,
    vel: FloatArray,
    frc: FloatArray,
) -> None:
    """One kick-drift-kick (velocity Verlet) step of y in place; `dy` holds dy/dt at (t, y) on entry
    and at (t + h, y_new) on return (one force evaluation per step).

    Velocities (particles, hub, hub body rate) get half a kick, positions and attitude drift a full
    step with the half-step velocities, then the second half kick uses the force at the new
    positions. Velocity-dependent terms (dampers, gyroscopic torque) in that force are evaluated at
    the predicted end velocity v_half + h/2 a_n, which keeps the step second-order.
    """
    nf = model.free.size
    ob = 6 * nf
    half = 0.5 * h
    n3 = np.uint64(3 * nf)  # unsigned indices: no wrap-around test, so the loops vectorise
    # `v_half` keeps the half-step velocities while y holds the predicted end velocities
    # v_half + h/2 a_n for the force evaluation (the velocity-dependent forces see them)
    for i in range(n3):
        iv = n3 + i
        vh = y[iv] + half * dy[iv]  # kick
        v_half[i] = vh
        y[i] += h * vh  # drift
        y[iv] = vh + half * dy[iv]  # predicted end velocity
    for c in range(3):
        vb = y[ob + 3 + c] + half * dy[ob + 3 + c]
        wb = y[ob + 10 + c] + half * dy[ob + 10 + c]
        v_half[n3 + c] = vb
        v_half[n3 + 3 + c] = wb
        y[ob + c] += h * vb
        y[ob + 10 + c] = wb  # the attitude drifts with the half-step body rate
    _rotate_by_body_rate(y, ob + 6, h)
    _normalise_quaternion(y, ob + 6)
    for c in range(3):
        y[ob + 3 + c] = v_half[n3 + c] + half * dy[ob + 3 + c]
        y[ob + 10 + c] = v_half[n3 + 3 + c] + half * dy[ob + 10 + c]
    rhs(t + h, y, dy, model, mtq, currents, pos, vel, frc)
    for i in range(n3):
        y[n3 + i] = v_half[i] + half * dy[n3 + i]  # second half kick
    for c in range(3):
        y[ob + 3 + c] = v_half[n3 + c] + half * dy[ob + 3 + c]
        y[ob + 10 + c] = v_half[n3 + 3 + c] + half * dy[ob + 10 + c]


@njit(cache=CACHE, error_model="numpy")
def leapfrog_advance(
    y: FloatArray,
    t0: float,
    h: float,
    n_steps: int,
    h_last: float,
    model: KernelModel,
    mtq: FloatArray,
    currents: FloatArray,
    check_interval: int,
) -> int:
    """As rk4_advance, with leapfrog_step. The force at the start is evaluated afresh (the command
    may have changed since the last call), so a call costs n_steps + 1 force evaluations."""
    n = y.size
    dy = np.empty(n)
    v_half = np.empty(3 * model.free.size + 6)
    pos = np.zeros((model.n_particles, 3))
    vel = np.zeros((model.n_particles, 3))
    frc = np.zeros((model.n_particles, 3))
    rhs(t0, y, dy, model, mtq, currents, pos, vel, frc)
    for s in range(n_steps):
        leapfrog_step(t0 + s * h, h, y, dy, model, mtq, currents, v_half, pos, vel, frc)
        if (s + 1) % check_interval == 0 and not _all_finite(y):
            return STATUS_NON_FINITE
    if h_last > 0.0:
        leapfrog_step(t0 + n_steps * h, h_last, y, dy, model, mtq, currents, v_half, pos, vel, frc)
    if not _all_finite(y):
        return STATUS_NON_FINITE
    return STATUS_OK
