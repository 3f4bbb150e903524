# acs_node parameters (schema: acs_node/schema.py): modes and FDIR, actuator limits, the attitude estimator (docs/estimator.md)
# and the control laws (docs/control.md). What the flight software knows of the vehicle (mass properties,
# the membrane model it linearises, loop areas, magnetometer coupling, star-tracker mounting) is the flight
# configuration acs_node/params/vehicle.yaml (the run's params/vehicle.yaml; docs/flight_configuration.md).
acs_node:
  ros__parameters:
    loop_count: 4
    limits:
      mtq_dipole_am2: 1000.0      # per axis (issue 4 default: realistic MTQ)
      loop_current_a: 5.0
    open_loop:                    # constant actuator command instead of the control laws (thesis open-loop
      enabled: false              # cases, Table 4-5 and the 5.2 feed-forward); limits still apply
      mtq_dipole_am2: [0.0, 0.0, 0.0]
      loop_current_a: 0.0         # the same current in every loop, A
    magnetometer_compensation:    # subtract the spacecraft's own fields (known from the commands) before the
      enabled: true               # estimator uses a magnetometer sample; the coupling (MTQ and loop
                                  # geometry, a ground calibration) is the flight configuration's
                                  # magnetometer_coupling (acs_node/params/vehicle.yaml)
    fdir:
      max_rate_radps: 0.5         # body rate magnitude beyond which the ACS goes to SAFE
      sensor_timeout_s: 5.0       # no gyro sample for this long -> SAFE
      star_tracker_timeout_s: 1200.0  # s with neither a valid star-tracker solution nor a reported
                                  # exclusion (StarTrackerAttitude.status: Sun/Earth cone, capture rate,
                                  # re-acquisition) -> SAFE; longer than the 600 s silent outage the
                                  # filter must ride through. Predicted blinding (~1050 s per orbit at
                                  # i = 0, longer at i = 10 deg off nadir) does not count.
      mtq_residual_am2: 50.0      # MTQ telemetry vs command: absolute tolerance, A m^2 ...
      mtq_residual_fraction: 0.1  # ... plus this fraction of |command|
      mtq_residual_samples: 5     # consecutive samples beyond tolerance -> actuator fault
      star_tracker_no_attitude_timeout_s: 1800.0  # s without a valid solution whatever the status word
                                  # says (an ACQUIRING or excluded tracker that never recovers) -> SAFE;
                                  # above the longest predicted exclusion in NOMINAL: the 30 deg Sun cone
                                  # widened by the 20 deg NOMINAL may leave nadir (docs/control.md), 2 x 50
                                  # deg of 360 per 6301 s orbit = 1750 s (docs/faults.md)
      gyro_stuck_samples: 50      # an axis repeating one value for 50 samples (5 s at 10 Hz) -> SAFE;
                                  # a live axis repeats with p ~ 0.3 per sample (noise 0.9 LSB): 0.3^49
      attitude_check_threshold_deg: 5.0  # deg: estimate vs magnetometer, mean residual angle -> SAFE;
                                  # 0 = off. Budget ~1.5 deg (hard iron, misalignment, own-field
                                  # compensation, model; docs/faults.md), so a tracker frame error above
                                  # ~6 deg is caught
      attitude_check_window_s: 60.0  # s: the mean is over this window (latency <= the window)
      loop_residual_a: 0.25       # loop-current telemetry vs command: absolute tolerance, A ...
      loop_residual_fraction: 0.1 # ... plus this fraction of |command| (telemetry noise 0.01 A: 25 sigma)
      loop_residual_samples: 5    # consecutive samples beyond tolerance -> actuator fault (0.5 s)
      gps_timeout_s: 60.0         # s without an accepted GPS fix after the first -> warning (level 1,
                                  # the mode is kept: the orbit is propagated on board); 60 missed 1 Hz
                                  # fixes, the receiver's warm time to first fix [FF: 60 s]
      clear_time_s: 30.0          # s a condition must stay false before its fault clears (hysteresis);
                                  # SAFE is held, and leaving it refused, until then
    estimator:
      gyro_arw_rad_rts: 2.13e-05             # rad/s^0.5 sigma_v: 0.07 deg/sqrt(hr) ARW [SN] (2.036e-5) plus the
                                             # 0.004 deg/s quantisation at 10 Hz, q^2 dt/12 [SN]: rss 2.13e-5
      gyro_rrw_rad_s15: 3.0e-08              # rad/s^1.5 sigma_u [tuned]: the 3.2e-10 RRW [SN, CJ] is far below
                                             # the 0.1 deg/hr flicker floor [SN]; 3e-8 covers it (bias NEES runs)
      gyro_sample_timing: instantaneous      # instantaneous: a gyro sample is the rate at its stamp (sensors_node
                                             # samples (I+S)C w(t_k) at the truth step, QRS11 analogue rate
                                             # sensors [SN]), propagated with the trapezoid of two samples |
                                             # interval_mean: the sample is the mean rate over its interval
      initial_bias_radps: [0.0, 0.0, 0.0]    # rad/s bias estimate at (re)initialisation [choice]
      initial_bias_sigma_radps: 2.0e-04      # rad/s 1-sigma prior [choice]: 10 deg/hr turn-on [AN] plus the
                                             # 1 mrad triad misalignment x 0.1 rad/s spin (1e-4, seen as bias)
      gyro_spin_coefficient_sigma: 1.5e-03   # rad/s per rad/s, 1-sigma prior of each element of k, the gyro
                                             # rate error per unit body-z rate (triad misalignment + z scale
                                             # factor: the spin column of the error matrix) [SN: ~1 mrad
                                             # misalignment, 100 ppm scale factor, rounded up]; learned when
                                             # the spin rate changes; 0 = bias-only filter (the 6-state MEKF)
      initial_attitude_sigma_floor_rad: 1.0e-04  # rad lower bound on the initial attitude 1-sigma (the first
                                             # star-tracker quaternion's claimed sigma is used above it) [choice]
      star_tracker_sigma_scale: 1.0          # multiplier on the tracker's claimed sigma (smear included) [SN]
      magnetometer_sigma_t: 2.5e-07          # T 1-sigma per axis of a calibrated sample in backup [tuned, NEES of
                                             # the i = 0 noon blind spell]: 1.04e-7 noise + quantisation [SN]
                                             # plus the correlated residual after calibration (tracker-roll
                                             # error learned into E, ~5e-9 T over ~100 s: white-equivalent at
                                             # 10 Hz 5e-9 sqrt(2 x 100 s / 0.1 s) = 2.2e-7); was 1e-6 T with
                                             # the uncalibrated 2 mrad / 0.1 % errors
      use_magnetometer: true                 # bool: apply magnetometer updates
      magnetometer_backup_only: true         # bool: no magnetometer updates while the star tracker is active
                                             # (the residual calibration errors are correlated over the spin;
                                             # they would bias the roll estimate): it only calibrates then
      star_tracker_timeout_s: 2.0            # s without an accepted star-tracker update = tracker inactive
      mag_calibration: affine                # affine: learn hard iron + drift c and the 3x3 scale/misalignment
                                             # E of b_m = (I+E) b + c against the tracker attitude | bias: c
                                             # only | off (mag_calibration.py, docs/estimator.md)
      mag_cal_prior_linear_sigma: 3.0e-03    # 1-sigma prior of each element of E [SN: 2 mrad misalignment,
                                             # 0.1 % scale factor, rounded up]
      mag_cal_prior_bias_sigma_t: 1.0e-06    # T 1-sigma prior of c [choice: > the 3.9e-7 T hard iron, SN]
      mag_cal_noise_t: 1.5e-07               # T 1-sigma per-sample noise of the calibration [SN: 1e-7 noise
                                             # + 2.9e-8 quantisation = 1.04e-7, raised for the correlated
                                             # tracker-attitude error]
      mag_cal_bias_random_walk_t_rts: 2.0e-10  # T/sqrt(s) drift of c [SN bias_random_walk_t_rts]
      mag_cal_max_attitude_sigma_rad: 1.0e-03  # rad: learn only while the attitude 1-sigma is below this
                                             # (and an accepted tracker update is < star_tracker_timeout_s old)
      mag_cal_error_inflation: 1000.0        # k: the calibration's own error variance h'P_c h (constant in
                                             # body axes) enters the backup variance as k h'P_c h, i.e. as
                                             # white noise correlated over k samples [choice: 100 s at 10 Hz]
      gate_nis_star_tracker: 30.0            # NIS gate, 3 dof [choice: chi2(3) 0.99999 quantile = 25.9]
      gate_nis_magnetometer: 30.0            # NIS gate, 3 dof [choice: as above]
      nis_window_star_tracker: 40            # accepted updates in the windowed NIS (10 s at 4 Hz) [choice]
      nis_window_magnetometer: 100           # accepted updates (10 s at 10 Hz) [choice]
      nis_window_probability: 0.99999        # chi2(N dof) quantile the windowed NIS sum is tested against
      nis_max_rejections: 8                  # consecutive gated-out updates of one sensor that declare divergence
      reacquisition_samples: 4               # tracker solutions after an outage (no accepted update for more
                                             # than star_tracker_timeout_s) that are gated out but agree with
                                             # each other: re-initialise the attitude from them [choice: 1 s]
      reacquisition_probability: 0.999       # chi2(3(N-1)) quantile their weighted spread must stay below
      reacquisition_max_s: 60.0              # s of inconsistent returning solutions after which the run of
                                             # rejections counts as a divergence again [choice]
      reset_keeps_bias: true                 # bool: keep the bias estimate across a reset (covariance re-set)
      reset_calibration_gate_sigma: 5.0      # a reset keeps b and k only within this many prior sigmas of
                                             # the prior on every element (0 = always) [choice: a learnt bias
                                             # is well inside 3 sigma; a 10 deg tracker frame error looks like
                                             # 85 sigma, docs/estimator.md]
      history_s: 1.0                         # s of input history kept for late measurements [>= the 0.25 s
                                             # star-tracker latency + one 0.1 s step, SN]
      nis_log_length: 100000                 # entries kept in nis_log (telemetry / tests)
      field_dipole_moment_a_m2: 7.72e+22     # A m^2 |m_E| [TH]
      field_model: igrf                      # on-board field model (estimation/field_model.py): igrf (IGRF-14
                                             # synthesised on board from the coefficient table) | dipole
                                             # (physical sign, -z_in) | dipole_thesis (+z_in, the thesis world)
      field_igrf_max_degree: 13              # on-board IGRF: highest degree (a flight model may carry fewer)
      orbit_mu_m3ps2: 3.98199e+14            # m^3/s^2 G M_E = 6.67e-11 x 5.97e24 [TH; as sim_node standin]
      orbit_step_s: 5.0                      # s maximum RK4 step of the two-body propagation [choice]
      orbit_max_age_s: 3600.0                # s a fix is propagated at most this long [choice]
      gps_gate_m: 200.0                      # m orbit-consistency gate of a GPS fix (orbit.py), 0 = off:
                                             # 10 m per axis on both fixes [FF] is 24 m rss, x 8 [choice]
      gps_gate_velocity_mps: 0.5             # m/s its growth with the held fix's age: 5 x the 0.1 m/s
                                             # velocity noise [choice]
      gps_gate_accel_mps2: 0.03              # m/s^2 unmodelled acceleration: J2 truth vs the on-board two-body
                                             # measured 3873 m after a 660 s GPS gap (fault_gps_loss), i.e.
                                             # 1/2 a t^2 with a = 0.0178; x 1.7 [J2 alone at 1000 km 8.9e-3]
      gps_max_rejections: 30                 # consecutive rejected fixes after which the receiver is
                                             # believed (30 s at 1 Hz) [choice]
      magnetometer_magnitude_gate_t: 5.0e-06 # T |b| (own fields removed) vs the model's |B| at the known
                                             # position: a larger miss rejects the sample, 0 = off
                                             # [measured max 1.98e-6 T over the realistic maneuver and
                                             # NOMINAL orbit, x 2.5: docs/faults.md]
    control:
      n_modes: 10                 # retained unconstrained modes (thesis analyses use 10)
      current_mode: common        # common: inputs [m_bx, m_by, m_bz, I]; per_loop: [m_b, I_1..I_4]
      limits:                     # values: acs_node limits above (one place); how to saturate:
        strategy: resolve         # resolve (fix saturated inputs, re-solve) | scale
        rcond: 1.0e-6             # relative singular-value cut-off of the pseudo-inverse
      maneuver:                   # §9.2 pseudo-inverse PID; null = Table 5-1 gains
        gain_scale: 1.0
        kp: null
        kd: null
        ki: null
        spin_hold_gain_per_s: 2.0e-3  # k_s on mode 4 (Table 5-1: 0): torque -k_s I_S (w_z - w_s - band)
        spin_hold_weight: 10.0    # allocation weight of the spin row beyond the band (1 = like every mode)
        spin_hold_band_radps: 5.0e-3  # inside +-5 % of w_s the spin is free: the transverse demand may
                                  # borrow it (the thesis's allocation); docs/control.md, spin hold
      nominal:                    # §9.1 feed-forward + pseudo-inverse PID toward nadir
        gain_scale: 1.0
        kp: null
        kd: null
        ki: null
        feedforward: true
        feedback: true
        feedforward_split: vibration_free  # how the (5-9)/(5-10) torque n_o w_s I_S / (B0 cos i) is split between
                                  # MTQ (hub) and loops (membrane). thesis: loops carry the membrane share
                                  # 2 sum m x^2 (kappa = 1, 488 A m^2 / 2.19 A; forced corner amplitude
                                  # 0.22 m, the loop perimeter force does not match the membrane's
                                  # mass-distributed inertial load). vibration_free: kappa from the FSW's
                                  # linear model at start-up, minimising the forced out-of-plane response
                                  # of the camera nodes (kappa = 0.875: 550 A m^2 / 1.92 A; docs/control.md)
        spin_hold_gain_per_s: 2.0e-3  # as SAFE's k_s; without it the least-squares allocation pumps the spin
                                  # (i = 10 deg: 0.10 -> 0.25 rad/s in one orbit, docs/control.md)
        spin_hold_weight: 10.0    # the spin row is served first when the 4 inputs cannot serve every mode
        spin_hold_band_radps: 0.0 # no free band in NOMINAL
        loop_share: null          # kappa (dimensionless) fixed by hand: the loops' fraction of the membrane
                                  # share; overrides feedforward_split when set (null = from the split)
      safe:
        law: rate                 # rate (nutation damping + spin hold) | bdot (spin-compensated B-dot)
        nutation_gain_per_s: 0.05
        spin_gain_per_s: 2.0e-3
        bdot_gain: 2.0e8
      estimator:
        camera_indices: null      # null = the 40 outer-edge grid nodes (membrane_layout.edge_indices)
        attitude_weight_m: 10.0
        rate_filter_s: 2.0
