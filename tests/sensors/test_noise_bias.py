"""Each sensor's white noise σ, bias, scale factor and misalignment match the parameters over long samples."""

from __future__ import annotations

import math

import numpy as np

from membrane_sil import quaternion as Q
from sensors_node.models import design_positions
from sensors_node.models.errors import LinearErrors, rotation_matrix
from sensors_node.models.gps import GpsModel
from sensors_node.models.gyro import GyroModel
from sensors_node.models.magnetometer import MagnetometerModel
from sensors_node.models.membrane_camera import MembraneCameraModel
from sensors_node.models.star_tracker import StarTrackerModel
from sensors_node.models.sun_sensor import SunSensorModel
from tests.sensors.conftest import rng, samples, truth


def test_gyro_bias_noise_scale_misalignment(params: dict) -> None:
    """Mean error = b0 within 2e-6 rad/s (10 % of the smallest bias component; the bias instability
    and walk move it by < 1e-6 in 1000 s); σ = √(reported variance) within 5 %; columns of
    (I + S) C(θ) recovered to 2e-6 from ±1 rad/s rates (20000 samples each: σ_mean 3e-7)."""
    p = params["gyro"]
    g = GyroModel(p, rng(0))
    n = 10000
    y = g.simulate(np.zeros((n, 3)), 0.1)
    assert np.all(np.abs(y.mean(axis=0) - np.asarray(p["bias_radps"])) < 2e-6), y.mean(axis=0)
    var = g.white_variance(0.1) + p["quantization_radps"] ** 2 / 12
    assert np.all(np.abs(y.std(axis=0) / math.sqrt(var) - 1.0) < 0.05)
    K = LinearErrors(np.asarray(p["scale_factor_ppm"]), np.asarray(p["misalignment_rad"])).matrix
    for i in range(3):
        e = np.eye(3)[i]
        plus = g.simulate(np.tile(e, (20000, 1)), 0.1).mean(axis=0)
        minus = g.simulate(np.tile(-e, (20000, 1)), 0.1).mean(axis=0)
        assert np.all(np.abs(0.5 * (plus - minus) - K[:, i]) < 2e-6)
    # the scale-factor error itself is visible: 100 ppm of 1 rad/s = 1e-4 rad/s on the diagonal
    assert abs(K[0, 0] - 1.0 - 1e-4) < 1e-6


def test_gyro_reported_variance(params: dict) -> None:
    g = GyroModel(params["gyro"], rng(0))
    m = g.sample(truth(0.0))
    assert m is not None
    assert math.isclose(m.value["variance"], g.white_variance(0.1) + g.q**2 / 12)


def test_magnetometer_noise_and_hard_iron(params: dict) -> None:
    p = params["magnetometer"]
    mag = MagnetometerModel(p, rng(2))
    b_true = np.array([2.0e-5, -1.0e-5, -3.0e-5])
    y = mag.simulate(np.tile(b_true, (20000, 1)), 0.1)
    expected = mag.lin.apply(b_true) + np.asarray(p["hard_iron_t"])
    assert np.all(np.abs(y.mean(axis=0) - expected) < 2e-8), y.mean(axis=0) - expected  # drift < 1e-8
    sigma = math.sqrt(p["noise_std_t"] ** 2 + p["quantization_t"] ** 2 / 12)
    assert np.all(np.abs(y.std(axis=0) / sigma - 1.0) < 0.05), y.std(axis=0) / sigma
    # scale factor + misalignment: 1000 ppm and mrad rotations change the output by ~1e-8..1e-7 T
    K = mag.lin.matrix
    assert np.allclose(
        K,
        (np.eye(3) + np.diag(np.asarray(p["scale_factor_ppm"]) * 1e-6))
        @ rotation_matrix(p["misalignment_rad"]).T,
    )


def test_magnetometer_drift_is_a_random_walk(params: dict) -> None:
    """Hard-iron drift: var(b(t + T) − b(t)) = σ_w² T (here T = 100 s) within 10 %, noise switched off."""
    p = dict(params["magnetometer"], noise_std_t=0.0, quantization_t=0.0, bias_random_walk_t_rts=1e-8)
    y = MagnetometerModel(p, rng(2)).simulate(np.zeros((100000, 3)), 1.0)
    d = y[100:] - y[:-100]
    ratio = d.var(axis=0) / (1e-8**2 * 100)
    assert np.all(np.abs(ratio - 1.0) < 0.10), ratio


def _rotvec_errors(meas: list, q_true: np.ndarray) -> np.ndarray:
    return np.array(
        [Q.to_rotation_vector(Q.multiply(Q.conjugate(q_true), m.value["orientation"])) for m in meas]
    )


def test_star_tracker_noise_and_misalignment(params: dict) -> None:
    """At rest: error about x, y = 18″, about z (boresight) = 122″ within 5 %; mean = misalignment."""
    p = params["star_tracker"]
    st = StarTrackerModel(p, rng(1))
    q = Q.from_rotation_vector([0.3, -0.2, 0.1])
    out = [m for m in samples(st, 6000, 0.25, q=q) if m.value["valid"]]
    assert len(out) >= 5990
    e = _rotvec_errors(out, q)
    sig = np.array([p["noise_std_rad"], p["noise_std_rad"], p["noise_about_boresight_rad"]])
    assert np.all(np.abs(e.std(axis=0) / sig - 1.0) < 0.05), e.std(axis=0) / sig
    assert np.all(np.abs(e.mean(axis=0) - st.theta_mis) < 3 * sig / math.sqrt(len(e)))
    assert np.allclose(out[0].value["sigma"], sig)


