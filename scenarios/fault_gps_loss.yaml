# The GPS receiver stops from 300 s to 900 s (then needs its 60 s warm start), and at 1100 s one fix
# jumps by 5 km, in NOMINAL. FDIR warns (`gps` after 60 s without a fix, `gps_fix` for the rejected
# jump; level 1: the mode is kept) while the orbit is propagated on board; pointing goes on.
name: fault_gps_loss
description: GPS off 300-900 s and a 5 km fix jump at 1100 s in NOMINAL; warnings, orbit propagated, mode kept.
duration_s: 1300.0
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
    - {t: 300.0, sensor: gps, fault: "off", duration_s: 600.0}
    - {t: 1100.0, sensor: gps, fault: spike, value: [5000.0, 0.0, 0.0]}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
