# Thesis EM case 1 (Table 4-5, §4.5.5; V13-V16: alpha max 39.0 deg, corner 0.323 m): constant open-loop
# m_b = [0.0, 0.0, 200.0] A m^2 and loop current 0.0 A, i = 99.5 deg, 10 deg initial tilt, gravity on.
# The thesis does not state the run length; sil validate compares envelopes and maxima.
name: thesis_em_case1
description: Thesis Table 4-5 case 1, open loop through the whole graph.
duration_s: 3000.0
seed: 1
environment:                # the thesis world (docs/environment.md): its aligned dipole, m_E along +z_in,
  field_model: dipole_thesis  # and its circular Kepler orbit; no knowledge errors
  orbit_model: kepler
initial:
  tilt_deg: 10.0
acs:
  estimator:
    field_model: dipole_thesis   # the flight software knows the thesis world
  limits:
    mtq_dipole_am2: 10000.0
    loop_current_a: 100.0
  open_loop:
    enabled: true
    mtq_dipole_am2: [0.0, 0.0, 200.0]
    loop_current_a: 0.0
