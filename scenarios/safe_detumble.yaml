# SAFE from a tumble: a transverse rate on top of the spin; the ACS starts in SAFE (currents off,
# MTQ rate / nutation damping) and must damp the transverse rate while keeping the spin.
name: safe_detumble
description: SAFE mode damping an initial transverse rate of 0.01 rad/s (wobble on the 0.1 rad/s spin).
duration_s: 3000.0
seed: 1
initial:
  tilt_deg: 0.0
  transverse_rate_radps: [0.01, -0.005]
# sil campaign: the tumble dispersed per run; each run must damp the transverse rate below 1 % of
# the spin and keep the spin within 1 %.
dispersions:
  initial.tilt_deg: {dist: truncnormal, mean: 0.0, sigma: 2.0, low: 0.0, high: 10.0}
  initial.transverse_rate_radps: {dist: normal, sigma: 3.0e-3}
criteria:
  checks:
    - exit_status == completed
    - transverse_rate_final_radps <= 1.0e-3
    - spin_rate_final_radps >= 0.099
    - spin_rate_final_radps <= 0.101
    - fdir_events == 0
    - lockstep_misses == 0
  success_probability: 0.95
  confidence: 0.95
