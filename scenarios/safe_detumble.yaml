# SAFE from a tumble: a transverse rate on top of the spin; the ACS starts in SAFE (currents off,
# MTQ rate / nutation damping) and must damp the transverse rate while keeping the spin.
name: safe_detumble
description: SAFE mode damping an initial transverse rate of 0.01 rad/s (wobble on the 0.1 rad/s spin).
duration_s: 3000.0
seed: 1
initial:
  tilt_deg: 0.0
  transverse_rate_radps: [0.01, -0.005]
