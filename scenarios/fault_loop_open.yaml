# Membrane loop 0 goes open (zero current) from 300 s to 700 s in NOMINAL. FDIR's `loop` monitor
# (loop-current telemetry vs command, docs/faults.md) enters SAFE. SAFE drives no loop current, so the
# open loop is not observable there and the fault clears: the ground NOMINAL at 500 s is accepted and
# the monitor trips again within 0.5 s (a new event). After the loop is restored, the NOMINAL at 800 s
# holds.
name: fault_loop_open
description: Loop 0 open from 300 s to 700 s in NOMINAL; FDIR to SAFE, re-trips on a NOMINAL during the fault, ground recovers after.
duration_s: 1000.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
actuator_faults:
  - {t: 300.0, actuator: loop, loop: 0, kind: "off", duration_s: 400.0}
sensors:
  gps:
    power_on_s: -60.0
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 500.0, mode: NOMINAL, uplink_t: 490.0}   # during the fault: accepted, re-trips
    - {t: 800.0, mode: NOMINAL, uplink_t: 790.0}   # after it
