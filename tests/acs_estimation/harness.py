"""Closed-loop-free estimator runs: stand-in rigid spinner truth -> real SensorSuite -> AttitudeEstimator.

Two truth references for the errors (docs/estimator.md, tracker alignment):

* hub truth (`Run.err_body`, `Run.P_pub`): what the flight software publishes, q̂ against the hub's true
  attitude and the effective gyro bias against the body-frame one, E[u] − ω = (I+S)C(θ) ω + b0 + b_rw +
  b_flicker − ω, scored with the published covariance (`est.covariance`: the filter's own plus the
  consider covariance of the tracker alignment). The tracker's mounting residual δ is drawn per seed
  (sensors.yaml misalignment_std_rad), so only an ensemble over seeds tests this one.
* tracker frame (`Run.err`, `Run.P`): the frame the filter estimates, q_ref = q_true ⊗ q_mis and the bias
  E[u] − R(q_mis)ᵀ ω, scored with the filter's own covariance (`est.tracker_frame_covariance`): the
  filter's internal consistency, errors correlated over seconds only (single-seed tests).

The raw angle to q_true is recorded too.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from acs_node.estimation import AttitudeEstimator
from acs_node.estimation.mag_calibration import own_field
from acs_node.estimation.mekf import quat_log, quat_mul
from acs_node.fdir import Fdir
from acs_node.vehicle import load_vehicle, magnetometer_compensation
from membrane_sil import astro
from membrane_sil import params as P
from membrane_sil import quaternion as Q
from sensors_node.models import SensorSuite
from sensors_node.types import Measurement, TruthSample
from sil.scenario import load_scenario
from sim_node.plant_factory import make_plant
from sim_node.plant_interface import ActuatorInput
from sim_node.standin_plant import dipole_field_eci
from tests.conftest import ROOT

STEP_S = 0.1
STEP_NS = 100_000_000
OFF = ActuatorInput(np.zeros(3), np.zeros(4))
SENSOR_PARAMS = P.load_ros_params(ROOT / "sensors_node" / "params" / "sensors.yaml", "sensors_node")
SCENARIO = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml", ["plant_model=standin"])
ACS_PARAMS = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")


def sensor_params(**overrides: Any) -> dict[str, Any]:
    p = copy.deepcopy(SENSOR_PARAMS)
    p.update(overrides)
    return p


def conj(q: np.ndarray) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]])


@dataclass(frozen=True)
class EarthTruth:
    """One sample of `EarthPointingTruth` (the attributes `run` reads from a plant's truth, plus the
    environment and actuator fields a plant's truth does not carry)."""

    hub_attitude_eci: np.ndarray
    hub_angular_velocity_body: np.ndarray
    position_eci: np.ndarray
    velocity_eci: np.ndarray
    magnetic_field_body: np.ndarray
    membrane_positions_body: np.ndarray
    sun_direction_eci: np.ndarray
    in_eclipse: bool
    mtq_dipole_applied: np.ndarray
    loop_currents_applied: np.ndarray


class EarthPointingTruth:
    """Kinematic NOMINAL Earth pointing (thesis §5.2): circular orbit, spin axis (body +z) locked to nadir,
    body x on the orbit normal at t = 0, spinning at `spin_radps` about +z (exact kinematics, no dynamics):

        q(t) = C_lvlh(t) ⊗ exp(ω_s t ẑ),   ω_body = ω_s ẑ + n_o Rz(−ω_s t) x̂,

    C_lvlh = [n̂, nadir × n̂, nadir] (the thesis's LVLH order, as `initial.base_attitude: lvlh`). The star
    tracker (body −z) looks at the zenith. The orbit phase is chosen so that the zenith enters the 30° Sun
    exclusion cone at `blind_start_s` (the Sun from `astro.sun_direction_eci` at the scenario epoch). The
    field is the plant's centred dipole; the actuators hold the NOMINAL feed-forward (MTQ z dipole and a
    common loop current, the values of the full-graph run at i = 0), whose field the magnetometer sees.
    """

    def __init__(
        self,
        inclination_deg: float = 0.0,
        blind_start_s: float = 600.0,
        spin_radps: float = 0.1,
        mtq_z_am2: float = 490.0,
        loop_current_a: float = 2.2,
        sun_cone_rad: float = math.radians(30.0),
    ) -> None:
        pp = SCENARIO.plant_params
        self.mu = float(pp["mu_earth_m3ps2"])
        self.radius = float(pp["earth_radius_m"]) + 1e3 * float(SCENARIO.data["orbit"]["altitude_km"])
        self.n = math.sqrt(self.mu / self.radius**3)
        self.m_e = float(pp["earth_dipole_am2"])
        self.sign = 1.0 if pp["dipole_sign"] == "thesis" else -1.0
        i = math.radians(inclination_deg)
        self.axes = np.array(
            [[1.0, 0.0, 0.0], [0.0, math.cos(i), -math.sin(i)], [0.0, math.sin(i), math.cos(i)]]
        )
        self.epoch_jd = astro.parse_epoch(str(SCENARIO.data["environment"]["epoch_utc"]))
        self.shadow_r = float(SCENARIO.data["environment"]["shadow_earth_radius_m"])
        sun = astro.sun_direction_eci(self.epoch_jd)
        s_o = self.axes.T @ sun  # Sun in the orbit plane axes; zenith at phase u is (cos u, sin u, 0)
        u_sun = math.atan2(s_o[1], s_o[0])
        c = math.cos(sun_cone_rad) / max(1e-9, math.hypot(s_o[0], s_o[1]))
        half = math.acos(min(1.0, c))
        self.u0 = u_sun - half - self.n * blind_start_s
        self.spin = float(spin_radps)
        self.mtq = np.array([0.0, 0.0, float(mtq_z_am2)])
        self.loops = np.full(4, float(loop_current_a))
        self.membrane = (
            make_plant("standin", dict(pp), SCENARIO.data["orbit"], SCENARIO.data["initial"])
            .truth()
            .membrane_positions_body
        )  # rigid flat membrane (the camera is not used here)
        self.t = 0.0

    def advance(self, dt: float, _cmd: Any = None) -> None:
        self.t += dt

    def truth(self) -> EarthTruth:
        t = self.t
        u = self.u0 + self.n * t
        r = self.axes @ (self.radius * np.array([math.cos(u), math.sin(u), 0.0]))
        v = self.axes @ (self.radius * self.n * np.array([-math.sin(u), math.cos(u), 0.0]))
        normal = self.axes[:, 2]
        nadir = -r / np.linalg.norm(r)
        base = np.column_stack([normal, np.cross(nadir, normal), nadir])
        phi = self.spin * t
        q = Q.multiply(Q.from_matrix(base), Q.from_axis_angle([0.0, 0.0, 1.0], phi))
        w = np.array([self.n * math.cos(phi), -self.n * math.sin(phi), self.spin])
        b = Q.rotate_inverse(q, dipole_field_eci(r, self.m_e, self.sign))
        sun = astro.sun_direction_eci(self.epoch_jd + t / 86400.0)
        return EarthTruth(
            q,
            w,
            r,
            v,
            b,
            self.membrane,
            sun,
            astro.in_cylindrical_shadow(r, sun, self.shadow_r),
            self.mtq.copy(),
            self.loops.copy(),
        )


COMPENSATION = magnetometer_compensation(  # what the flight software subtracts (FlightSoftware.compensation)
    load_vehicle(), ACS_PARAMS["magnetometer_compensation"]["enabled"]
)


def dispatch(est: AttitudeEstimator, m: Measurement, own: np.ndarray | None = None) -> None:
    """Hand one measurement to the estimator; `own`: the spacecraft field the flight software subtracts
    from the magnetometer (flight_software.own_field of the command in force)."""
    v = m.value
    if m.sensor == "gyro":
        est.gyro(m.time_ns, v["angular_velocity"])
    elif m.sensor == "star_tracker":
        est.star_tracker(m.time_ns, v["orientation"], v["valid"], v["sigma"])
    elif m.sensor == "magnetometer":
        est.magnetometer(m.time_ns, v["field"] if own is None else v["field"] - own)
    elif m.sensor == "gps":
        est.gps(m.time_ns, v["position"], v["velocity"], v["fix"])
    elif m.sensor == "sun_sensor":
        est.sun_sensor(m.time_ns, v.get("direction", np.zeros(3)), bool(v.get("valid", False)))


@dataclass
class Run:
    """Per-step records after the step's messages were handed over."""

    t: list[float] = field(default_factory=list)
    valid: list[bool] = field(default_factory=list)
    err: list[np.ndarray] = field(default_factory=list)  # 6: attitude (rad, body) vs q_ref, bias (tracker)
    err_body: list[np.ndarray] = field(default_factory=list)  # 6: vs hub truth, body-frame bias
    P_pub: list[np.ndarray] = field(default_factory=list)  # published covariance (alignment considered)
    err_raw: list[float] = field(default_factory=list)  # rad, angle to q_true
    P: list[np.ndarray] = field(default_factory=list)
    st_valid: list[bool] = field(default_factory=list)
    step_wall_s: list[float] = field(default_factory=list)
    fdir_events: list[tuple[float, str]] = field(default_factory=list)
    est: AttitudeEstimator | None = None
    suite: SensorSuite | None = None

    def arrays(self) -> tuple[np.ndarray, ...]:
        """t, valid, tracker-frame error, filter covariance."""
        return np.array(self.t), np.array(self.valid), np.array(self.err), np.array(self.P)

    def body_arrays(self) -> tuple[np.ndarray, ...]:
        """t, valid, error against hub truth, published covariance."""
        return np.array(self.t), np.array(self.valid), np.array(self.err_body), np.array(self.P_pub)


def run(
    duration_s: float,
    seed: int = 1,
    faults: list[dict[str, Any]] | None = None,
    est_params: dict[str, Any] | None = None,
    hook: Any = None,
    timed: bool = False,
    truth: Any = None,
    sensors: dict[str, Any] | None = None,
) -> Run:
    """hook(k, t_s, est, suite) is called before the step's sampling (fault injection, state corruption).

    truth: None = the stand-in rigid spinner of maneuver_10deg.yaml (no actuators); or an object with
    `truth()` / `advance(dt)` such as `EarthPointingTruth` (its Sun, eclipse and actuator fields are
    passed to the sensors, and the flight software's magnetometer compensation is applied). The FDIR of
    acs.yaml runs on the estimator's outputs every step (`Run.fdir_events`). sensors: per-sensor
    parameter overrides merged into sensors.yaml (e.g. {"magnetometer": {"misalignment_rad": [0, 0, 0]}}).
    """
    import time

    if truth is None:
        plant = make_plant(
            "standin", dict(SCENARIO.plant_params), SCENARIO.data["orbit"], SCENARIO.data["initial"]
        )
        sun = Q.rotate(plant.truth().hub_attitude_eci, [1.0, 0.0, 0.0])  # 90 deg from the boresight
    else:
        plant, sun = truth, None
    sp = sensor_params(faults=faults or [])
    for name, over in (sensors or {}).items():
        sp[name] = dict(sp[name]) | over
    suite = SensorSuite(sp, seed)
    # the harness's truth is the thesis world (its aligned dipole): the estimator knows that field
    est = AttitudeEstimator({"field_model": "dipole_thesis"} | (est_params or {}))
    fdir = Fdir(ACS_PARAMS["fdir"])
    gyro = suite.models["gyro"]
    q_mis = suite.models["star_tracker"].q_mis
    R_mis = Q.to_matrix(q_mis)
    out = Run(est=est, suite=suite)
    n = round(duration_s / STEP_S)
    for k in range(n + 1):
        tr = plant.truth()
        t_ns = k * STEP_NS
        if hook is not None:
            hook(k, k * STEP_S, est, suite)
        extra: dict[str, Any] = {"sun_direction_eci": sun}
        if sun is None:
            extra = {
                "sun_direction_eci": tr.sun_direction_eci,
                "in_eclipse": tr.in_eclipse,
                "mtq_dipole_applied": tr.mtq_dipole_applied,
                "loop_currents_applied": tr.loop_currents_applied,
            }
        ts = TruthSample(
            time_ns=t_ns,
            hub_attitude_eci=tr.hub_attitude_eci,
            hub_angular_velocity_body=tr.hub_angular_velocity_body,
            position_eci=tr.position_eci,
            velocity_eci=tr.velocity_eci,
            magnetic_field_body=tr.magnetic_field_body,
            membrane_positions_body=tr.membrane_positions_body,
            **extra,
        )
        msgs = sorted(suite.sample(ts), key=lambda m: m.time_ns)
        own = None  # constant commands here: the command in force is the one applied
        if sun is None:
            own = own_field(COMPENSATION, tr.mtq_dipole_applied, tr.loop_currents_applied)
        w0 = time.perf_counter()
        for m in msgs:
            dispatch(est, m, own)
        if timed:
            out.step_wall_s.append(time.perf_counter() - w0)
        rate = est.rate_body if est.valid else tr.hub_angular_velocity_body
        for ev in fdir.check(
            t_ns,
            rate,
            [(m.time_ns, np.asarray(m.value["angular_velocity"], float)) for m in msgs if m.sensor == "gyro"],
            [m.time_ns for m in msgs if m.sensor == "star_tracker" and m.value["valid"]],
            [m.time_ns for m in msgs if m.sensor == "star_tracker" and m.value["valid"]],
            [],
            np.zeros(3),
            bool(est.diverged),
        ):
            out.fdir_events.append((k * STEP_S, ev))
        w = tr.hub_angular_velocity_body
        u_mean = gyro.lin.matrix @ w + gyro.b0 + gyro.b_rw + gyro.flicker.state.sum(axis=0)
        q_ref = quat_mul(tr.hub_attitude_eci, q_mis)
        qe = est.attitude_eci
        b_hat = est.gyro_bias
        out.t.append(k * STEP_S)
        out.valid.append(est.valid)
        out.err.append(np.concatenate([quat_log(quat_mul(conj(qe), q_ref)), u_mean - R_mis.T @ w - b_hat]))
        out.err_body.append(
            np.concatenate([quat_log(quat_mul(conj(qe), tr.hub_attitude_eci)), u_mean - w - b_hat])
        )
        out.err_raw.append(Q.angle_between(qe, tr.hub_attitude_eci))
        out.P.append(est.tracker_frame_covariance)
        out.P_pub.append(est.covariance)
        out.st_valid.append(suite.models["star_tracker"].ok_since_ns is not None)
        plant.advance(STEP_S, OFF)
    return out


def nees(err: np.ndarray, cov: np.ndarray, idx: slice = slice(0, 6)) -> np.ndarray:
    e = err[:, idx]
    c = cov[:, idx, idx]
    return np.einsum("ni,ni->n", e, np.linalg.solve(c, e[:, :, None])[:, :, 0])
