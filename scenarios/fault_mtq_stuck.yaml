# An MTQ axis sticks during NOMINAL Earth pointing: the plant keeps the x coil at +600 A m^2 from
# t = 300 s to 900 s. The flight software sees its MTQ telemetry disagree with its command and goes to
# SAFE ("actuator fault: MTQ x axis ..."). The NOMINAL queued at t = 0 for 1000 s is cancelled at that
# entry (a stale time-tagged command), the NOMINAL sent for 600 s is refused (the fault is active), and
# the NOMINAL uplinked after the fault has cleared returns it to NOMINAL at 1050 s.
name: fault_mtq_stuck
description: MTQ x axis stuck at +600 A m^2 from 300 s to 900 s in NOMINAL; SAFE, stale command cancelled, ground recovers after.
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
    - {t: 1000.0, mode: NOMINAL}                    # queued at t = 0: cancelled by the FDIR entry
    - {t: 600.0, mode: NOMINAL, uplink_t: 590.0}    # during the fault: refused
    - {t: 1050.0, mode: NOMINAL, uplink_t: 1040.0}  # after it
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
