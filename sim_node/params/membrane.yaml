# Nonlinear plant parameters: thesis Table 4-1 (Yamada 2021), the ONE source for sim_node/plant.
# Plain YAML (not a ROS parameter file). Loaded strictly by sim_node/plant/parameters.py:
# unknown / missing keys are errors. Errata decisions are commented beside each entry and
# collected in docs/plant.md ("Errata and modelling decisions").

membrane:
  side_m: 15.0                  # Table 4-1: 2.25e+2 m^2, square 15.0 m (sec. 2.1 footnote)
  cells_per_side: 10            # 11 x 11 grid nodes + 10 x 10 cell centres = 221 particles (verbatim)
  thickness_m: 7.5e-6           # 7.50 um
  density_kg_m3: 1420.0         # 1.42e+3 kg/m^3 -> 1.065e-2 kg/m^2, 2.396 kg total
  youngs_modulus_pa: 3.2e+9      # 3.20 GPa
  poisson_ratio: 0.34           # 3.4e-1
  damping_ratio: 0.02           # zeta: c = 2 zeta sqrt(k m_bar), m_bar = mean of the 2 end-particle masses
  buckling_coefficient_g: 100.0 # ERRATUM (3-7): l_cr = g pi^2 h^2 / (12 l0) (critical compressive
                                # displacement, ~3.1 nm), not l - g pi^2 h^2 / (12 l)
  # MASS LUMPING (unspecified in thesis): each triangle's mass split 1/3 per vertex.

wire:
  youngs_modulus_pa: 1.3e+11     # 1.30e+2 GPa (copper)
  thickness_m: 1.8e-5           # 18.0 um
  width_m: 5.0e-3               # 5.00 mm -> A = 9.0e-8 m^2, EA/l0 = 7.8e+3 N/m per 1.5 m element
  density_kg_m3: 8960.0         # 8.96e+3 kg/m^3 -> 8.06e-4 kg/m
  corner_rest_angle_rad: 1.5707963267948966  # Table 4-1 prints 1.57 rad; exact pi/2 used (rest angle
                                # 0 on sides). BENDING SIGN ERRATUM: (3-18)-(3-24) read literally push
                                # a bent joint away from phi_0; the restoring sign (gradient of
                                # E = EJ/(2 l0) (phi - phi_0)^2) is used, with a phi/sin(phi) guard.
  bending_inertia_mode: by_joint  # J_w unspecified: in-plane J = t b^3/12 at loop corners,
                                # out-of-plane J = b t^3/12 on straight runs ("by_joint")
  total_mass_kg: null           # MASS LUMPING: null = density x length (layout A: 120 m, 96.8 g),
                                # half of each element at each end node. Table 4-1's 90 g is not
                                # consistent with a grid-aligned layout; set 0.090 to scale to it.
  loops_m:                      # WIRE LAYOUT (Fig. 3-1 missing): layout A, one square loop per
                                # quadrant on [0, 7.5]^2, edges on grid lines, loops share the central
                                # cross (A_w = 225 m^2). Corners must be grid nodes. Positive current
                                # = counter-clockwise seen from +z_body = loop dipole along +z_body.
    - [0.0, 0.0, 7.5, 7.5]
    - [-7.5, 0.0, 0.0, 7.5]
    - [-7.5, -7.5, 0.0, 0.0]
    - [0.0, -7.5, 7.5, 0.0]

hub:
  mass_kg: 295.0                # 2.95e+2 kg
  inertia_diag_kg_m2: [62.9, 62.9, 94.4]   # verbatim; attached-node masses are added (lumped) on top
  size_m: [3.0, 3.0, 2.0]       # 3.00 x 3.00 x 2.00 m (membrane plane through the hub CM, z_b = 0)
  attach_half_width_m: 1.5      # NODES UNDER THE HUB: all 13 nodes with |x|,|y| <= 1.5 m (the 8
                                # perimeter connection points + 5 inside) are rigidly attached; their
                                # masses are lumped into the hub; the 28 membrane line elements with
                                # both ends attached are dropped (wire elements are kept).

