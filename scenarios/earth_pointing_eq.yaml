# Earth pointing at i = 0 deg (thesis §5.2.2, V26-V27): spin axis to nadir, turning at orbit rate,
# with the feed-forward dipole and current plus feedback. Thesis (feed-forward only, truth, no
# limits): max alpha_hb1 0.371 deg, corner 0.261 m. Acceptance: within 0.5 deg of nadir over one orbit.
name: earth_pointing_eq
description: NOMINAL Earth pointing over one orbit at i = 0 deg, LVLH start.
duration_s: 6301.0          # one orbit at 1000 km (n_o = 9.971e-4 rad/s)
seed: 1
orbit:
  phase_deg: 90.0           # start at local dawn/dusk: the zenith star tracker (body -z) sees the Sun near
                            # local noon (30 deg cone) and could not make its first fix at phase 0 (docs/sensors.md)
  inclination_deg: 0.0
environment:                # the thesis world (docs/environment.md): its aligned dipole, m_E along +z_in,
  field_model: dipole_thesis  # and its circular Kepler orbit; no knowledge errors
  orbit_model: kepler
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
metrics:
  convergence_threshold_deg: 0.5
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
acs:
  estimator:
    field_model: dipole_thesis   # the flight software knows the thesis world
