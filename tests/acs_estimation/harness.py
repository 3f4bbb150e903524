"""Closed-loop-free estimator runs: stand-in rigid spinner truth -> real SensorSuite -> AttitudeEstimator.

Truth reference for the errors. The filter can only see the star tracker's frame: its constant mounting
misalignment q_mis (10-20 arcsec, sensors.yaml) is a calibration item, unobservable without a second
attitude reference. So NEES uses q_ref = q_true ⊗ q_mis, and the "true bias" is the gyro's effective bias
in that frame, E[u] − R(q_mis)ᵀ ω = (I+S)C(θ) ω + b0 + b_rw + b_flicker − R(q_mis)ᵀ ω (the triad
misalignment and scale factor times the constant spin rate act as a bias). The raw error against
q_true (misalignment included) is recorded too.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from acs_node.estimation import AttitudeEstimator
from acs_node.estimation.mekf import quat_log, quat_mul
from membrane_sil import params as P
from membrane_sil import quaternion as Q
from membrane_sil.scenario import load_scenario
from sensors_node.models import SensorSuite
from sensors_node.types import Measurement, TruthSample
from sim_node.plant_factory import make_plant
from sim_node.plant_interface import ActuatorInput
from tests.conftest import ROOT

STEP_S = 0.1
STEP_NS = 100_000_000
OFF = ActuatorInput(np.zeros(3), np.zeros(4))
SENSOR_PARAMS = P.load_ros_params(ROOT / "sensors_node" / "params" / "sensors.yaml", "sensors_node")
SCENARIO = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml", ["plant_model=standin"])


def sensor_params(**overrides: Any) -> dict[str, Any]:
    p = copy.deepcopy(SENSOR_PARAMS)
    p.update(overrides)
    return p


def conj(q: np.ndarray) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]])


def dispatch(est: AttitudeEstimator, m: Measurement) -> None:
    v = m.value
    if m.sensor == "gyro":
        est.gyro(m.time_ns, v["angular_velocity"])
    elif m.sensor == "star_tracker":
        est.star_tracker(m.time_ns, v["orientation"], v["valid"], v["sigma"])
    elif m.sensor == "magnetometer":
        est.magnetometer(m.time_ns, v["field"])
    elif m.sensor == "gps":
        est.gps(m.time_ns, v["position"], v["velocity"], v["fix"])
    elif m.sensor == "sun_sensor":
        est.sun_sensor(m.time_ns, v.get("direction", np.zeros(3)), bool(v.get("valid", False)))


@dataclass
class Run:
    """Per-step records after the step's messages were handed over."""

    t: list[float] = field(default_factory=list)
    valid: list[bool] = field(default_factory=list)
    err: list[np.ndarray] = field(default_factory=list)  # 6: attitude (rad, body) vs q_ref, bias
    err_raw: list[float] = field(default_factory=list)  # rad, angle to q_true
    P: list[np.ndarray] = field(default_factory=list)
    st_valid: list[bool] = field(default_factory=list)
    step_wall_s: list[float] = field(default_factory=list)
    est: AttitudeEstimator | None = None
    suite: SensorSuite | None = None

    def arrays(self) -> tuple[np.ndarray, ...]:
        return np.array(self.t), np.array(self.valid), np.array(self.err), np.array(self.P)


def run(
    duration_s: float,
    seed: int = 1,
    faults: list[dict[str, Any]] | None = None,
    est_params: dict[str, Any] | None = None,
    hook: Any = None,
    timed: bool = False,
) -> Run:
    """hook(k, t_s, est, suite) is called before the step's sampling (fault injection, state corruption)."""
    import time

    plant = make_plant(
        "standin", dict(SCENARIO.plant_params), SCENARIO.data["orbit"], SCENARIO.data["initial"]
    )
    suite = SensorSuite(sensor_params(faults=faults or []), seed)
    est = AttitudeEstimator(est_params)
    gyro = suite.models["gyro"]
    q_mis = suite.models["star_tracker"].q_mis
    R_mis = Q.to_matrix(q_mis)
    sun = Q.rotate(plant.truth().hub_attitude_eci, [1.0, 0.0, 0.0])  # 90 deg from the boresight
    out = Run(est=est, suite=suite)
    n = round(duration_s / STEP_S)
    for k in range(n + 1):
        tr = plant.truth()
        t_ns = k * STEP_NS
        if hook is not None:
            hook(k, k * STEP_S, est, suite)
        ts = TruthSample(
            time_ns=t_ns,
            hub_attitude_eci=tr.hub_attitude_eci,
            hub_angular_velocity_body=tr.hub_angular_velocity_body,
            position_eci=tr.position_eci,
            velocity_eci=tr.velocity_eci,
            magnetic_field_body=tr.magnetic_field_body,
            membrane_positions_body=tr.membrane_positions_body,
            sun_direction_eci=sun,
        )
        msgs = sorted(suite.sample(ts), key=lambda m: m.time_ns)
        w0 = time.perf_counter()
        for m in msgs:
            dispatch(est, m)
        if timed:
            out.step_wall_s.append(time.perf_counter() - w0)
        w = tr.hub_angular_velocity_body
        b_true = gyro.lin.matrix @ w + gyro.b0 + gyro.b_rw + gyro.flicker.state.sum(axis=0) - R_mis.T @ w
        q_ref = quat_mul(tr.hub_attitude_eci, q_mis)
        qe = est.attitude_eci
        out.t.append(k * STEP_S)
        out.valid.append(est.valid)
        out.err.append(np.concatenate([quat_log(quat_mul(conj(qe), q_ref)), b_true - est.gyro_bias]))
        out.err_raw.append(Q.angle_between(qe, tr.hub_attitude_eci))
        out.P.append(est.covariance)
        out.st_valid.append(suite.models["star_tracker"].ok_since_ns is not None)
        plant.advance(STEP_S, OFF)
    return out


def nees(err: np.ndarray, cov: np.ndarray, idx: slice = slice(0, 6)) -> np.ndarray:
    e = err[:, idx]
    c = cov[:, idx, idx]
    return np.einsum("ni,ni->n", e, np.linalg.solve(c, e[:, :, None])[:, :, 0])
