"""Earth constants of the realistic world (`environment.orbit_model: j2`, `field_model: igrf`).

GM and J2: EGM2008 (Pavlis et al., JGR 117, B04406, 2012), as tabulated in Vallado, *Fundamentals
of Astrodynamics and Applications*, 4th ed., Table D-1 (GM = 3.986004415e14 m^3/s^2,
R = 6378136.3 m, J2 = 1.0826267e-3). Orbit altitude is above the WGS-84 equatorial radius.
The thesis world (`kepler`) keeps the thesis's own constants (plant parameter file: G M_E and the
6371 km Earth radius, docs/plant.md).
"""

GM_EARTH_M3PS2 = 3.986004415e14
J2_EARTH = 1.0826267e-3
J2_REFERENCE_RADIUS_M = 6378136.3
WGS84_EQUATORIAL_RADIUS_M = 6378137.0
