"""Feed-forward constants, allocation limits, SAFE, modal estimate and the PID on the linear model."""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.allocation import ActuatorLimits, allocate, split_command
from acs_node.control.feedforward import EarthPointingFeedForward
from acs_node.control.membrane_model import MembraneModel
from acs_node.control.modal_estimate import ModalEstimator
from acs_node.control.pseudo_inverse_pid import PidGains, PseudoInversePID
from acs_node.control.safe import SafeController, SafeGains
from membrane_sil import membrane_layout
from membrane_sil import quaternion as Q
from tests.acs_control.orbits import circular_orbit


def test_feedforward_constants_from_our_geometry(model: MembraneModel) -> None:
    ff = EarthPointingFeedForward(model).compute(*circular_orbit(0.0))
    assert ff.mtq_z_am2 == pytest.approx(488.2, abs=0.5)  # thesis 488
    assert ff.current_a == pytest.approx(2.19, abs=0.01)  # thesis 2.42 (other wire layout)
    assert ff.n_o == pytest.approx(9.971e-4, rel=1e-3)
    assert ff.b0_t == pytest.approx(1.928e-5, rel=1e-3)
    ff10 = EarthPointingFeedForward(model).compute(*circular_orbit(10.0))
    assert ff10.mtq_z_am2 == pytest.approx(488.2 / np.cos(np.radians(10.0)), abs=0.5)


def test_feedforward_sign_follows_dipole_sign() -> None:
    m = MembraneModel.from_yaml()
    thesis = EarthPointingFeedForward(m).compute(*circular_orbit(0.0))
    ff = EarthPointingFeedForward(m, axial_dipole_a_m2=-7.72e22).compute(*circular_orbit(0.0))
    assert ff.mtq_z_am2 == -thesis.mtq_z_am2 < 0 and ff.current_a == -thesis.current_a < 0
    with pytest.raises(ValueError, match="axial dipole"):
        EarthPointingFeedForward(m, axial_dipole_a_m2=float("nan"))


@pytest.mark.parametrize("inc_deg", [0.0, 10.0, 99.5])
def test_field_following_feedforward_is_5_9_for_the_aligned_dipole(inc_deg: float) -> None:
    """m_z = n_o w_s I_S / (-B . h) with the dipole model as the field equals (5-9)/(5-10) anywhere on
    the orbit (B . h = -s_E B0 cos i is constant for the aligned dipole), both signs."""
    from acs_node.estimation.field_model import DipoleFieldModel

    m = MembraneModel.from_yaml()
    i = np.radians(inc_deg)
    for sign, m_z in (("thesis", 7.72e22), ("physical", -7.72e22)):
        dipole = DipoleFieldModel(7.72e22, sign)
        closed = EarthPointingFeedForward(m, axial_dipole_a_m2=m_z, loop_share=0.875)
        general = EarthPointingFeedForward(
            m, axial_dipole_a_m2=m_z, loop_share=0.875, field_eci=dipole.field_eci
        )
        r0, v0 = circular_orbit(inc_deg)
        for u in np.linspace(0.0, 2.0 * np.pi, 7):  # along the orbit: rotate (r0, v0) about the normal
            c, s_ = np.cos(u), np.sin(u)
            r = c * r0 + s_ * np.linalg.norm(r0) * np.array([0.0, np.cos(i), np.sin(i)])
            v = c * v0 - s_ * np.linalg.norm(v0) * np.array([1.0, 0.0, 0.0])
            a, b = closed.compute(r, v), general.compute(r, v, 100.0)
            if abs(np.cos(i)) > 0.05:
                assert b.mtq_z_am2 == pytest.approx(a.mtq_z_am2, rel=1e-12)
                assert b.current_a == pytest.approx(a.current_a, rel=1e-12)
            else:  # both floored at |cos i| = 0.05 of the field
                assert np.sign(b.mtq_z_am2) == np.sign(a.mtq_z_am2)


