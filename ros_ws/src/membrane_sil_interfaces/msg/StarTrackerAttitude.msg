# Star-tracker attitude measurement, on /sensors/star_tracker.

# stamp: measurement (exposure) time, not publication time. frame_id: "eci".
std_msgs/Header header

# Star-tracker-derived body attitude relative to eci, (x, y, z, w), v_eci = q v_body q*.
geometry_msgs/Quaternion orientation

# False when no solution (rate above limit, Sun/Earth in an exclusion cone, off, before first solution).
bool valid

# The tracker's status word: why there is no solution. A Sun/Earth exclusion, a rate above the
# capture limit or a re-acquisition is the tracker working as designed (predictable from geometry);
# NO_OUTPUT (off, failed) is not. STATUS_OK with valid = true.
uint8 STATUS_OK=0
uint8 STATUS_SUN_EXCLUSION=1
uint8 STATUS_EARTH_EXCLUSION=2
uint8 STATUS_RATE_LIMIT=3
uint8 STATUS_ACQUIRING=4
uint8 STATUS_NO_OUTPUT=5
uint8 status

# 1-sigma accuracy the sensor claims about body x, y, z, rad.
geometry_msgs/Vector3 sigma
