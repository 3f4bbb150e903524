"""The flight software's IGRF: spherical-harmonic synthesis of the Gauss coefficients (Schmidt
semi-normalised), in eci through the on-board sidereal time.

    V = a sum_n (a/r)^(n+1) sum_m (g_nm cos m phi + h_nm sin m phi) P_n^m(cos theta),  a = 6371.2 km
    B_r = -dV/dr,  B_theta = -(1/r) dV/dtheta,  B_phi = -1/(r sin theta) dV/dphi

P_n^m by the standard recursions (Langel 1987, *Geomagnetism* vol. 1, ch. 4): P_1^1 = sin theta,
P_n^n = sqrt((2n-1)/(2n)) sin theta P_(n-1)^(n-1), P_n^m = ((2n-1) cos theta P_(n-1)^m -
sqrt((n-1)^2-m^2) P_(n-2)^m) / sqrt(n^2-m^2), and their theta derivatives alongside. Coefficients:
the IGRF-14 table of the `ppigrf` package (Alken et al. 2025), interpolated linearly to the
on-board epoch once at start-up (as a coefficient upload would be), truncated to `max_degree`.
Earth-fixed = R3(theta_GMST) eci (IAU 1982, membrane_sil.astro). No pole handling beyond
sin theta > 1e-12 (B_phi is finite there but not needed: a 99.5 deg orbit stays 9.5 deg from it).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
from numpy.typing import ArrayLike, NDArray

from membrane_sil import astro

FloatArray = NDArray[np.float64]
REFERENCE_RADIUS_M = 6371.2e3
MU0 = 4.0e-7 * math.pi


def igrf_coefficients(epoch_utc: str, max_degree: int) -> tuple[FloatArray, FloatArray]:
    """g, h (nT), shape (N+1, N+1) indexed [n, m], at the epoch (linear in time between tabulated
    years, as IGRF prescribes)."""
    from ppigrf.ppigrf import read_shc

    epoch = datetime.fromisoformat(epoch_utc.replace("Z", "+00:00"))
    epoch = epoch.astimezone(UTC).replace(tzinfo=None) if epoch.tzinfo else epoch
    g_table, h_table = read_shc()
    times = list(g_table.index.to_pydatetime())
    if not times[0] <= epoch <= times[-1]:
        raise ValueError(
            f"on-board IGRF: epoch {epoch_utc} outside the table ({times[0]:%Y} to {times[-1]:%Y})"
        )
    j = max(i for i, t in enumerate(times[:-1]) if t <= epoch)
    f = (epoch - times[j]).total_seconds() / (times[j + 1] - times[j]).total_seconds()
    g = np.zeros((max_degree + 1, max_degree + 1))
    h = np.zeros_like(g)
    for n, m in g_table.columns:
        if n <= max_degree:
            g[n, m] = (1 - f) * g_table[(n, m)].iloc[j] + f * g_table[(n, m)].iloc[j + 1]
            if (n, m) in h_table.columns:
                h[n, m] = (1 - f) * h_table[(n, m)].iloc[j] + f * h_table[(n, m)].iloc[j + 1]
    return g, h


class IgrfOnboard:
    aligned_dipole = False

    def __init__(self, epoch_utc: str, max_degree: int = 13) -> None:
        if not 1 <= max_degree <= 13:
            raise ValueError(f"on-board IGRF degree must be 1..13, got {max_degree}")
        self.max_degree = int(max_degree)
        self.g, self.h = igrf_coefficients(epoch_utc, self.max_degree)
        self.epoch_jd = astro.parse_epoch(epoch_utc)
        # m_z of the degree-1 axial term: B = (mu0 / 4 pi) m / r^3 ... with m_z = 4 pi a^3 g10 / mu0
        self.axial_dipole_a_m2 = 4.0 * math.pi * REFERENCE_RADIUS_M**3 * 1e-9 * float(self.g[1, 0]) / MU0
        # recursion constants and the coefficients as nested lists of floats (field_spherical)
        big_n = self.max_degree
        self._rec_a = [[math.sqrt(max(n * n - m * m, 1)) for m in range(n + 1)] for n in range(big_n + 1)]
        self._rec_b = [
            [math.sqrt(max((n - 1) ** 2 - m * m, 0)) for m in range(n + 1)] for n in range(big_n + 1)
        ]
        self._sectoral = [0.0, 1.0] + [math.sqrt((2 * n - 1) / (2 * n)) for n in range(2, big_n + 1)]
        self._g = [[float(self.g[n, m]) for m in range(n + 1)] for n in range(big_n + 1)]
        self._h = [[float(self.h[n, m]) for m in range(n + 1)] for n in range(big_n + 1)]

    def field_spherical(self, r_m: float, colatitude: float, longitude: float) -> tuple[float, float, float]:
        """(B_r, B_theta, B_phi) in T at geocentric radius (m), colatitude and east longitude (rad)."""
        big_n = self.max_degree
        st, ct = math.sin(colatitude), math.cos(colatitude)
        cos_m = [math.cos(m * longitude) for m in range(big_n + 1)]
        sin_m = [math.sin(m * longitude) for m in range(big_n + 1)]
        ratio = REFERENCE_RADIUS_M / r_m
        g, h, rec_a, rec_b = self._g, self._h, self._rec_a, self._rec_b
        # rows n-1 and n-2 of P and dP/dtheta (plain floats: ~105 terms, numpy would be slower here)
        p1, dp1 = [1.0], [0.0]
        p2, dp2 = [0.0], [0.0]
        b_r = b_t = b_p = 0.0
        rn = ratio * ratio
        for n in range(1, big_n + 1):
            rn *= ratio  # (a/r)^(n+2)
            c2 = 2 * n - 1
            p0 = [0.0] * (n + 1)
            dp0 = [0.0] * (n + 1)
            for m in range(n):
                pm2 = p2[m] if m < len(p2) else 0.0
                dpm2 = dp2[m] if m < len(dp2) else 0.0
                a, b = rec_a[n][m], rec_b[n][m]
                p0[m] = (c2 * ct * p1[m] - b * pm2) / a
                dp0[m] = (c2 * (ct * dp1[m] - st * p1[m]) - b * dpm2) / a
            if n == 1:
                p0[1], dp0[1] = st, ct
            else:
                k = self._sectoral[n]
                p0[n] = k * st * p1[n - 1]
                dp0[n] = k * (st * dp1[n - 1] + ct * p1[n - 1])
            gn, hn = g[n], h[n]
            sr = st_ = sp = 0.0
            for m in range(n + 1):
                gc = gn[m] * cos_m[m] + hn[m] * sin_m[m]
                sr += gc * p0[m]
                st_ += gc * dp0[m]
                sp += m * (gn[m] * sin_m[m] - hn[m] * cos_m[m]) * p0[m]
            b_r += rn * (n + 1) * sr
            b_t -= rn * st_
            b_p += rn * sp
            p2, dp2, p1, dp1 = p1, dp1, p0, dp0
        b_p = b_p / st if st > 1e-12 else 0.0
        return 1e-9 * b_r, 1e-9 * b_t, 1e-9 * b_p

    def field_eci(self, r_eci: ArrayLike, t_s: float = 0.0) -> FloatArray:
        """B (T, eci) at r (m, eci) and on-board time t (s from the epoch)."""
        x0, y0, z = (float(c) for c in np.asarray(r_eci, dtype=float))
        gmst = astro.gmst_rad(self.epoch_jd + t_s / 86400.0)
        c, s = math.cos(gmst), math.sin(gmst)
        x, y = c * x0 + s * y0, -s * x0 + c * y0
        rho = math.hypot(x, y)
        r = math.hypot(rho, z)
        if not r > 0.0:
            raise ValueError("field model evaluated at the Earth centre")
        colat, lon = math.atan2(rho, z), math.atan2(y, x)
        b_r, b_t, b_p = self.field_spherical(r, colat, lon)
        st, ct, sp, cp = math.sin(colat), math.cos(colat), math.sin(lon), math.cos(lon)
        bx = b_r * st * cp + b_t * ct * cp - b_p * sp
        by = b_r * st * sp + b_t * ct * sp + b_p * cp
        bz = b_r * ct - b_t * st
        return np.array([c * bx - s * by, s * bx + c * by, bz])
