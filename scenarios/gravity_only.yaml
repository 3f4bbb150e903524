# Gravity only (thesis §4.4.3, V9-V11): 10 deg tilt, no MTQ, no current (the ACS commands nothing).
# Thesis: alpha_ob1, alpha_ob2 oscillate with 10.0 deg amplitude; corner P(1,1) max 0.00286 m.
name: gravity_only
description: Free spin under gravity and the field with actuators off, 10 deg tilt, i = 99.5 deg.
duration_s: 600.0
seed: 1
environment:                # the thesis world (docs/environment.md): its aligned dipole, m_E along +z_in,
  field_model: dipole_thesis  # and its circular Kepler orbit; no knowledge errors
  orbit_model: kepler
initial:
  tilt_deg: 10.0
acs:
  estimator:
    field_model: dipole_thesis   # the flight software knows the thesis world
  open_loop:
    enabled: true
    mtq_dipole_am2: [0.0, 0.0, 0.0]
    loop_current_a: 0.0
