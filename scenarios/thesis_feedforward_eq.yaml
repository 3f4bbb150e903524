# Thesis Earth-pointing feed-forward, open loop (§5.2.2, V26-V27): constant m_bz and I from
# (5-9)/(5-10) for our geometry (layout A: m_bz = 488.2 A m^2, I = 2.19 A; the thesis prints 488 and
# 2.42 A), i = 0 deg, LVLH start, no feedback. Thesis: max alpha_hb1 0.371 deg, corner 0.261 m.
name: thesis_feedforward_eq
description: Open-loop feed-forward Earth pointing at i = 0 deg (thesis V26-V27).
duration_s: 6301.0
seed: 1
orbit:
  inclination_deg: 0.0
environment:                # the thesis world (docs/environment.md): its aligned dipole, m_E along +z_in,
  field_model: dipole_thesis  # and its circular Kepler orbit; no knowledge errors
  orbit_model: kepler
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
acs:
  estimator:
    field_model: dipole_thesis   # the flight software knows the thesis world
  open_loop:
    enabled: true
    mtq_dipole_am2: [0.0, 0.0, 488.2]
    loop_current_a: 2.19
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