def test_star_tracker_misalignment_drawn_from_the_seed(params: dict) -> None:
    """The residual mounting error: fixed part + misalignment_std_rad · N(0, I), one draw per generator."""
    p = dict(params["star_tracker"], misalignment_rad=[1e-4, 0.0, -1e-4], misalignment_std_rad=1e-4)
    a, b = StarTrackerModel(p, rng(1)), StarTrackerModel(p, rng(1))
    assert np.array_equal(a.theta_mis, b.theta_mis)  # same seed, same vehicle
    draws = np.array([StarTrackerModel(p, rng(s)).theta_mis for s in range(400)]) - [1e-4, 0.0, -1e-4]
    assert np.all(np.abs(draws.mean(axis=0)) < 3e-4 / math.sqrt(400))
    assert np.all(np.abs(draws.std(axis=0) / 1e-4 - 1.0) < 0.15)
    fixed = StarTrackerModel(dict(p, misalignment_std_rad=0.0), rng(1))
    assert np.array_equal(fixed.theta_mis, [1e-4, 0.0, -1e-4])


def test_star_tracker_smear_grows_noise(params: dict) -> None:
    """At the 0.1 rad/s spin (about the boresight) the noise grows by g = √(1 + (r̄ ω / v_s)²) ≈ 2.32."""
    p = params["star_tracker"]
    st = StarTrackerModel(p, rng(1))
    w = np.array([0.0, 0.0, 0.1])
    g = math.sqrt(1.0 + (p["mean_star_radius_rad"] * 0.1 / p["smear_rate_radps"]) ** 2)
    assert math.isclose(st.smear_factor(w), g)
    assert 2.2 < g < 2.4
    out = [m for m in samples(st, 6000, 0.25, w=w) if m.value["valid"]]
    e = _rotvec_errors(out, np.array([0.0, 0.0, 0.0, 1.0]))
    sig = g * np.array([p["noise_std_rad"], p["noise_std_rad"], p["noise_about_boresight_rad"]])
    assert np.all(np.abs(e.std(axis=0) / sig - 1.0) < 0.05), e.std(axis=0) / sig
    assert np.allclose(out[0].value["sigma"], sig)


def test_gps_noise(params: dict) -> None:
    """Position error σ = √(10² + 3²) m, velocity 0.1 m/s, within 5 % (8 h at 1 Hz, after the fix)."""
    p = params["gps"]
    gps = GpsModel(p, rng(3))
    r, v = np.array([7371e3, 0.0, 0.0]), np.array([0.0, 7350.0, 0.0])
    out = [m for m in samples(gps, 8 * 3600, 1.0, r=r, v=v) if m.value["fix"]]
    er = np.array([m.value["position"] for m in out]) - r
    ev = np.array([m.value["velocity"] for m in out]) - v
    s_r = math.hypot(p["position_noise_std_m"], p["position_markov_std_m"])
    assert np.all(np.abs(er.std(axis=0) / s_r - 1.0) < 0.05), er.std(axis=0) / s_r
    assert np.all(np.abs(ev.std(axis=0) / p["velocity_noise_std_mps"] - 1.0) < 0.05)
    assert np.all(np.abs(er.mean(axis=0)) < 1.0)  # zero-mean (GM part: σ_e √(2τ/T) ≈ 0.5 m)
    assert math.isclose(out[0].value["position_sigma_m"], s_r)


def test_sun_sensor_noise_and_bias(params: dict) -> None:
    """Per-axis angular σ = 5°/3 within 5 % (misalignment, scale off); with noise off the error is
    exactly the misalignment rotation."""
    p = dict(params["sun_sensor"], misalignment_rad=[0.0, 0.0, 0.0], scale_factor_ppm=[0.0, 0.0, 0.0])
    ss = SunSensorModel(p, rng(5))
    sun = np.array([0.3, 0.2, 1.0]) / np.linalg.norm([0.3, 0.2, 1.0])
    out = [m.value["direction"] for m in samples(ss, 8000, 0.5, sun=sun)]
    ang = np.degrees(np.arccos(np.clip(np.array(out) @ sun, -1, 1)))
    rms_per_axis = math.sqrt(np.mean(np.radians(ang) ** 2) / 2)
    assert abs(rms_per_axis / p["noise_std_rad"] - 1.0) < 0.05
    assert np.mean(ang < 5.0) > 0.98  # the ±5° data-sheet accuracy
    p = dict(params["sun_sensor"], noise_std_rad=0.0, scale_factor_ppm=[0.0, 0.0, 0.0], quantization=0.0)
    d = SunSensorModel(p, rng(5)).sample(truth(0.0, sun=sun)).value["direction"]
    assert np.allclose(d, rotation_matrix(p["misalignment_rad"]).T @ sun, atol=1e-12)


def test_membrane_camera_noise_and_bias(params: dict) -> None:
    """Flat membrane at its design: mean displacement = bias + scale/misalignment about the camera
    (to 3σ/√n); σ = 1 mm within 5 %."""
    p = params["membrane_camera"]
    cam = MembraneCameraModel(p, rng(4))
    out = np.array([m.value["displacement"] for m in samples(cam, 4000, 1.0)])
    idx = np.asarray(p["particle_indices"])
    design = design_positions()[idx]
    c = np.asarray(p["position_body_m"])
    expected = c + cam.lin.apply(design - c) + np.asarray(p["bias_m"]) - design
    assert np.all(np.abs(out.mean(axis=0) - expected) < 3 * p["noise_std_m"] / math.sqrt(4000) + 1e-4)
    s = out.std(axis=0) / math.sqrt(p["noise_std_m"] ** 2 + p["quantization_m"] ** 2 / 12)
    assert np.all(np.abs(s - 1.0) < 0.05), s
