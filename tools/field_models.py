"""Compare the truth field models along an orbit: angle and magnitude of the thesis / physical
dipole against IGRF-14 (docs/environment.md prints this table).

    .venv/bin/python tools/field_models.py [--inclination 99.5] [--altitude 1000] [--epoch ISO]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from sim_node.environment.igrf_field import IgrfField
from sim_node.plant.membrane_plant import orbit_plane_axes_eci

MU0_4PI = 1e-7
DIPOLE_MOMENT_A_M2 = 7.72e22  # thesis Table 4-1


def dipole_eci(r: np.ndarray, sign: float) -> np.ndarray:
    """(3-28) with m_E = sign |m_E| z_in, rows of r (m)."""
    m = np.array([0.0, 0.0, sign * MU0_4PI * DIPOLE_MOMENT_A_M2])
    rn = np.linalg.norm(r, axis=1)[:, None]
    return (3.0 * (r @ m)[:, None] * r / rn**2 - m) / rn**3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inclination", type=float, default=99.5)
    ap.add_argument("--altitude", type=float, default=1000.0)
    ap.add_argument("--earth-radius", type=float, default=6371.0e3)
    ap.add_argument("--epoch", default="2026-03-20T12:00:00")
    a = ap.parse_args()
    radius = a.earth_radius + 1e3 * a.altitude
    axes = orbit_plane_axes_eci(math.radians(a.inclination), 0.0)
    n = math.sqrt(3.986e14 / radius**3)
    t = np.linspace(0.0, 2.0 * math.pi / n, 721)
    r = radius * (np.cos(n * t)[:, None] * axes[:, 0] + np.sin(n * t)[:, None] * axes[:, 1])
    b_igrf = IgrfField(a.epoch).field_eci(t, r)
    b_igrf1 = IgrfField(a.epoch, max_degree=1).field_eci(t, r)

    def angle(b1: np.ndarray, b2: np.ndarray) -> np.ndarray:
        c = np.sum(b1 * b2, axis=1) / (np.linalg.norm(b1, axis=1) * np.linalg.norm(b2, axis=1))
        return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))

    print(f"one orbit, i = {a.inclination} deg, {a.altitude} km, epoch {a.epoch}; angle to IGRF-14 (deg)")
    print("| model | min | mean | max | |B| / |B_IGRF| min-max |")
    print("|---|---|---|---|---|")
    for name, b in (
        ("dipole (physical sign)", dipole_eci(r, -1.0)),
        ("dipole_thesis", dipole_eci(r, 1.0)),
        ("IGRF degree 1 (tilted dipole)", b_igrf1),
    ):
        ang = angle(b, b_igrf)
        ratio = np.linalg.norm(b, axis=1) / np.linalg.norm(b_igrf, axis=1)
        stats = f"{ang.min():.1f} | {ang.mean():.1f} | {ang.max():.1f}"
        print(f"| {name} | {stats} | {ratio.min():.2f}-{ratio.max():.2f} |")


if __name__ == "__main__":
    main()
