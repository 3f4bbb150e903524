# A magnetometer bias step of 2e-5 T on z from 300 s to 500 s in NOMINAL with the star tracker up.
# The field magnitude changes by less than the 5e-6 T gate, so the samples pass the magnitude check;
# the attitude check (magnetometer against the estimate, 60 s mean) trips and FDIR enters SAFE: two
# attitude references disagree and FDIR cannot tell which one is wrong (docs/faults.md). A NOMINAL
# during the fault is refused; after it, ground returns to NOMINAL.
name: fault_magnetometer_bias
description: Magnetometer bias step 2e-5 T on z 300-500 s in NOMINAL; the attitude check goes SAFE, ground recovers after.
duration_s: 800.0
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
    - {t: 300.0, sensor: magnetometer, fault: bias_step, value: [0.0, 0.0, 2.0e-05], duration_s: 200.0}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 450.0, mode: NOMINAL, uplink_t: 440.0}   # during the fault: refused
    - {t: 650.0, mode: NOMINAL, uplink_t: 640.0}   # after it
