"""The truth environment sim_node runs in: orbit models (Kepler, J2) and geomagnetic field models
(thesis dipole, physical dipole, IGRF-14). docs/environment.md states the equations and limits."""
