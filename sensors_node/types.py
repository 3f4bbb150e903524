"""What the sensor models take and return (ROS-free). The adapter converts to and from messages."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TruthSample:
    """One /truth/state, in SI units; frames as in TruthState.msg."""

    time_ns: int
    hub_attitude_eci: FloatArray  # (4,) x, y, z, w: body -> eci
    hub_angular_velocity_body: FloatArray  # (3,) rad/s
    position_eci: FloatArray  # (3,) m
    velocity_eci: FloatArray  # (3,) m/s
    magnetic_field_body: FloatArray  # (3,) T, geomagnetic field only (no spacecraft fields)
    membrane_positions_body: FloatArray  # (n, 3) m, from the CM
    sun_direction_eci: FloatArray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))  # unit vector
    in_eclipse: bool = False
    mtq_dipole_applied: FloatArray = field(default_factory=lambda: np.zeros(3))  # A m^2, body
    loop_currents_applied: FloatArray = field(default_factory=lambda: np.zeros(4))  # A


@dataclass(frozen=True)
class Measurement:
    sensor: str  # gyro | star_tracker | magnetometer | gps | sun_sensor | membrane_camera
    time_ns: int  # measurement time (becomes header.stamp); publication happens later by the latency
    value: dict[str, Any]
