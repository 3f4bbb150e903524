# Re-point the spin axis from a 10 deg tilt back to the orbit normal (thesis §5.3, Table 5-1).
name: maneuver_10deg
description: MANEUVER from a 10 deg spin-axis tilt to the orbit normal (orbit frame +z), i = 99.5 deg.
duration_s: 600.0
seed: 1
orbit:
  inclination_deg: 99.5
initial:
  tilt_deg: 10.0
ground:
  timeline:
    - {t: 10.0, mode: MANEUVER, target: {frame: orbit, direction: [0.0, 0.0, 1.0]}}
