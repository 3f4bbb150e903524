# STAND-IN plant (rigid hub + rigid flat membrane, no membrane dynamics). It exists only so the
# foundation graph runs end to end; issue 7 replaces it with the thesis's 221-particle model.
hub_inertia_kgm2: [253.0, 253.0, 473.0]   # rigid hub + flat 2.4 kg membrane (about the spin axis: 94.4 + 2 x 45.4 + wires)
total_mass_kg: 297.5
loop_area_m2: [56.25, 56.25, 56.25, 56.25]  # four quadrant loops, layout A
grid_points: 11                           # membrane rest positions reported on an 11 x 11 grid (+ cell centres)
membrane_size_m: 15.0
earth_radius_m: 6371000.0                 # thesis erratum: R_E not given; 6371 km reproduces m_bz = 488 A m^2
mu_earth_m3ps2: 3.98199e14                # G * M_E = 6.67e-11 * 5.97e24
earth_dipole_am2: 7.72e22
dipole_sign: thesis                       # thesis: +z_in (reproduces eqs. 5-6, 5-9/5-10); physical: -z_in
substep_s: 0.05                           # RK4 step of the rigid-body stand-in
