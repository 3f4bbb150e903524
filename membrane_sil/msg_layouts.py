"""Field layouts of the messages the graph reads or writes as CDR bytes (membrane_sil/cdr.py), one
place for all of them as the .msg files are (ros_ws/src/membrane_sil_interfaces/msg, and sensor_msgs,
geometry_msgs for the standard ones). Each layout lists every field of its message, in order; the
tests check each against the message definition (get_fields_and_field_types), so a field added to a
.msg without its row here fails them.
"""

from __future__ import annotations

from membrane_sil.cdr import Layout

# the sensor units' messages, by type (membrane_sil/sensor_channels.py): the elements of SensorFrame
UNITS: dict[str, Layout] = {
    "sensor_msgs/msg/Imu": (
        ("header", "header"),
        ("orientation", "xyzw"),
        ("orientation_covariance", "f64x9"),
        ("angular_velocity", "xyz"),
        ("angular_velocity_covariance", "f64x9"),
        ("linear_acceleration", "xyz"),
        ("linear_acceleration_covariance", "f64x9"),
    ),
    "membrane_sil_interfaces/msg/StarTrackerAttitude": (
        ("header", "header"),
        ("orientation", "xyzw"),
        ("valid", "u8"),
        ("status", "u8"),
        ("sigma", "xyz"),
    ),
    "sensor_msgs/msg/MagneticField": (
        ("header", "header"),
        ("magnetic_field", "xyz"),
        ("magnetic_field_covariance", "f64x9"),
    ),
    "membrane_sil_interfaces/msg/GpsSolution": (
        ("header", "header"),
        ("fix_status", "u8"),
        ("position", "xyz"),
        ("velocity", "xyz"),
        ("position_sigma_m", "f64"),
        ("velocity_sigma_mps", "f64"),
    ),
    "membrane_sil_interfaces/msg/MembraneCameraObservation": (
        ("header", "header"),
        ("valid", "u8"),
        ("particle_indices", "u32[]"),
        ("edge_displacement_body", "f64[]"),
    ),
    "membrane_sil_interfaces/msg/SunSensor": (
        ("header", "header"),
        ("sun_direction_body", "xyz"),
        ("valid", "u8"),
    ),
    "geometry_msgs/msg/Vector3Stamped": (("header", "header"), ("vector", "xyz")),
    "membrane_sil_interfaces/msg/LoopCurrentTelemetry": (("header", "header"), ("current_a", "f64[]")),
}

SENSOR_FRAME_HEAD: Layout = (("header", "header"), ("step", "u64"))  # then one list per unit

ACTUATOR_COMMAND: Layout = (
    ("header", "header"),
    ("step", "u64"),
    ("mtq_dipole", "xyz"),
    ("loop_currents", "f64[]"),
    ("mode", "u8"),
)

ACS_STATUS: Layout = (
    ("header", "header"),
    ("step", "u64"),
    ("mode", "u8"),
    ("mode_reason", "str"),
    ("mode_changes", "u32"),
    ("estimator_valid", "u8"),
    ("pointing_error_estimated_deg", "f64"),
    ("target_spin_axis_eci", "xyz"),
    ("mtq_dipole_commanded", "xyz"),
    ("loop_currents_commanded", "f64[]"),
    ("saturation_time_s", "f64"),
    ("fdir_events", "u32"),
    ("last_fdir_event", "str"),
    ("rejected_commands", "u32"),
    ("estimator_reacquisitions", "u32"),
    ("last_estimator_event", "str"),
    ("fdir_warnings", "u32"),
    ("last_fdir_warning", "str"),
    ("active_faults", "str"),
)

ATTITUDE_ESTIMATE: Layout = (
    ("header", "header"),
    ("orientation", "xyzw"),
    ("angular_velocity", "xyz"),
    ("gyro_bias", "xyz"),
    ("covariance", "f64x36"),
    ("valid", "u8"),
    ("nis", "f64"),
)

TRUTH_STATE: Layout = (
    ("header", "header"),
    ("step", "u64"),
    ("hub_attitude_eci", "xyzw"),
    ("hub_angular_velocity_body", "xyz"),
    ("position_eci", "xyz"),
    ("velocity_eci", "xyz"),
    ("magnetic_field_eci", "xyz"),
    ("magnetic_field_body", "xyz"),
    ("spin_axis_eci", "xyz"),
    ("sun_direction_eci", "xyz"),
    ("in_eclipse", "u8"),
    ("particle_count", "u32"),
    ("membrane_positions_body", "f64[]"),
    ("mtq_dipole_applied", "xyz"),
    ("loop_currents_applied", "f64[]"),
    ("rejected_commands", "u32"),
    ("energy_j", "f64"),
)
