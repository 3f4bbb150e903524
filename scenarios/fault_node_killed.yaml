# The flight software's process is killed (SIGKILL) at 300 s of NOMINAL. `sil run` stops the graph,
# closes the bag and ends with exit_status "node_crashed: acs_node killed by SIGKILL" (exit 1); the bag
# holds everything up to the kill.
name: fault_node_killed
description: acs_node killed by SIGKILL at 300 s in NOMINAL; the run ends node_crashed with a closed bag.
duration_s: 600.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
process_faults:
  - {t: 300.0, node: acs_node, kind: kill}
sensors:
  gps:
    power_on_s: -60.0
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
