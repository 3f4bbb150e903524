"""IGRF-14 truth field (`environment.field_model: igrf`), evaluated with `ppigrf`.

ppigrf (Laundal et al., maintained; the IGRF-14 coefficients, Alken et al. 2025, doi
10.5281/zenodo.14012302, ship in its wheel: nothing is downloaded) gives B in geocentric spherical
components (B_r, B_theta, B_phi) at (r, colatitude, east longitude) of the Earth-fixed frame. Here:

    r_ecef = R3(theta_GMST(t)) r_eci,      B_eci = R3(theta_GMST(t))^T B_ecef,
    B_ecef = B_r e_r + B_theta e_theta + B_phi e_phi

with theta_GMST of membrane_sil.astro (IAU 1982; eci is the mean equator and equinox of date, so
no precession enters; nutation and polar motion, < 20 arcsec, are neglected). The Gauss
coefficients are ppigrf's linear-in-time interpolation at the run's epoch; their secular variation
over a run (~20 nT per year at the Earth's surface, < 0.1 nT per day here) is neglected.

Validity: IGRF-14 covers 1900.0-2030.0 (definitive to 2020, predictive secular variation
2025-2030). An epoch (or epoch + duration) outside it is refused (`check_validity`).
"""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

import numpy as np
from numpy.typing import NDArray

from membrane_sil import astro

FloatArray = NDArray[np.float64]
VALID_FROM = datetime(1900, 1, 1, tzinfo=UTC)
VALID_UNTIL = datetime(2030, 1, 1, tzinfo=UTC)
MAX_DEGREE = 13


def epoch_datetime(epoch_utc: str) -> datetime:
    t = datetime.fromisoformat(epoch_utc.replace("Z", "+00:00"))
    return t if t.tzinfo is not None else t.replace(tzinfo=UTC)


def check_validity(epoch_utc: str, duration_s: float) -> None:
    """ValueError when [epoch, epoch + duration] leaves IGRF-14's 1900.0-2030.0 window."""
    start = epoch_datetime(epoch_utc)
    end = start + timedelta(seconds=float(duration_s))
    if start < VALID_FROM or end > VALID_UNTIL:
        raise ValueError(
            f"epoch {epoch_utc} + {duration_s:g} s is outside IGRF-14's validity "
            f"({VALID_FROM:%Y-%m-%d} to {VALID_UNTIL:%Y-%m-%d})"
        )


class IgrfField:
    """B (T, eci) of IGRF-14 up to `max_degree` at the run's epoch plus t."""

    def __init__(self, epoch_utc: str, max_degree: int = MAX_DEGREE) -> None:
        if not 1 <= max_degree <= MAX_DEGREE:
            raise ValueError(f"IGRF degree must be 1..{MAX_DEGREE}, got {max_degree}")
        self.epoch = epoch_datetime(epoch_utc)
        self.epoch_jd = astro.julian_date(self.epoch)
        self.max_degree = int(max_degree)

    def field_eci(self, times_s: FloatArray, positions_eci: FloatArray) -> FloatArray:
        """(n, 3) T at n (time s from the epoch, position m eci) pairs, one vectorised call."""
        import ppigrf  # lazy: pandas + the coefficient file, ~0.5 s, only for IGRF runs

        times = np.atleast_1d(np.asarray(times_s, dtype=float))
        r_eci = np.atleast_2d(np.asarray(positions_eci, dtype=float))
        gmst = np.array([astro.gmst_rad(self.epoch_jd + t / 86400.0) for t in times])
        c, s = np.cos(gmst), np.sin(gmst)
        x = c * r_eci[:, 0] + s * r_eci[:, 1]  # r_ecef = R3(gmst) r_eci
        y = -s * r_eci[:, 0] + c * r_eci[:, 1]
        z = r_eci[:, 2]
        rho = np.hypot(x, y)
        radius_km = np.hypot(rho, z) / 1e3
        colat = np.arctan2(rho, z)
        lon = np.arctan2(y, x)
        naive_epoch = self.epoch.replace(tzinfo=None)  # ppigrf compares with naive pandas times
        b_r, b_t, b_p = ppigrf.igrf_gc(
            radius_km, np.degrees(colat), np.degrees(lon), naive_epoch, max_degree=self.max_degree
        )
        b_r, b_t, b_p = (1e-9 * b.reshape(-1) for b in (b_r, b_t, b_p))  # nT -> T
        st, ct, sp, cp = np.sin(colat), np.cos(colat), np.sin(lon), np.cos(lon)
        bx = b_r * st * cp + b_t * ct * cp - b_p * sp
        by = b_r * st * sp + b_t * ct * sp + b_p * cp
        bz = b_r * ct - b_t * st
        out = np.empty((times.size, 3))
        out[:, 0] = c * bx - s * by  # B_eci = R3(gmst)^T B_ecef
        out[:, 1] = s * bx + c * by
        out[:, 2] = bz
        return out