@pytest.mark.parametrize("strategy", ["resolve", "scale"])
def test_allocation_respects_limits(strategy: str) -> None:
    rng = np.random.default_rng(1)
    lim = ActuatorLimits(1000.0, 5.0, strategy)
    for _ in range(200):
        a = rng.normal(size=(10, 4)) * np.array([1e-6, 1e-6, 1e-6, 1e-4])
        f = rng.normal(size=10) * 10 ** rng.uniform(-5, -1)
        off = np.array([0.0, 0.0, rng.uniform(-1500, 1500), rng.uniform(-6, 6)])
        res = allocate(a, f, lim, off)
        assert np.all(np.abs(res.u[:3]) <= 1000.0 + 1e-9) and abs(res.u[3]) <= 5.0 + 1e-12
        if np.any(np.abs(off) > [np.inf, np.inf, 1000, 5]):
            assert res.saturated


def test_allocation_unlimited_is_pseudo_inverse_and_resolve_beats_scale() -> None:
    rng = np.random.default_rng(2)
    a = rng.normal(size=(10, 4))
    f = rng.normal(size=10) * 1e4
    free = allocate(a, f, ActuatorLimits(None, None))
    assert not free.saturated
    assert free.u == pytest.approx(np.linalg.pinv(a) @ f)
    r = allocate(a, f, ActuatorLimits(1000.0, 5.0, "resolve"))
    s = allocate(a, f, ActuatorLimits(1000.0, 5.0, "scale"))
    assert r.saturated and s.saturated and r.residual <= s.residual + 1e-9


def test_weighted_allocation_serves_the_heavy_row_first() -> None:
    """Overdetermined (7 rows, 4 inputs): a large row weight drives that row's residual toward 0."""
    rng = np.random.default_rng(4)
    for _ in range(50):
        a = rng.normal(size=(7, 4))
        f = rng.normal(size=7)
        plain = allocate(a, f, ActuatorLimits(None, None))
        w = np.ones(7)
        w[3] = 30.0
        heavy = allocate(a, f, ActuatorLimits(None, None), row_weights=w)
        r_plain = abs(f[3] - a[3] @ plain.u)
        r_heavy = abs(f[3] - a[3] @ heavy.u)
        assert r_heavy <= r_plain + 1e-12
        assert r_heavy < 0.05 * np.linalg.norm(f) + 1e-12


def test_spin_hold_is_the_safe_spin_law_on_mode_4(model: MembraneModel) -> None:
    """kd on the mass-normalised spin mode = k_s: the commanded torque about z is -k_s I_S (w_z - w_s)."""
    from acs_node.control.controller import Controllers

    ctl = Controllers()
    pid = ctl.pid["nominal"]
    assert pid.spin_hold is not None and pid.spin_hold.band_radps == 0.0
    b = np.array([2.0e-5, 0.5e-5, 0.3e-5])
    est = ctl.estimator.estimate(
        np.array([0.0, 0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.095]), np.array([0.0, 0.0, 1.0]), None, 0.0
    )
    res, force = pid.step(est.z, est.z_dot, b, 0.0, ActuatorLimits(None, None))
    tau_z = float(np.cross(res.u[:3], b)[2])
    expected = -2.0e-3 * model.inertia_spin * (0.095 - model.spin_rate)
    assert force[3] * np.sqrt(model.inertia_spin) == pytest.approx(expected, rel=0.02)
    assert tau_z == pytest.approx(expected, rel=0.1)  # the weighted allocation serves the spin row
    with pytest.raises(ValueError, match="spin hold"):
        Controllers({"nominal": {"spin_hold_gain_per_s": -1.0}})
    # MANEUVER: inside the +-5e-3 rad/s band the spin is free (no demand)
    man = ctl.pid["maneuver"]
    est_in = ctl.estimator.estimate(
        np.array([0.0, 0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.104]), np.array([0.0, 0.0, 1.0]), None, 1.0
    )
    _, f_in = man.step(est_in.z, est_in.z_dot, b, 1.0, ActuatorLimits(None, None))
    assert f_in[3] == 0.0
    est_out = ctl.estimator.estimate(
        np.array([0.0, 0.0, 0.0, 1.0]), np.array([0.0, 0.0, 0.09]), np.array([0.0, 0.0, 1.0]), None, 2.0
    )
    _, f_out = man.step(est_out.z, est_out.z_dot, b, 2.0, ActuatorLimits(None, None))
    beyond = -2.0e-3 * model.inertia_spin * (0.09 - model.spin_rate + 5.0e-3)  # 0.005 rad/s beyond the band
    assert f_out[3] * np.sqrt(model.inertia_spin) == pytest.approx(beyond, rel=0.02)


