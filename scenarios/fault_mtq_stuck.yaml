# An MTQ axis sticks during NOMINAL Earth pointing. The plant keeps the x coil at +600 A m^2 from
# t = 300 s to 900 s; the flight software sees its MTQ telemetry disagree with its command and goes
# to SAFE with the reason "actuator fault: MTQ x axis ..."; once the fault has cleared, the ground
# command at t = 1000 s returns it to NOMINAL.
name: fault_mtq_stuck
description: MTQ x axis stuck at +600 A m^2 from 300 s to 900 s in NOMINAL; FDIR to SAFE, ground back to NOMINAL.
duration_s: 1200.0
seed: 1
orbit:
  inclination_deg: 0.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
actuator_faults:
  - {t: 300.0, actuator: mtq, axis: x, kind: stuck, value_am2: 600.0, duration_s: 600.0}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 1000.0, mode: NOMINAL}
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
