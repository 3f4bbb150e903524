# Two magnetometer spikes (one sample each, 3e-5 T, larger than the field itself) in NOMINAL with the
# star tracker up. The field-magnitude check rejects both samples (FDIR warning `magnetometer`, level 1:
# the mode is kept); neither the filter nor its magnetometer calibration sees them.
name: fault_magnetometer_spike
description: Magnetometer spikes at 300 s and 400 s in NOMINAL; rejected by the field-magnitude check, mode kept.
duration_s: 600.0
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
    - {t: 300.0, sensor: magnetometer, fault: spike, value: [3.0e-05, 0.0, 0.0]}
    - {t: 400.0, sensor: magnetometer, fault: spike, value: [0.0, -3.0e-05, 0.0]}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