def test_split_command() -> None:
    m, cur = split_command(np.array([1.0, 2.0, 3.0, 0.5]), 4)
    assert list(cur) == [0.5] * 4 and list(m) == [1.0, 2.0, 3.0]
    _, cur = split_command(np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 0.4]), 4)
    assert list(cur) == [0.1, 0.2, 0.3, 0.4]


def test_safe_damps_transverse_rate_and_keeps_spin(model: MembraneModel) -> None:
    ctl = SafeController(model.inertia_transverse, model.inertia_spin, 0.1, SafeGains())
    b = np.array([1.5e-5, -0.8e-5, 1.0e-5])
    w = np.array([0.01, -0.004, 0.1])
    m, _sat, _ = ctl.command(w, b, 0.0, ActuatorLimits())
    tau = np.cross(m, b)
    assert tau @ np.array([w[0], w[1], 0.0]) < 0  # removes transverse energy
    m2, _, _ = ctl.command(np.array([0.0, 0.0, 0.09]), b, 1.0, ActuatorLimits())
    assert np.cross(m2, b)[2] > 0  # spin below nominal -> spin-up torque
    big, sat, _ = ctl.command(np.array([1.0, 1.0, 0.1]), b, 2.0, ActuatorLimits(1000.0))
    assert sat and np.max(np.abs(big)) <= 1000.0 + 1e-9


def test_modal_estimate_recovers_modes(model: MembraneModel) -> None:
    idx = membrane_layout.edge_indices()
    est = ModalEstimator(model, 10, idx)
    rng = np.random.default_rng(3)
    z_true = np.zeros(10)
    z_true[[4, 5, 6, 7, 8, 9]] = rng.normal(size=6) * 0.05
    q = model.Phi[:, :10] @ z_true
    theta = q[0:3]
    d = (model.measurement_matrix(idx) @ q).reshape(-1, 3) + (model.equilibrium - model.design)[idx]
    # reference frame = eci, target = eci z; body = reference rotated by the (right) perturbation θ
    q_be = Q.from_rotation_vector(np.array([theta[0], theta[1], 0.0]))
    out = est.estimate(q_be, np.array([0.0, 0.0, 0.1]), np.array([0.0, 0.0, 1.0]), d, 0.0)
    assert out.z[4:] == pytest.approx(z_true[4:], abs=2e-3 * 0.05 + 1e-4)


def test_pid_converges_on_linear_model(model: MembraneModel) -> None:
    """Linear modal model (10 modes, n_o = 0) with a field rotating in the spinning frame."""
    n = 10
    pid = PseudoInversePID(model, PidGains.thesis(n))
    _, c, k = model.modal_matrices(n)
    theta0 = np.radians(10.0)
    q0 = np.zeros(model.n_q)
    q0[0] = theta0
    q0[6:] = np.cross(np.array([theta0, 0.0, 0.0]), model.equilibrium[model.free_nodes]).ravel()
    z = model.Phi[:, :n].T @ model.M @ q0
    zd = np.zeros(n)
    inc = np.radians(99.5)
    b0 = 1.928e-5
    tilt = lambda zz: float(np.linalg.norm(model.Phi[:2, :n] @ zz))  # noqa: E731
    t0 = tilt(z)
    dt = 0.5
    lim = ActuatorLimits(None, None)
    for step in range(int(1500 / dt)):
        t = step * dt
        u_arg = 2 * 9.97e-4 * t
        b_orbit = b0 * np.array(
            [
                0.5 * np.sin(inc) * -3 * np.sin(-u_arg),
                0.5 * np.sin(inc) * (-3 * np.cos(-u_arg) + 1),
                -np.cos(inc),
            ]
        )
        cs, sn = np.cos(0.1 * t), np.sin(0.1 * t)
        b_body = np.array([cs * b_orbit[0] + sn * b_orbit[1], -sn * b_orbit[0] + cs * b_orbit[1], b_orbit[2]])
        res, _ = pid.step(z, zd, b_body, t, lim)
        f = pid.input_matrix(b_body) @ res.u
        for _ in range(5):  # semi-implicit Euler substeps
            h = dt / 5
            zd = zd + h * (f - c @ zd - k @ z)
            z = z + h * zd
    assert tilt(z) < 0.3 * t0
