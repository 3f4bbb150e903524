"""Typed schema of sensors_node's parameters (`sensors_node/params/sensors.yaml` holds the values).

Units are in each key's name and `unit`; sources of the values are in the parameter file's comments
and docs/sensors.md. Checked before any process starts (`sil check`, `sil run`).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from membrane_sil.schema import PpmVector3, Section, SmallAngles3, UnitVector3, Vector3, Vector4, key
from sensors_node.models.errors import FAULT_KINDS
from sensors_node.models.suite import SENSORS

SENSOR_NAMES = SENSORS  # the suite's own list and the error chain's fault kinds: one definition each


class Sampling(Section):
    rate_hz: float = key("output rate", "Hz", gt=0, le=1000)
    latency_s: float = key("delay from the truth instant to the message", "s", ge=0, le=10)


class Gyro(Sampling):
    arw_deg_rthr: float = key("angle random walk N", "deg/sqrt(h)", ge=0)
    bias_instability_deg_hr: float = key("flicker (bias instability) coefficient B", "deg/h", ge=0)
    bias_instability_corr_time_min_s: float = key("shortest correlation time of the flicker bank", "s", gt=0)
    bias_instability_corr_time_max_s: float = key("longest correlation time of the flicker bank", "s", gt=0)
    bias_instability_states_per_decade: int = key(
        "Gauss-Markov states per decade of the bank", "", ge=1, le=10
    )
    rrw_deg_hr_rthr: float = key("rate random walk K", "deg/h/sqrt(h)", ge=0)
    bias_radps: Vector3 = key("constant bias per axis", "rad/s")
    bias_turn_on_std_radps: float = key("run-to-run bias spread drawn from the seed", "rad/s", ge=0)
    scale_factor_ppm: PpmVector3 = key("scale-factor error per axis", "ppm")
    misalignment_rad: SmallAngles3 = key("rotation vector of the triad's mounting error", "rad")
    range_radps: float = key("saturation per axis", "rad/s", gt=0)
    quantization_radps: float = key("output resolution (0 = none)", "rad/s", ge=0)


class StarTracker(Sampling):
    noise_std_rad: float = key("1-sigma cross-boresight noise (sensor x, y)", "rad", ge=0)
    noise_about_boresight_rad: float = key("1-sigma noise about the boresight", "rad", ge=0)
    boresight_body: UnitVector3 = key("boresight direction in the body frame", "")
    misalignment_rad: SmallAngles3 = key("residual mounting error after calibration: fixed part", "rad")
    misalignment_std_rad: float = key(
        "1-sigma per axis of the residual mounting error drawn from the seed at start", "rad", ge=0, le=0.01
    )
    rate_limit_radps: float = key("capture-rate limit: no solution above it", "rad/s", gt=0)
    smear_rate_radps: float = key("star-image speed that doubles the noise variance", "rad/s", gt=0)
    mean_star_radius_rad: float = key(
        "rms star distance from the boresight in the field of view", "rad", gt=0
    )
    sun_exclusion_rad: float = key("Sun exclusion half-angle", "rad", ge=0, le=3.15)
    earth_exclusion_rad: float = key("exclusion angle from the Earth limb", "rad", ge=0, le=3.15)
    earth_radius_m: float = key("Earth radius of the limb geometry", "m", ge=6.0e6, le=6.5e6)
    acquisition_time_s: float = key("time to re-acquire after a dropout or power-on", "s", ge=0)
    quantization: float = key("quaternion component resolution (0 = none)", "", ge=0)


class Magnetometer(Sampling):
    noise_std_t: float = key("1-sigma white noise per axis", "T", ge=0)
    hard_iron_t: Vector3 = key("constant bias (hard iron)", "T")
    bias_random_walk_t_rts: float = key("thermal drift of the bias", "T/sqrt(s)", ge=0)
    scale_factor_ppm: PpmVector3 = key("scale-factor error per axis", "ppm")
    misalignment_rad: SmallAngles3 = key("rotation vector of the mounting error", "rad")
    range_t: float = key("saturation per axis", "T", gt=0)
    quantization_t: float = key("output resolution (0 = none)", "T", ge=0)
    position_body_m: Vector3 = key("sensor position in the body frame", "m")
    mtq_position_body_m: Vector3 = key("MTQ dipole position in the body frame", "m")
    mtq_interference: bool = key("add the MTQ dipole's field at the sensor", "")
    loop_model: Literal["biot_savart", "dipole", "matrix", "off"] = key("field of the membrane loops", "")
    loops_m: list[Vector4] = key(
        "loop rectangles (x_min, y_min, x_max, y_max) at z = 0, body", "m", min_length=1
    )
    loop_coefficients_t_per_a: list[Vector3] = key("field per ampere of each loop (loop_model matrix)", "T/A")


class Gps(Sampling):
    position_noise_std_m: float = key("1-sigma white position noise per axis", "m", ge=0)
    velocity_noise_std_mps: float = key("1-sigma white velocity noise per axis", "m/s", ge=0)
    position_markov_std_m: float = key("1-sigma slowly varying position error", "m", ge=0)
    position_markov_time_s: float = key("its correlation time", "s", gt=0)
    time_error_std_s: float = key("1-sigma time-tag error", "s", ge=0)
    start: Literal["warm", "cold"] = key("which time to first fix applies at power-on", "")
    warm_start_s: float = key("time to first fix, warm start", "s", ge=0)
    cold_start_s: float = key("time to first fix, cold start", "s", ge=0)
    power_on_s: float = key("sim time the receiver is switched on (< 0: before the run starts)", "s")
    max_velocity_mps: float = key("no fix above this speed", "m/s", gt=0)
    position_quantization_m: float = key("position output resolution (0 = none)", "m", ge=0)
    velocity_quantization_mps: float = key("velocity output resolution (0 = none)", "m/s", ge=0)


class MembraneCamera(Sampling):
    noise_std_m: float = key("1-sigma position noise per axis", "m", ge=0)
    particle_indices: list[int] = key("membrane particles tracked (plant particle order)", "", min_length=1)
    bias_m: Vector3 = key("constant calibration offset", "m")
    scale_factor_ppm: PpmVector3 = key("range (focal-length) error per axis", "ppm")
    misalignment_rad: SmallAngles3 = key("camera mounting error", "rad")
    position_body_m: Vector3 = key("camera position in the body frame", "m")
    max_displacement_m: float = key("tracking window per axis; invalid outside", "m", gt=0)
    quantization_m: float = key("output resolution (0 = none)", "m", ge=0)


class SunSensor(Sampling):
    noise_std_rad: float = key("1-sigma angular noise per axis", "rad", ge=0)
    boresight_body: UnitVector3 = key("boresight direction in the body frame", "")
    fov_half_angle_rad: float = key("field-of-view half-angle", "rad", gt=0, le=3.15)
    misalignment_rad: SmallAngles3 = key("constant angular bias (mounting + mean albedo)", "rad")
    scale_factor_ppm: PpmVector3 = key("cell-gain mismatch per axis", "ppm")
    quantization: float = key("unit-vector component resolution (0 = none)", "", ge=0)


class MtqTelemetry(Sampling):
    noise_std_am2: float = key("1-sigma current-sense noise, as dipole", "A m^2", ge=0)
    quantization_am2: float = key("resolution (0 = none)", "A m^2", ge=0)
    range_am2: float = key("saturation per axis", "A m^2", gt=0)


class LoopTelemetry(Sampling):
    noise_std_a: float = key("1-sigma current-sense noise", "A", ge=0)
    quantization_a: float = key("resolution (0 = none)", "A", ge=0)
    range_a: float = key("saturation per loop", "A", gt=0)


class SensorFault(Section):
    """One entry of `sensors.faults`: from `t` (for `duration_s`, or to the end) the sensor is faulty."""

    t: float = key("start time", "s", ge=0)
    sensor: Literal[SENSOR_NAMES] = key("which sensor", "")  # type: ignore[valid-type]
    fault: Literal[FAULT_KINDS] | Literal[False] = key("kind (a bare YAML `off` reads as false)", "")  # type: ignore[valid-type]
    duration_s: float | None = Field(None, gt=0, description="how long (null = to the end)")
    value: Vector3 | None = Field(None, description="bias_step / spike vector, in the sensor's unit")
    velocity: Vector3 | None = Field(None, description="GPS bias_step / spike velocity vector, m/s")
    factor: float | None = Field(None, ge=0, description="noise_scale factor")
    axis: Literal["x", "y", "z"] | None = Field(
        None, description="stuck: only this component of the sensor's main vector (null = all)"
    )

    @model_validator(mode="after")
    def _needs(self) -> SensorFault:
        if self.fault in ("bias_step", "spike") and self.value is None:
            raise ValueError(f"fault '{self.fault}' needs a 'value' vector")
        if self.fault == "noise_scale" and self.factor is None:
            raise ValueError("fault 'noise_scale' needs 'factor' >= 0")
        return self


class SensorsParams(Section):
    gyro: Gyro
    star_tracker: StarTracker
    magnetometer: Magnetometer
    gps: Gps
    membrane_camera: MembraneCamera
    sun_sensor: SunSensor
    mtq_telemetry: MtqTelemetry
    loop_telemetry: LoopTelemetry
    faults: list[SensorFault] = key("fault timeline (docs/sensors.md)", "")
