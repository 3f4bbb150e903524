# The flight software's own knowledge of the vehicle: the design and ground-calibrated values it
# builds its models from (docs/flight_configuration.md). Plain YAML (not a ROS parameter file), loaded
# strictly by acs_node/vehicle.py (schema there: unknown keys and non-finite values are errors).
# Never read from the plant's (sim_node/params) or the sensors' (sensors_node/params) files: the plant
# keeps the truth; a run's own copy (with the scenario's knowledge.* errors applied) is written by the
# runner to out_dir/params/vehicle.yaml.
# Sources: [TH] Yamada 2021 PhD thesis, Table 4-1 (the design values of the membrane, wire and hub);
# [L-A] wire layout A, the design of docs/plant.md (thesis Fig. 3-1 is missing); [D] the design of the
# hub's equipment layout (magnetometer and MTQ positions; the same design docs/sensors.md describes);
# [GC] ground calibration of the integrated vehicle; [choice] our choice, reason beside it.
# Today every value equals the thesis plant's (so the flight software linearises the same model).

membrane:                       # the membrane block of the linear model (acs_node/control/membrane_geometry.py)
  side_m: 15.0                  # m square side [TH: 2.25e+2 m^2]
  cells_per_side: 10            # 11 x 11 grid nodes + 10 x 10 cell centres = 221 particles [TH]
  thickness_m: 7.5e-6           # m, 7.50 um [TH]
  density_kg_m3: 1420.0         # kg/m^3 [TH] -> areal density 1.065e-2 kg/m^2 (mass lumping 1/3 per vertex)
  youngs_modulus_pa: 3.2e+9     # Pa, 3.20 GPa [TH]
  poisson_ratio: 0.34           # [TH]
  buckling_coefficient_g: 100.0 # l_cr = g pi^2 h^2 / (12 l0) [TH (3-7), as corrected in docs/plant.md]

wire:                           # the wire block: stiffness, mass and loop layout
  youngs_modulus_pa: 1.3e+11    # Pa, copper [TH]
  thickness_m: 1.8e-5           # m, 18.0 um [TH]
  width_m: 5.0e-3               # m, 5.00 mm [TH]
  density_kg_m3: 8960.0         # kg/m^3 [TH]
  total_mass_kg: null           # null = density x length (layout A: 120 m, 96.8 g) [L-A; TH's 90 g is not
                                # consistent with a grid-aligned layout]
  loops_m:                      # m loop rectangles (x_min, y_min, x_max, y_max) at z = 0 [L-A]: one square
                                # loop per quadrant, edges on grid lines; positive current = counter-
                                # clockwise seen from +z_body
    - [0.0, 0.0, 7.5, 7.5]
    - [-7.5, 0.0, 0.0, 7.5]
    - [-7.5, -7.5, 0.0, 0.0]
    - [0.0, -7.5, 7.5, 0.0]
  loop_areas_m2: [56.25, 56.25, 56.25, 56.25]  # m^2 magnetic area of each loop [L-A: 7.5 x 7.5 m]; the
                                # feed-forward's A_w = sum (docs/control.md)

hub:                            # mass properties of the rigid hub (the attached membrane nodes are added)
  mass_kg: 295.0                # kg [TH]
  inertia_diag_kg_m2: [62.9, 62.9, 94.4]  # kg m^2 principal inertia about the hub CM [TH]
  attach_half_width_m: 1.5      # m: grid nodes with |x|, |y| <= this are rigid on the hub [TH: 3 x 3 m hub]

initial:                        # the operating point the model is linearised about
  spin_rate_radps: 0.1          # rad/s nominal spin [TH: 0.100 rad/s, the thesis erratum of Table 4-1's 0.01]

magnetometer_coupling:          # our own fields at the magnetometer, subtracted before the estimator sees a
                                # sample (acs_node/estimation/mag_calibration.py own_field); the switch is
                                # acs.yaml's magnetometer_compensation.enabled
  magnetometer_position_body_m: [1.4, -1.4, 0.9]  # m magnetometer position, body [D: top corner of the
                                # 3 x 3 x 2 m hub]
  mtq_position_body_m: [-1.0, 1.0, -0.5]  # m MTQ dipole position, body [D: opposite lower corner]
  mtq_field_scale: 1.0          # gain on the point-dipole field of the commanded MTQ dipole at the
                                # magnetometer [GC: 1 = the dipole model at the design positions]
  loop_coefficients_t_per_a:    # T/A field of each loop at the magnetometer, one row per loop [GC: the
                                # Biot-Savart field of the layout-A loops at the magnetometer position]
    - [-9.6005e-09, -5.1453e-08, -4.6526e-08]
    - [1.0403e-08, -1.0403e-08, -2.2042e-08]
    - [5.1453e-08, 9.6005e-09, -4.6526e-08]
    - [-5.0071e-08, 5.0071e-08, 1.9226e-07]

star_tracker:                   # the believed tracker-to-body mounting. The tracker reports the body
                                # attitude through the nominal mounting (boresight -z_body); alignment_rad
                                # is the believed residual rotation of the real mounting from the nominal
                                # one, q_m = q_bi (x) exp(alignment): the flight software uses
                                # q_m (x) exp(alignment)^-1
  alignment_rad: [0.0, 0.0, 0.0]  # rad rotation vector, body [GC: the calibration finds no correction]
  alignment_sigma_rad: [1.0e-4, 1.0e-4, 1.0e-4]  # rad stated 1-sigma of that calibration per body axis
                                # [choice: 20.6 arcsec, within the typical 10-30 arcsec of tracker-to-body
                                # alignment knowledge after ground calibration, launch shift and thermal
                                # distortion]. The estimator's consider covariance of the unobservable
                                # alignment (docs/estimator.md); sensors.yaml's misalignment_std_rad is
                                # the same vehicle's truth side
                                # by the estimator (it does not estimate the alignment)

# Gyro calibration: the flight software applies none. It takes the gyro triad's rates as body rates
# (believed scale factor 0 ppm, misalignment 0 rad) and estimates the bias and the spin-rate column
# of the scale/misalignment error in flight (acs.yaml estimator: initial_bias_sigma_radps,
# gyro_spin_coefficient_sigma; docs/estimator.md).
