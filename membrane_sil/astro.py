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


# -- Earth rotation and ground points (for sunlight-reflection targets) --------------------------
EARTH_ROTATION_RADPS = 7.2921150e-5
WGS84_A_M = 6378137.0
WGS84_F = 1.0 / 298.257223563


def gmst_rad(jd_ut1: float) -> float:
    """Greenwich mean sidereal time (IAU 1982, Vallado eq. 3-47), rad; UT1 ~ UTC here."""
    t = (jd_ut1 - JD_J2000) / 36525.0
    seconds = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t**3
    return math.radians((seconds % 86400.0) / 240.0)


def geodetic_to_ecef(latitude_deg: float, longitude_deg: float, altitude_m: float = 0.0) -> FloatArray:
    lat, lon = math.radians(latitude_deg), math.radians(longitude_deg)
    e2 = WGS84_F * (2.0 - WGS84_F)
    n = WGS84_A_M / math.sqrt(1.0 - e2 * math.sin(lat) ** 2)
    return np.array(
        [
            (n + altitude_m) * math.cos(lat) * math.cos(lon),
            (n + altitude_m) * math.cos(lat) * math.sin(lon),
            (n * (1.0 - e2) + altitude_m) * math.sin(lat),
        ]
    )


def ecef_to_eci(r_ecef: FloatArray, jd: float) -> FloatArray:
    """Rotation about z by GMST (no precession, nutation or polar motion: ~0.01 deg class)."""
    g = gmst_rad(jd)
    c, s = math.cos(g), math.sin(g)
    return np.array([c * r_ecef[0] - s * r_ecef[1], s * r_ecef[0] + c * r_ecef[1], r_ecef[2]])


def reflection_normal(
    sun_direction: FloatArray, position_eci: FloatArray, target_eci: FloatArray
) -> FloatArray:
    """Mirror normal that reflects sunlight onto the target: the bisector of the directions to the
    Sun and to the target (the law of reflection; Space Firefly design report, Nagoya University,
    Sect. 2.2), unit vector in eci."""
    to_target = target_eci - position_eci
    to_target = to_target / np.linalg.norm(to_target)
    s = sun_direction / np.linalg.norm(sun_direction)
    n = s + to_target
    norm = float(np.linalg.norm(n))
    if norm < 1e-9:
        raise ValueError("Sun and target are opposite: no reflecting attitude")
    return n / norm
