"""Sun direction and Earth shadow for the truth (environment, not plant dynamics).

Sun: the Astronomical Almanac low-precision formulae (Vallado, *Fundamentals of Astrodynamics*,
alg. 29): about 0.01 deg over 1950-2050, mean equator and equinox of date taken as eci (the
precession between J2000 and date, 0.014 deg/yr, is below what a coarse sun sensor or an
exclusion cone can tell). Shadow: cylindrical Earth shadow (no penumbra).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
JD_J2000 = 2451545.0


def julian_date(utc: datetime) -> float:
    if utc.tzinfo is None:
        utc = utc.replace(tzinfo=UTC)
    j2000 = datetime(2000, 1, 1, 12, 0, 0, tzinfo=UTC)
    return JD_J2000 + (utc - j2000).total_seconds() / 86400.0


def parse_epoch(text: str) -> float:
    """ISO 8601 UTC ('2026-03-20T12:00:00') -> Julian date."""
    try:
        return julian_date(datetime.fromisoformat(text.replace("Z", "+00:00")))
    except ValueError as e:
        raise ValueError(f"epoch '{text}' is not an ISO 8601 date-time") from e


def sun_direction_eci(jd: float) -> FloatArray:
    """Unit vector from the Earth centre to the Sun (Vallado alg. 29)."""
    t = (jd - JD_J2000) / 36525.0
    mean_longitude = math.radians((280.460 + 36000.771 * t) % 360.0)
    mean_anomaly = math.radians((357.5291092 + 35999.05034 * t) % 360.0)
    ecliptic_longitude = (
        mean_longitude
        + math.radians(1.914666471) * math.sin(mean_anomaly)
        + math.radians(0.019994643) * math.sin(2.0 * mean_anomaly)
    )
    obliquity = math.radians(23.439291 - 0.0130042 * t)
    return np.array(
        [
            math.cos(ecliptic_longitude),
            math.cos(obliquity) * math.sin(ecliptic_longitude),
            math.sin(obliquity) * math.sin(ecliptic_longitude),
        ]
    )


def in_cylindrical_shadow(position_eci: FloatArray, sun_direction: FloatArray, earth_radius_m: float) -> bool:
    """Behind the Earth (relative to the Sun) and within one Earth radius of the Sun line."""
    along = float(position_eci @ sun_direction)
    if along >= 0.0:
        return False
    perpendicular = position_eci - along * sun_direction
    return float(perpendicular @ perpendicular) < earth_radius_m * earth_radius_m
