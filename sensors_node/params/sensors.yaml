# sensors_node parameters: the sensor models (sensors_node/models/, docs/sensors.md); schema: sensors_node/schema.py.
# Sources: [FF] Space Firefly design report (Nagoya Univ.), Sect. 4.3, Tables 22-26; [42] NASA 42
# InOut/SC_Simple.txt; [S2E] S2E component .ini files; [CJ] Crassidis & Junkins; [BSK] Basilisk;
# [choice] our choice where the sources give no number, with the reason beside it.
# Angles in rad, rates in rad/s, fields in T, lengths in m, times in s, unless the key name says otherwise.
sensors_node:
  ros__parameters:
    gyro:                                  # 3 x Systron Donner QRS11 single-axis quartz rate sensors [FF]
      rate_hz: 10.0                        # Hz [choice]: one sample per 0.1 s control step (FF gives none)
      latency_s: 0.0                       # s [choice]: analogue sensor + ADC, well below one 0.1 s step
      arw_deg_rthr: 0.07                   # deg/sqrt(hr) angle random walk N [42] (= 2.036e-5 rad/sqrt(s))
      bias_instability_deg_hr: 0.1         # deg/hr flicker coefficient B [42 "bias stability 0.1 deg/hr"];
                                           # Allan floor 0.664 B = 0.066 deg/hr
      bias_instability_corr_time_min_s: 10.0     # s [choice]: band of the Gauss-Markov flicker bank;
      bias_instability_corr_time_max_s: 10000.0  # s [choice]: flat Allan floor from ~100 s to ~1000 s+
      bias_instability_states_per_decade: 2      # count [choice]: floor within -4 % of 0.664 B
      rrw_deg_hr_rthr: 0.0039              # deg/hr/sqrt(hr) rate random walk K [CJ sigma_u = sqrt(10)e-10
                                           # rad/s^1.5]
      bias_radps: [2.0e-05, -1.5e-05, 1.0e-05]   # rad/s constant bias (4.1, -3.1, 2.1 deg/hr) [choice,
                                           # inside the 10 deg/hr turn-on part of the MEKF's initial_bias_sigma_radps]
      bias_turn_on_std_radps: 0.0          # rad/s run-to-run bias spread drawn from the seed [choice:
                                           # off by default; 4.85e-5 = 10 deg/hr for Monte Carlo]
      scale_factor_ppm: [100.0, -100.0, 100.0]   # ppm per axis [42: 100 ppm]
      misalignment_rad: [1.0e-03, -5.0e-04, 7.0e-04]  # rad rotation vector of the triad [choice: ~1 mrad
                                           # mechanical mounting of three single-axis units]
      range_radps: 1.7453292519943295      # rad/s = 100 deg/s [FF Table 25]
      quantization_radps: 6.981317007977318e-05  # rad/s = 0.004 deg/s resolution [FF Table 25]
    star_tracker:                          # VECTRONIC VST-41M [FF Table 23]
      rate_hz: 4.0                         # Hz, 4 to 8 allowed [FF]
      latency_s: 0.25                      # s [choice]: one 4 Hz frame (exposure + processing); S2E's
                                           # example is 1 s
      noise_std_rad: 8.7266e-05            # rad = 18 arcsec 1-sigma cross-boresight (sensor x, y) [FF]
      noise_about_boresight_rad: 5.9147e-04  # rad = 122 arcsec 1-sigma about the boresight [FF]
      boresight_body: [0.0, 0.0, -1.0]     # unit vector, body [choice]: along the spin axis (least smear:
                                           # roll only at 0.1 rad/s), on the hub face AWAY from the
                                           # reflecting side: +z points to nadir in NOMINAL, so a +z
                                           # tracker would stare at the Earth (inside its Earth cone)
      misalignment_rad: [0.0, 0.0, 0.0]    # rad fixed part of the residual mounting error after calibration
                                           # [choice: 0, the calibration is unbiased; a fixed value here is
                                           # a vehicle whose residual is known to the test, not to the FSW]
      misalignment_std_rad: 1.0e-04        # rad 1-sigma per axis of the residual mounting error, drawn once
                                           # per run from the seed (this vehicle's alignment after ground
                                           # calibration + launch shift + thermo-elastic) [choice: 20.6
                                           # arcsec, typical star-tracker-to-body alignment knowledge of
                                           # 10-30 arcsec; the scale of the former fixed (5, -5, 10)e-5];
                                           # the FSW states the same sigma (acs_node/params/vehicle.yaml
                                           # star_tracker.alignment_sigma_rad, docs/estimator.md)
      rate_limit_radps: 0.17453292519943295  # rad/s = 10 deg/s capture-rate limit [S2E]
      smear_rate_radps: 4.77e-03           # rad/s star-image speed doubling the noise variance [choice]:
                                           # PSF 2 px x 49 arcsec/px (14 deg / 1024 px) / 0.1 s exposure
      mean_star_radius_rad: 0.0998         # rad rms star distance from the boresight in a 14 x 14 deg
                                           # FOV [FF FOV; derived: sqrt(2 * 7^2/3) deg]
      sun_exclusion_rad: 0.5235987755982988  # rad = 30 deg half-angle [42]
      earth_exclusion_rad: 0.17453292519943295  # rad = 10 deg from the Earth limb [42, S2E]
      earth_radius_m: 6371000.0            # m, as the plant (sim_node/params/plant.yaml)
      acquisition_time_s: 1.0              # s to re-acquire after a dropout or power-on [choice: typical
                                           # lost-in-space solution time]
      quantization: 4.656612873077393e-10  # quaternion component LSB = 2^-31 (int32 output) [choice]
    magnetometer:                          # Honeywell HMR3000 [FF Table 24]
      rate_hz: 10.0                        # Hz [choice]: one per control step (HMR3000 up to 20 Hz)
      latency_s: 0.0                       # s [choice]: below one 0.1 s step
      noise_std_t: 1.0e-07                 # T 1-sigma white noise [choice: = the 1e-7 T resolution; 42 uses
                                           # 1e-6, S2E 1e-8, BSK 4e-9]
      hard_iron_t: [3.0e-07, -2.0e-07, 1.5e-07]  # T constant bias [choice: field of the 2 A m^2 residual
                                           # dipole (FF §4.3) at ~1.5 m; S2E example 1e-8]
      bias_random_walk_t_rts: 2.0e-10      # T/sqrt(s) thermal drift [choice: ~16 nT per 6300 s orbit,
                                           # the size of BSK's 15 nT walk bound]
      scale_factor_ppm: [1000.0, -1000.0, 1000.0]  # ppm [choice: 0.1 % HMC100x-class linearity]
      misalignment_rad: [2.0e-03, -1.0e-03, 1.5e-03]  # rad rotation vector [choice: ~0.1 deg mounting]
      range_t: 1.0e-04                     # T per axis, HMR3000 maximum [FF Table 24]
      quantization_t: 1.0e-07              # T resolution [FF Table 24]
      position_body_m: [1.4, -1.4, 0.9]    # m sensor position, body [choice: top corner of the 3x3x2 m hub]
      mtq_position_body_m: [-1.0, 1.0, -0.5]  # m MTQ dipole position, body [choice: opposite lower
                                           # corner, 3.67 m away: 1000 A m^2 gives ~3e-6 T]
      mtq_interference: true               # bool: add the MTQ dipole field
      loop_model: biot_savart              # biot_savart | dipole | matrix | off (docs/sensors.md)
      loops_m:                             # m loop rectangles (x_min, y_min, x_max, y_max) at z = 0: the
                                           # plant's layout A (sim_node/params/plant.yaml wire.loops_m)
        - [0.0, 0.0, 7.5, 7.5]
        - [-7.5, 0.0, 0.0, 7.5]
        - [-7.5, -7.5, 0.0, 0.0]
        - [0.0, -7.5, 7.5, 0.0]
      loop_coefficients_t_per_a:           # T/A field of each loop at the sensor (one row per loop), used
                                           # when loop_model = matrix [derived: biot_savart of loops_m at
                                           # position_body_m]
        - [-9.6005e-09, -5.1453e-08, -4.6526e-08]
        - [1.0403e-08, -1.0403e-08, -2.2042e-08]
        - [5.1453e-08, 9.6005e-09, -4.6526e-08]
        - [-5.0071e-08, 5.0071e-08, 1.9226e-07]
    gps:                                   # SSTL SGR-05 [FF Table 26]
      rate_hz: 1.0                         # Hz [choice: usual 1 Hz navigation solution]
      latency_s: 0.2                       # s [choice: solution computed after the 1 PPS epoch]
      position_noise_std_m: 10.0           # m 1-sigma per axis, white [FF: 10 m accuracy]
      velocity_noise_std_mps: 0.1          # m/s 1-sigma per axis [choice: stand-in value; 42 uses 0.02]
      position_markov_std_m: 3.0           # m 1-sigma slowly varying (ephemeris/clock) error [choice]
      position_markov_time_s: 300.0        # s its correlation time [choice]
      time_error_std_s: 1.0e-06            # s time-tag error (acts as v * dt on the position) [FF: 1 us]
      start: warm                          # warm | cold: which time to first fix applies at power-on
      warm_start_s: 60.0                   # s time to first fix, warm start [FF]
      cold_start_s: 540.0                  # s time to first fix, cold start [FF]
      power_on_s: 0.0                      # s sim time the receiver is switched on [choice: at start]
      max_velocity_mps: 10000.0            # m/s no fix above (tracking range) [choice: above any LEO
                                           # speed; 7.35 km/s at 1000 km]
      position_quantization_m: 0.01        # m output LSB [choice]
      velocity_quantization_mps: 0.001     # m/s output LSB [choice]
    membrane_camera:                       # hub camera tracking membrane particles [choice: no source]
      rate_hz: 1.0                         # Hz [choice: stand-in value]
      latency_s: 0.5                       # s [choice: image processing time]
      noise_std_m: 0.001                   # m 1-sigma per axis [choice: 0.1 px centroid at ~1 mrad/px and
                                           # 7.5-10 m range]
      particle_indices: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 21, 22, 32, 33, 43, 44, 54, 55, 65, 66, 76, 77, 87, 88, 98, 99, 109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119, 120]  # the 40 outer-edge grid nodes (membrane_layout.edge_indices), what the modal estimate uses (eq. 5-26)
      bias_m: [0.0005, -0.0005, 0.001]     # m constant calibration offset [choice]
      scale_factor_ppm: [100.0, -100.0, 100.0]   # ppm focal-length (range) error [choice]
      misalignment_rad: [1.0e-04, -1.0e-04, 1.0e-04]  # rad camera mounting [choice: 1 mm at 10 m]
      position_body_m: [0.0, 0.0, 1.0]     # m camera position, body [choice: centre of the hub top face]
      max_displacement_m: 1.0              # m tracking window per axis; valid = false outside [choice]
      quantization_m: 1.0e-04              # m output LSB [choice]
    sun_sensor:                            # AeroAstro coarse sun sensor [FF Table 22]
      rate_hz: 2.0                         # Hz [FF Table 34: 2 Hz ACS telemetry]
      latency_s: 0.0                       # s [choice: analogue cells]
      noise_std_rad: 0.0290888             # rad = 5/3 deg per axis: +-5 deg [FF] at ~99 % of the error
      boresight_body: [0.0, 0.0, 1.0]      # unit vector, body [choice: the Sun-pointed spin axis, FF]
      fov_half_angle_rad: 1.0471975511965976  # rad = 60 deg (120 deg full field of view) [FF]
      misalignment_rad: [0.0087, -0.0087, 0.0]  # rad constant angular bias [choice: 0.5 deg mounting +
                                           # mean albedo]
      scale_factor_ppm: [10000.0, -10000.0, 0.0]  # ppm [choice: 1 % cell-gain mismatch]
      quantization: 4.8828125e-04          # per unit-vector component = 2^-11 (12-bit ADC on +-1) [choice]
    mtq_telemetry:                         # MTQ driver current sense, as dipole (sensors_node/models/mtq_telemetry.py)
      rate_hz: 10.0                        # Hz [choice]: housekeeping at the control rate
      latency_s: 0.0                       # s [choice]: read with the command cycle
      noise_std_am2: 1.0                   # A m^2 1-sigma [choice]: 0.1 % of the 1000 A m^2 range (current-sense ADC)
      quantization_am2: 0.5                # A m^2 [choice]: 12-bit ADC over +-1000 A m^2
      range_am2: 12000.0                   # A m^2 [choice]: covers the thesis's unlimited case (1.29e4 peak)
    loop_telemetry:                        # membrane loop drivers' current sense (sensors_node/models/loop_telemetry.py)
      rate_hz: 10.0                        # Hz [choice]: housekeeping at the control rate
      latency_s: 0.0                       # s [choice]: read with the command cycle
      noise_std_a: 0.01                    # A 1-sigma [choice]: 0.1 % of the 10 A range (current-sense ADC)
      quantization_a: 0.005                # A [choice]: 12-bit ADC over +-10 A
      range_a: 10.0                        # A [choice]: twice the 5 A loop limit
    faults: []                             # fault timeline: [{t: s, sensor: name, fault: off | stuck |
                                           # bias_step | spike | noise_scale, duration_s: s, value: [..],
                                           # factor: k}] (docs/sensors.md)
