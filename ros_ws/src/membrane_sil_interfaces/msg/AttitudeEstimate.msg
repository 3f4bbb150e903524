# Attitude estimate of the flight software (acs_node) on /acs/attitude_estimate.

# stamp: time of validity of the estimate. frame_id: reference frame of `orientation` ("eci").
std_msgs/Header header

# Body frame relative to header.frame_id, (x, y, z, w), v_ref = q v_body q*.
geometry_msgs/Quaternion orientation

# Bias-corrected angular velocity w.r.t. eci, rad/s, body axes.
geometry_msgs/Vector3 angular_velocity

# Estimated gyro bias, rad/s, body axes.
geometry_msgs/Vector3 gyro_bias

# Error-state covariance, 6x6 row-major: [attitude error (rad, body axes, small-angle), gyro bias (rad/s)].
float64[36] covariance

# False until the filter has initialised, and after divergence until it re-initialises.
bool valid

# Normalised innovation squared of the most recent measurement update (-1 if none yet).
float64 nis
