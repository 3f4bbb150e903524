# The gyro's x axis sticks (repeats its last value, the other axes live) from 300 s to 600 s in
# NOMINAL. FDIR's `gyro_stuck` monitor (50 identical samples, docs/faults.md) enters SAFE; a ground
# NOMINAL during the fault is refused; once the axis is live again and the fault has cleared, ground
# returns to NOMINAL.
name: fault_gyro_stuck
description: Gyro x axis stuck from 300 s to 600 s in NOMINAL; FDIR to SAFE, refused during, ground recovers after.
duration_s: 900.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
sensors:
  gps:
    power_on_s: -60.0
  faults:
    - {t: 300.0, sensor: gyro, fault: stuck, axis: x, duration_s: 300.0}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 500.0, mode: NOMINAL, uplink_t: 490.0}   # during the fault: refused
    - {t: 700.0, mode: NOMINAL, uplink_t: 690.0}   # after it
