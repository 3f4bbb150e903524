# Star-tracker attitude measurement, on /sensors/star_tracker.

# stamp: measurement (exposure) time, not publication time. frame_id: "eci".
std_msgs/Header header

# Star-tracker-derived body attitude relative to eci, (x, y, z, w), v_eci = q v_body q*.
geometry_msgs/Quaternion orientation

# False when no solution (rate above limit, Sun/Earth in an exclusion cone, off, before first solution).
bool valid

# 1-sigma accuracy the sensor claims about body x, y, z, rad.
geometry_msgs/Vector3 sigma
