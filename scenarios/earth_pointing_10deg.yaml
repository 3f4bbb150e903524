# Earth pointing at i = 10 deg (thesis §5.2.2, V28-V29): the sin(i) terms of the field disturb the
# feed-forward; the thesis (feed-forward only) reaches 14.0 deg and a 0.330 m corner amplitude.
name: earth_pointing_10deg
description: NOMINAL Earth pointing over one orbit at i = 10 deg, LVLH start.
duration_s: 6301.0
seed: 1
orbit:
  phase_deg: 90.0           # start at local dawn/dusk: the zenith star tracker (body -z) sees the Sun near
                            # local noon (30 deg cone) and could not make its first fix at phase 0 (docs/sensors.md)
  inclination_deg: 10.0
environment:                # the thesis world (docs/environment.md): its aligned dipole, m_E along +z_in,
  field_model: dipole_thesis  # and its circular Kepler orbit; no knowledge errors
  orbit_model: kepler
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
metrics:
  convergence_threshold_deg: 15.0
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
acs:
  estimator:
    field_model: dipole_thesis   # the flight software knows the thesis world
