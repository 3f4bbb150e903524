# A 600 s star-tracker outage in NOMINAL Earth pointing: the filter must ride through on the
# magnetometer and the gyros and re-converge afterwards (issue 4 acceptance).
name: star_tracker_outage
description: NOMINAL at i = 0 deg with the star tracker off from t = 1000 s to 1600 s.
duration_s: 2400.0
seed: 1
orbit:
  phase_deg: 90.0           # start at local dawn/dusk: the zenith star tracker (body -z) sees the Sun near
                            # local noon (30 deg cone) and could not make its first fix at phase 0 (docs/sensors.md)
  inclination_deg: 0.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
metrics:
  convergence_threshold_deg: 0.5
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
  faults:
    - {t: 1000.0, sensor: star_tracker, fault: "off", duration_s: 600.0}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