orbit:
  altitude_km: 1000.0           # 1.00e+3 km, circular (e = 0); same name as the scenario's orbit.altitude_km
  inclination_deg: 99.5         # not in Table 4-1; 99.5 deg for the sec. 4.5 / 5.3 studies
  raan_deg: 0.0                 # 0.00 rad
  phase_deg: 0.0                # argument of latitude at t = 0: 0.00 rad
  earth_radius_m: 6371000.0     # EARTH RADIUS (not given): 6371 km, a = 7371 km reproduces m_bz = 488
  gravitational_constant: 6.67e-11  # verbatim; mu = G M = 3.982e+14 m^3/s^2 (not the WGS84 3.986e+14)
  earth_mass_kg: 5.97e+24        # verbatim

field:
  model: dipole                 # centred, non-tilted, non-rotating dipole (3-28), evaluated at the CM,
                                # uniform over the craft; "uniform" / "off" are for tests
  dipole_moment_a_m2: 7.72e+22   # |m_E|
  vacuum_permeability: 1.2566370614359173e-06  # 4 pi 1e-7 H/m
  dipole_sign: thesis           # DIPOLE SIGN: "thesis" = m_E along +z_in (the only sign consistent with
                                # (5-6), (4-23); B = -B0 z_in at the equator); "physical" = -z_in
  uniform_field_eci_t: [0.0, 0.0, 0.0]   # used only when model = uniform

physics:
  gravity: true                 # false: no differential (tidal) gravity and no gravity-gradient torque;
                                # the CM then rides the reference orbit (freely falling frame)
  structural_damping: true      # membrane dampers (3-9); the wire has no damper in the thesis
  wire_bending: true            # rotational springs EJ/l0 (3-18)-(3-24)

initial:
  spin_rate_radps: 0.1          # SPIN ERRATUM: Table 4-1 prints 1.00e-2; 0.100 rad/s is required by
                                # Table 4-2, the modal frequencies and m_bz = 488 A m^2
  base_attitude: orbit_plane    # body axes = orbit-plane axes (z_b = orbit normal), thesis Ch. 4 / 5.3;
                                # "lvlh": z_b = nadir, x_b = orbit normal, rate + n_o C_hb x_h (5.2)
  tilt_deg: 10.0                # delta alpha_ob = [10, 0, 0] deg (Table 4-5, Table 5-1)
  tilt_axis_base: [1.0, 0.0, 0.0]  # rigid rotation axis in the base frame (x_o = alpha_1 of 3-1-2)
  spin_phase_deg: 0.0           # initial alpha_3

integrator:
  method: rk4                   # 4th-order Runge-Kutta (Table 4-1), of the reference and scaled_inplane formulations
  formulation: leapfrog         # FORMULATION (docs/plant.md sec. 10): "leapfrog" (default) = the thesis model
                                # unchanged, kick-drift-kick (velocity Verlet) at leapfrog_time_step_s: one
                                # force evaluation per step instead of RK4's four; agreement with the RK4
                                # reference on the validation cases: tests/plant/test_plant_formulation.py.
                                # "reference" = the thesis: RK4 at time_step_s. "scaled_inplane" = in-plane
                                # stiffness / s, RK4 at scaled_inplane_time_step_s (faster, less accurate on
                                # the hub-driven Case 2; kept for comparison)
  time_step_s: 5.0e-4           # 5.00e-4 s (Table 4-1); explicit stability limit ~9.6e-4 s
  finite_check_interval_steps: 200  # non-finite state check period inside the compiled loop
  scaled_inplane_stiffness_divisor: 25.0  # s; in-plane frequencies / sqrt(s) = / 5, strains x 25 (~4e-6);
                                          # 25 rather than 36: on Case 3 its 300 s statistics fall inside
                                          # the reference's own ensemble spread, s = 36's do not (docs/plant.md)
  scaled_inplane_time_step_s: 3.125e-3    # 32 steps per 0.1 s control period: omega_max dt = 604 x 3.125e-3
                                          # = 1.89, 67 % of RK4's limit 2.83 (the thesis step: 1.51 = 53 %);
                                          # against 2.5e-3 the validation statistics do not move (docs/plant.md)
  leapfrog_time_step_s: 5.0e-4  # the thesis step (200 per 0.1 s lockstep period). Leapfrog is stable for
                                # omega_max dt < 2: omega_max = 3 019 rad/s (3 095 with every element taut) gives
                                # 1.51-1.55, 77 % of the limit; stable in open loop at 5 A and 1000 A m^2 (1.5 m
                                # corner) up to 6.25e-4 s. Needs physics.structural_damping (docs/plant.md 10.1).

equilibrium:
  tolerance_m: 1.0e-12          # Newton-Raphson |delta r|_max (epsilon unspecified in the thesis)
  max_iterations: 50
