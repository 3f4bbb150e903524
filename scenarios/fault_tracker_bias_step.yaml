# A star-tracker frame error: from 300 s to 900 s the tracker reports its attitude rotated by 10 deg
# about its x axis (a wrong star identification, a mounting shift). The MEKF's NIS monitor declares
# divergence ~2 s after the step (SAFE); the filter keeps diverging while the tracker is wrong, so the
# NOMINAL due at 600 s is refused. After 900 s a reset from the gyro-bias prior lets the filter settle
# (docs/estimator.md "What a reset keeps"), the faults clear, and the NOMINAL at 1100 s is executed.
name: fault_tracker_bias_step
description: Star tracker frame error of 10 deg from 300 s to 900 s in NOMINAL; SAFE, refused during, ground recovers after.
duration_s: 1200.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0           # dawn start: the zenith tracker is not blinded (docs/sensors.md)
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 600.0, mode: NOMINAL, uplink_t: 590.0}     # during the fault: refused, SAFE held
    - {t: 1100.0, mode: NOMINAL, uplink_t: 1090.0}   # after the fault
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
  faults:
    - {t: 300.0, sensor: star_tracker, fault: bias_step, value: [0.17453292519943295, 0.0, 0.0], duration_s: 600.0}
