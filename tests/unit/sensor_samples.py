"""A random sample of each sensor unit, in the channel table's value form (the dict that
`sensor_channels` rows write into and read from a message): for the frame reader and writer tests."""

from __future__ import annotations

from typing import Any

import numpy as np


def random_sample(sensor: str, rng: np.random.Generator) -> dict[str, Any]:
    v3 = rng.standard_normal
    n = int(rng.integers(0, 8))
    samples: dict[str, dict[str, Any]] = {
        "gyro": {"angular_velocity": v3(3), "variance": float(rng.random())},
        "star_tracker": {
            "orientation": v3(4),
            "valid": bool(rng.random() < 0.5),
            "status": int(rng.integers(0, 6)),
            "sigma": v3(3),
        },
        "magnetometer": {"field": v3(3), "variance": float(rng.random())},
        "gps": {
            "fix": bool(rng.random() < 0.5),
            "position": v3(3),
            "velocity": v3(3),
            "position_sigma_m": float(rng.random()),
            "velocity_sigma_mps": float(rng.random()),
        },
        "membrane_camera": {
            "valid": bool(rng.random() < 0.5),
            "indices": rng.integers(0, 221, n),
            "displacement": v3((n, 3)),
        },
        "sun_sensor": {"direction": v3(3), "valid": bool(rng.random() < 0.5)},
        "mtq_telemetry": {"dipole": v3(3)},
        "loop_telemetry": {"current": v3(n)},
    }
    return samples[sensor]
