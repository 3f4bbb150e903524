# sensors_node parameters. STAND-IN models (white noise only) until issue 3 replaces them with
# the full models (bias, misalignment, quantisation, latency, validity, faults).
sensors_node:
  ros__parameters:
    gyro:
      rate_hz: 10.0
      noise_std_radps: 1.0e-5
    star_tracker:
      rate_hz: 4.0
      noise_std_rad: 8.7e-5        # 18 arcsec (VST-41M cross-boresight, firefly_mission.md §4)
    magnetometer:
      rate_hz: 10.0
      noise_std_t: 1.0e-7
    gps:
      rate_hz: 1.0
      position_noise_std_m: 10.0
      velocity_noise_std_mps: 0.1
    membrane_camera:
      rate_hz: 1.0
      noise_std_m: 0.001
      particle_indices: [0, 10, 110, 120]   # the four membrane corners (order in docs/plant.md)
