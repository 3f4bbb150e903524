# Coarse sun sensor, on /sensors/sun.

# stamp: measurement time. frame_id: "body".
std_msgs/Header header

# Unit vector toward the Sun, body axes.
geometry_msgs/Vector3 sun_direction_body

# False in eclipse, outside the field of view, or when the sensor is off.
bool valid
