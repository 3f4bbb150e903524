# Membrane loop-current telemetry (each loop driver's current sense), on /sensors/loop_telemetry.

# stamp: measurement time. frame_id: "body".
std_msgs/Header header

# Measured current of each loop, A (positive = loop dipole along +z_body), in loop order.
float64[] current_a
