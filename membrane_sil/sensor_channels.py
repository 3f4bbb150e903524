"""The sensor channels: one row per sensor of the suite, shared by sensors_node and acs_node.

A row says, for one sensor (its name in the sensor suite, `Measurement.sensor`):
* the topic it is published on (from `topics.py`) and the message type;
* the header frame id;
* `to_message(value, msg)`: fills a message's fields from the model's value dict (sensors_node; the
  adapter creates the message and stamps the header first);
* `from_message(msg)`: the flight-software input read back from a message (acs_node and `sil replay`):
  a tuple of values, the stamp not included; the flight software's `SensorFrame` stores
  `(stamp_ns, *values)`;
* `estimator_rank`: the sensor's place among measurements with equal stamps when the flight software
  feeds them to the estimator's method of the same name (`AttitudeEstimator.<sensor>`); None: not fed to
  the estimator (read by the flight software directly). Equal (stamp, rank) keep the order of arrival.

ROS-free: the converters only read and assign fields, so they work on rclpy messages and on messages read
back from a bag by rosbags (same fields). Adding a sensor: its model in sensors_node/models, one row
here, and (if the estimator uses it) one estimator method named after the sensor (docs/sensors.md).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from membrane_sil.star_tracker_status import StarTrackerStatus, is_explained

GPS_NO_FIX, GPS_FIX = 0, 1  # GpsSolution.NO_FIX, FIX


@dataclass(frozen=True)
class SensorChannel:
    sensor: str  # the model's name in the sensor suite
    topic: str
    msgtype: str  # 'pkg/msg/Name', as in topics.py
    frame_id: str
    to_message: Callable[[Mapping[str, Any], Any], None]
    from_message: Callable[[Any], tuple[Any, ...]]
    estimator_rank: int | None = None


def _vec(v: Any, a: Any) -> None:
    v.x, v.y, v.z = float(a[0]), float(a[1]), float(a[2])


def _quat(q_msg: Any, q: Any) -> None:
    q_msg.x, q_msg.y, q_msg.z, q_msg.w = (float(c) for c in q)


def _v(m: Any) -> np.ndarray:
    return np.array([m.x, m.y, m.z], dtype=float)


def _diagonal(variance: Any) -> list[Any]:
    return [variance, 0.0, 0.0, 0.0, variance, 0.0, 0.0, 0.0, variance]


# -- gyro: sensor_msgs/Imu ------------------------------------------------------------------------
def _gyro_to(v: Mapping[str, Any], msg: Any) -> None:
    _vec(msg.angular_velocity, v["angular_velocity"])
    msg.angular_velocity_covariance = _diagonal(v["variance"])
    msg.orientation_covariance[0] = -1.0  # no orientation (REP 145)
    msg.linear_acceleration_covariance[0] = -1.0


def _gyro_from(m: Any) -> tuple[Any, ...]:
    return (_v(m.angular_velocity),)  # rate (3,) rad/s body


# -- star tracker ---------------------------------------------------------------------------------
def _star_tracker_to(v: Mapping[str, Any], msg: Any) -> None:
    _quat(msg.orientation, v["orientation"])
    msg.valid = bool(v["valid"])
    msg.status = int(v["status"])
    _vec(msg.sigma, v["sigma"])


def _star_tracker_from(m: Any) -> tuple[Any, ...]:
    """(q x y z w, valid, sigma (3,), explained): `explained` = no solution for a reason the tracker
    reports as nominal (Sun/Earth exclusion, capture rate, re-acquisition), a predictable outage."""
    o = m.orientation
    # bags recorded before the status word: an invalid sample counts as no output
    status = int(getattr(m, "status", StarTrackerStatus.NO_OUTPUT))
    q = np.array([o.x, o.y, o.z, o.w], dtype=float)
    return (q, bool(m.valid), _v(m.sigma), bool(not m.valid and is_explained(status)))


# -- magnetometer: sensor_msgs/MagneticField ------------------------------------------------------
def _magnetometer_to(v: Mapping[str, Any], msg: Any) -> None:
    _vec(msg.magnetic_field, v["field"])
    msg.magnetic_field_covariance = _diagonal(v["variance"])


def _magnetometer_from(m: Any) -> tuple[Any, ...]:
    return (_v(m.magnetic_field),)  # field (3,) T body, our own fields included


# -- GPS ------------------------------------------------------------------------------------------
def _gps_to(v: Mapping[str, Any], msg: Any) -> None:
    msg.fix_status = GPS_FIX if v["fix"] else GPS_NO_FIX
    _vec(msg.position, v["position"])
    _vec(msg.velocity, v["velocity"])
    msg.position_sigma_m = float(v["position_sigma_m"])
    msg.velocity_sigma_mps = float(v["velocity_sigma_mps"])


def _gps_from(m: Any) -> tuple[Any, ...]:
    return (_v(m.position), _v(m.velocity), int(m.fix_status) == GPS_FIX)  # r, v eci, fix


# -- membrane camera ------------------------------------------------------------------------------
def _camera_to(v: Mapping[str, Any], msg: Any) -> None:
    msg.valid = bool(v["valid"])
    msg.particle_indices = [int(i) for i in v["indices"]]
    msg.edge_displacement_body = [float(x) for x in np.ravel(v["displacement"])]


def _camera_from(m: Any) -> tuple[Any, ...]:
    d = np.asarray(m.edge_displacement_body, dtype=float).reshape(-1, 3)
    return (np.asarray(m.particle_indices, dtype=int), d, bool(m.valid))  # indices, (n, 3) m body, valid


# -- sun sensor -----------------------------------------------------------------------------------
def _sun_to(v: Mapping[str, Any], msg: Any) -> None:
    _vec(msg.sun_direction_body, v["direction"])
    msg.valid = bool(v["valid"])


def _sun_from(m: Any) -> tuple[Any, ...]:
    return (_v(m.sun_direction_body), bool(m.valid))


# -- MTQ telemetry: geometry_msgs/Vector3Stamped --------------------------------------------------
def _mtq_to(v: Mapping[str, Any], msg: Any) -> None:
    _vec(msg.vector, v["dipole"])


def _mtq_from(m: Any) -> tuple[Any, ...]:
    return (_v(m.vector),)  # measured dipole (3,) A m^2 body


# -- loop-current telemetry ------------------------------------------------------------------------
def _loop_to(v: Mapping[str, Any], msg: Any) -> None:
    msg.current_a = [float(i) for i in v["current"]]


def _loop_from(m: Any) -> tuple[Any, ...]:
    return (np.asarray(m.current_a, dtype=float),)  # measured current of each loop (n,) A


# In the sensor suite's order. Estimator ranks: with equal stamps the gyro propagates first.
CHANNELS: tuple[SensorChannel, ...] = (
    SensorChannel("gyro", "/sensors/imu", "sensor_msgs/msg/Imu", "body", _gyro_to, _gyro_from, 0),
    SensorChannel(
        "star_tracker",
        "/sensors/star_tracker",
        "membrane_sil_interfaces/msg/StarTrackerAttitude",
        "eci",
        _star_tracker_to,
        _star_tracker_from,
        1,
    ),
    SensorChannel(
        "magnetometer",
        "/sensors/magnetometer",
        "sensor_msgs/msg/MagneticField",
        "body",
        _magnetometer_to,
        _magnetometer_from,
        2,
    ),
    SensorChannel(
        "gps", "/sensors/gps", "membrane_sil_interfaces/msg/GpsSolution", "eci", _gps_to, _gps_from, 3
    ),
    SensorChannel(
        "membrane_camera",
        "/sensors/membrane_camera",
        "membrane_sil_interfaces/msg/MembraneCameraObservation",
        "body",
        _camera_to,
        _camera_from,
    ),
    SensorChannel(
        "sun_sensor", "/sensors/sun", "membrane_sil_interfaces/msg/SunSensor", "body", _sun_to, _sun_from, 4
    ),
    SensorChannel(
        "mtq_telemetry",
        "/sensors/mtq_telemetry",
        "geometry_msgs/msg/Vector3Stamped",
        "body",
        _mtq_to,
        _mtq_from,
    ),
    SensorChannel(
        "loop_telemetry",
        "/sensors/loop_telemetry",
        "membrane_sil_interfaces/msg/LoopCurrentTelemetry",
        "body",
        _loop_to,
        _loop_from,
    ),
)

BY_SENSOR: dict[str, SensorChannel] = {c.sensor: c for c in CHANNELS}
BY_TOPIC: dict[str, SensorChannel] = {c.topic: c for c in CHANNELS}
# the channels the flight software feeds to the estimator, in rank order (ties: table order)
ESTIMATOR_CHANNELS: tuple[SensorChannel, ...] = tuple(
    sorted((c for c in CHANNELS if c.estimator_rank is not None), key=lambda c: c.estimator_rank or 0)
)
