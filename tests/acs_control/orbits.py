"""A circular test orbit at 1000 km shared by the acs_control tests."""

from __future__ import annotations

import numpy as np

MU = 6.67e-11 * 5.97e24  # m^3/s^2, as the flight software's orbit model (acs.yaml)
RADIUS_M = 7.371e6


def circular_orbit(inc_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """(r, v) eci on the ascending node of a circular orbit of inclination inc_deg."""
    i = np.radians(inc_deg)
    v = np.sqrt(MU / RADIUS_M)
    return np.array([RADIUS_M, 0.0, 0.0]), v * np.array([0.0, np.cos(i), np.sin(i)])
