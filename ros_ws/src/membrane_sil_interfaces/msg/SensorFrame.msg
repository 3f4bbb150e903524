# Every measurement of one control step, published by sensors_node on /sensors/frame once it has
# sampled step `step` (the lockstep bus frame, as PX4's sensor_combined bundles a step's IMU data).
# acs_node needs this one message to run the step: no barrier, no delivery order between topics.
#
# One list per unit of the sensor suite, named after the unit (membrane_sil/sensor_channels.py):
# empty when the unit has no sample this step (not due, dropped out, or its latency holds it), else
# its samples in the order taken. Each element is the unit's own message, as on its standard topic
# (/sensors/imu, /sensors/magnetometer, ...), stamped with its sample time (latency included).

# stamp: sim time of the step.
std_msgs/Header header

uint64 step

sensor_msgs/Imu[] gyro
membrane_sil_interfaces/StarTrackerAttitude[] star_tracker
sensor_msgs/MagneticField[] magnetometer
membrane_sil_interfaces/GpsSolution[] gps
membrane_sil_interfaces/MembraneCameraObservation[] membrane_camera
membrane_sil_interfaces/SunSensor[] sun_sensor
geometry_msgs/Vector3Stamped[] mtq_telemetry
membrane_sil_interfaces/LoopCurrentTelemetry[] loop_telemetry
