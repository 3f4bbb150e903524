"""Typed schema of acs_node's parameters (`acs_node/params/acs.yaml` holds the values).

The sources of the values and the tuning reasons are in the parameter file's comments,
docs/estimator.md and docs/control.md.
"""

from __future__ import annotations

from typing import Literal

from membrane_sil.schema import Section, Vector3, key

Gains = list[float] | None


class Limits(Section):
    mtq_dipole_am2: float = key("MTQ dipole limit per axis", "A m^2", gt=0)
    loop_current_a: float = key("membrane loop current limit", "A", gt=0)


class OpenLoop(Section):
    enabled: bool = key("constant actuator command instead of the control laws (limits still apply)", "")
    mtq_dipole_am2: Vector3 = key("open-loop MTQ dipole, body", "A m^2")
    loop_current_a: float = key("open-loop current, the same in every loop", "A")


class MagnetometerCompensation(Section):
    enabled: bool = key(
        "subtract the spacecraft's own fields (from the commands; vehicle.yaml) from magnetometer samples",
        "",
    )


class Fdir(Section):
    max_rate_radps: float = key("body rate magnitude beyond which the ACS goes to SAFE", "rad/s", gt=0)
    sensor_timeout_s: float = key("no gyro sample for this long: SAFE", "s", gt=0)
    star_tracker_timeout_s: float = key(
        "no valid tracker solution nor reported exclusion for this long: SAFE", "s", gt=0
    )
    mtq_residual_am2: float = key("MTQ telemetry vs command: absolute tolerance", "A m^2", ge=0)
    mtq_residual_fraction: float = key(
        "MTQ telemetry vs command: tolerance as a fraction of |command|", "", ge=0
    )
    mtq_residual_samples: int = key(
        "consecutive samples beyond tolerance that declare an actuator fault", "", ge=1
    )
    star_tracker_no_attitude_timeout_s: float = key(
        "no valid tracker solution, whatever its status, for this long: SAFE", "s", gt=0
    )
    gyro_stuck_samples: int = key("an axis repeating one value for this many samples: SAFE", "", ge=2)
    attitude_check_threshold_deg: float = key(
        "estimate vs magnetometer: mean residual angle that declares a fault (0 = off)", "deg", ge=0
    )
    attitude_check_window_s: float = key("window of the attitude check's mean", "s", gt=0)
    loop_residual_a: float = key("loop-current telemetry vs command: absolute tolerance", "A", ge=0)
    loop_residual_fraction: float = key(
        "loop-current telemetry vs command: tolerance as a fraction of |command|", "", ge=0
    )
    loop_residual_samples: int = key(
        "consecutive loop-current samples beyond tolerance that declare an actuator fault", "", ge=1
    )
    gps_timeout_s: float = key("no accepted GPS fix for this long: warning (mode kept)", "s", gt=0)
    clear_time_s: float = key("time a condition must stay false before its fault clears", "s", ge=0)


