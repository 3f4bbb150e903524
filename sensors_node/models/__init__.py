"""ROS-free sensor models with realistic errors (issue 3). See docs/sensors.md.

`SensorSuite(params, seed).sample(truth) -> list[Measurement]` is the entry point; one module per model
(gyro, star_tracker, magnetometer, gps, sun_sensor, membrane_camera), the shared error chain in `errors`,
actuator interference in `interference`, the output queue in `latency`, Allan deviation in `allan`.
"""

from sensors_node.models.membrane_camera import design_positions
from sensors_node.models.suite import SENSORS, SensorSuite

__all__ = ["SENSORS", "SensorSuite", "design_positions"]
