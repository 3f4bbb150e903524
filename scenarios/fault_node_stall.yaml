# The sensors process stalls (SIGSTOP) for 15 s of wall time at 300 s of NOMINAL. sim_node waits
# `lockstep.timeout_s` = 10 s for the step's command in vain, counts a lockstep miss and goes on with
# the last command held; the chain catches up when the node continues. The run ends
# "completed_with_lockstep_misses" (exit 1: not the deterministic run that was asked for), the missed
# steps listed in summary.json.
name: fault_node_stall
description: sensors_node stalled for 15 s wall at 300 s in NOMINAL; lockstep misses, the run ends completed_with_lockstep_misses.
duration_s: 600.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
process_faults:
  - {t: 300.0, node: sensors_node, kind: stall, duration_s: 15.0}
sensors:
  gps:
    power_on_s: -60.0
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