class Estimator(Section):
    gyro_arw_rad_rts: float = key("gyro angle random walk sigma_v", "rad/sqrt(s)", ge=0)
    gyro_rrw_rad_s15: float = key("gyro rate random walk sigma_u", "rad/s^1.5", ge=0)
    gyro_sample_timing: Literal["instantaneous", "interval_mean"] = key("what a gyro sample represents", "")
    initial_bias_radps: Vector3 = key("gyro bias estimate at (re)initialisation", "rad/s")
    initial_bias_sigma_radps: float = key("1-sigma prior of the gyro bias", "rad/s", gt=0)
    gyro_spin_coefficient_sigma: float = key(
        "1-sigma prior of the gyro spin-rate coefficient (0 = 6 states)", "", ge=0
    )
    initial_attitude_sigma_floor_rad: float = key("lower bound on the initial attitude 1-sigma", "rad", gt=0)
    star_tracker_sigma_scale: float = key("multiplier on the tracker's claimed sigma", "", gt=0)
    magnetometer_sigma_t: float = key(
        "1-sigma per axis of a calibrated magnetometer sample in backup", "T", gt=0
    )
    use_magnetometer: bool = key("apply magnetometer updates", "")
    magnetometer_backup_only: bool = key("no magnetometer updates while the star tracker is active", "")
    star_tracker_timeout_s: float = key(
        "no accepted tracker update for this long = tracker inactive", "s", gt=0
    )
    mag_calibration: Literal["affine", "bias", "off"] = key("in-flight magnetometer calibration", "")
    mag_cal_prior_linear_sigma: float = key(
        "1-sigma prior of each element of the scale/misalignment E", "", ge=0
    )
    mag_cal_prior_bias_sigma_t: float = key("1-sigma prior of the magnetometer bias c", "T", ge=0)
    mag_cal_noise_t: float = key("1-sigma per-sample noise of the calibration", "T", gt=0)
    mag_cal_bias_random_walk_t_rts: float = key("random walk of c", "T/sqrt(s)", ge=0)
    mag_cal_max_attitude_sigma_rad: float = key(
        "calibrate only while the attitude 1-sigma is below this", "rad", gt=0
    )
    mag_cal_error_inflation: float = key(
        "weight of the calibration's own error in the backup variance", "", ge=0
    )
    gate_nis_star_tracker: float = key("NIS gate of a star-tracker update (3 dof)", "", gt=0)
    gate_nis_magnetometer: float = key("NIS gate of a magnetometer update (3 dof)", "", gt=0)
    nis_window_star_tracker: int = key("accepted tracker updates in the windowed NIS test", "", ge=1)
    nis_window_magnetometer: int = key("accepted magnetometer updates in the windowed NIS test", "", ge=1)
    nis_window_probability: float = key("chi-square quantile of the windowed NIS test", "", gt=0, lt=1)
    nis_max_rejections: int = key(
        "consecutive gated-out updates of one sensor that declare divergence", "", ge=1
    )
    reacquisition_samples: int = key("consistent returning tracker solutions that re-initialise", "", ge=2)
    reacquisition_probability: float = key("chi-square quantile their spread must stay below", "", gt=0, lt=1)
    reacquisition_max_s: float = key(
        "inconsistent returning solutions for this long count as divergence", "s", gt=0
    )
    reset_keeps_bias: bool = key("keep the bias estimate across a reset", "")
    reset_calibration_gate_sigma: float = key(
        "a reset keeps the gyro calibration only within this many prior sigmas (0: always)", "", ge=0
    )
    history_s: float = key("input history kept for late measurements", "s", gt=0)
    nis_log_length: int = key("entries kept in the NIS log", "", ge=1)
    field_dipole_moment_a_m2: float = key("on-board field model: |m_E|", "A m^2", gt=0)
    field_model: Literal["dipole_thesis", "dipole", "igrf"] = key(
        "on-board field model: the thesis's dipole (+z_in), the physical dipole (-z_in) or IGRF-14", ""
    )
    field_igrf_max_degree: int = key("on-board IGRF: highest degree", "", ge=1, le=13)
    orbit_mu_m3ps2: float = key("on-board orbit propagation: G M_E", "m^3/s^2", gt=0)
    orbit_step_s: float = key("maximum RK4 step of the on-board orbit propagation", "s", gt=0)
    orbit_max_age_s: float = key("a GPS fix is propagated at most this long", "s", gt=0)
    gps_gate_m: float = key("orbit-consistency gate of a GPS fix (0 = off)", "m", ge=0)
    gps_gate_velocity_mps: float = key("growth of the GPS gate with the held fix's age", "m/s", ge=0)
    gps_gate_accel_mps2: float = key("unmodelled acceleration in the GPS gate", "m/s^2", ge=0)
    gps_max_rejections: int = key(
        "consecutive rejected GPS fixes after which the receiver is believed", "", ge=0
    )
    magnetometer_magnitude_gate_t: float = key(
        "field-magnitude check: |b| vs the model's |B| beyond this rejects the sample (0 = off)", "T", ge=0
    )


class ControlLimits(Section):
    strategy: Literal["resolve", "scale"] = key("saturation: fix saturated inputs and re-solve, or scale", "")
    rcond: float = key("relative singular-value cut-off of the pseudo-inverse", "", gt=0, lt=1)


class Pid(Section):
    gain_scale: float = key("multiplier on the PID gains", "", ge=0)
    kp: Gains = key("proportional gains per mode (null = thesis Table 5-1)", "")
    kd: Gains = key("derivative gains per mode (null = thesis Table 5-1)", "")
    ki: Gains = key("integral gains per mode (null = thesis Table 5-1)", "")
    spin_hold_gain_per_s: float = key("spin hold k_s on the rigid spin mode", "1/s", ge=0)
    spin_hold_weight: float = key("allocation weight of the spin row beyond the band", "", gt=0)
    spin_hold_band_radps: float = key("spin-rate band inside which the spin is free", "rad/s", ge=0)


class Maneuver(Pid):
    pass


class Nominal(Pid):
    feedforward: bool = key("apply the (5-9)/(5-10) feed-forward torque", "")
    feedback: bool = key("apply the PID feedback", "")
    feedforward_split: Literal["thesis", "vibration_free"] = key("MTQ / loop split of the feed-forward", "")
    loop_share: float | None = key(
        "loops' fraction of the membrane share, by hand (null = from the split)", "", ge=0
    )


class Safe(Section):
    law: Literal["rate", "bdot"] = key(
        "SAFE law: nutation damping + spin hold, or spin-compensated B-dot", ""
    )
    nutation_gain_per_s: float = key("nutation damping gain", "1/s", ge=0)
    spin_gain_per_s: float = key("spin hold gain", "1/s", ge=0)
    bdot_gain: float = key("B-dot gain", "A m^2 s/T", ge=0)


class ModalEstimator(Section):
    camera_indices: list[int] | None = key("camera particles used (null = the 40 outer-edge nodes)", "")
    attitude_weight_m: float = key("weight of the rigid rotation in the modal fit", "m", gt=0)
    rate_filter_s: float = key("time constant of the modal-rate filter", "s", gt=0)


class Control(Section):
    n_modes: int = key("retained unconstrained membrane modes", "", ge=1, le=100)
    current_mode: Literal["common", "per_loop"] = key(
        "allocation inputs: one common loop current or one per loop", ""
    )
    limits: ControlLimits
    maneuver: Maneuver
    nominal: Nominal
    safe: Safe
    estimator: ModalEstimator


class AcsParams(Section):
    loop_count: int = key("membrane current loops", "", ge=1)
    limits: Limits
    open_loop: OpenLoop
    magnetometer_compensation: MagnetometerCompensation
    fdir: Fdir
    estimator: Estimator
    control: Control
