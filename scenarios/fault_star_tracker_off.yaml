# The star tracker fails silent (no output) from 100 s to 1600 s in NOMINAL Earth pointing. The filter
# rides through on gyros and magnetometer; FDIR's `star_tracker` monitor declares it lost after its
# 1200 s timeout (docs/faults.md) and enters SAFE. A ground NOMINAL while it is still lost is refused;
# once the tracker is back and re-acquired and the fault has cleared, ground returns to NOMINAL.
name: fault_star_tracker_off
description: Star tracker silent from 100 s to 1600 s in NOMINAL; lost at its 1200 s timeout, SAFE; ground recovers.
duration_s: 1900.0
seed: 1
orbit:
  inclination_deg: 0.0
  phase_deg: 90.0           # dawn start: the zenith tracker is not blinded (docs/sensors.md)
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
  faults:
    - {t: 100.0, sensor: star_tracker, fault: "off", duration_s: 1500.0}
ground:
  timeline:
    - {t: 0.0, mode: NOMINAL}
    - {t: 1400.0, mode: NOMINAL, uplink_t: 1390.0}   # the tracker still lost: refused
    - {t: 1750.0, mode: NOMINAL, uplink_t: 1740.0}   # after the fault has cleared
