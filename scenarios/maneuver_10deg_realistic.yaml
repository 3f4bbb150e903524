# maneuver_10deg (re-point the spin axis from a 10 deg tilt to the orbit normal, sensors and filter in
# the loop, realistic actuator limits) with a flight software that does not know the vehicle exactly:
# the truth is the realistic world (IGRF-14, J2: the scenario defaults), the flight software flies on
# its on-board IGRF and its configuration (acs_node/params/vehicle.yaml) gets the knowledge errors below. Each value: its source, or [choice] and the reason; the sources in
# full are in docs/flight_configuration.md ("Realistic errors").
name: maneuver_10deg_realistic
description: MANEUVER from a 10 deg spin-axis tilt to the orbit normal with realistic knowledge errors.
duration_s: 4000.0
seed: 1
orbit:
  inclination_deg: 99.5
initial:
  base_attitude: orbit_plane
  tilt_deg: 10.0
metrics:
  convergence_threshold_deg: 0.1
knowledge:
  hub_mass_fraction: 0.01              # [choice] 1 %: a weighed hub; the rest is harness and balance-mass
                                       # bookkeeping
  hub_inertia_fraction: [0.03, -0.02, 0.05]   # [choice] 2-5 % per axis: inertia from a point-mass /
                                       # CAD analysis (as the Space Firefly report's Table 19, which states
                                       # no uncertainty), no in-orbit identification (ALOS identified its
                                       # mass parameters in orbit to <= 1 %, JAXA-SP-05-025)
  membrane_youngs_modulus_fraction: -0.10   # [choice] -10 %: film modulus with temperature and lot; a
                                       # modal-frequency error of ~5 %, inside the 20-30 % modal-frequency
                                       # tolerance of ETS-VIII's flexible model (JAXA-SP-05-025)
  membrane_areal_density_fraction: 0.05     # [choice] +5 %: coatings, adhesive and seams outside the
                                       # design areal density
  loop_area_fraction: -0.02            # [choice] -2 %: the wire routed ~4 cm inside the 7.5 m grid lines
                                       # ((7.42 / 7.5)^2 = 0.979)
  magnetometer_loop_coefficient_fraction: 0.05   # [choice] +5 %: the loops' field at the magnetometer
                                       # cannot be calibrated on the ground with the 15 m membrane deployed
  magnetometer_mtq_coupling_fraction: 0.04   # +4 %: the MTQ effect on orbit exceeded the model by ~4 %
                                       # (temperature dependence of the MTQ output), mu-LabSat on-orbit
                                       # results, JAXA-SP-05-025
  star_tracker_alignment_rad: [-4.8e-5, 4.8e-5, 0.0]   # 10 arcsec per cross axis: the ALOS in-orbit
                                       # STT-IRU alignment variation <= 10 arcsec (JAXA-SP-05-025); sign
                                       # [choice]: adding to the tracker's residual mounting error
                                       # (sensors.star_tracker.misalignment_rad), the pessimistic case
ground:
  timeline:
    # t = 70 s: after the GPS warm start (60 s), so the ACS has orbit knowledge for the orbit frame
    - {t: 70.0, mode: MANEUVER, target: {frame: orbit, direction: [0.0, 0.0, 1.0]}}
# sil campaign (docs/campaigns.md): the dispersed Monte Carlo of this maneuver. Each run draws its
# initial state, its knowledge errors and its sensor calibration errors from its seed (on top of the
# per-seed sensor noise); the knowledge errors are dispersed around zero with the magnitudes stated
# above as 1 sigma [choice: the stated values are one plausible draw, not a known bias].
dispersions:
  initial.tilt_deg: {dist: truncnormal, sigma: 1.0, low: 7.0, high: 13.0}   # 10 deg +- 1 deg (1 sigma)
  initial.transverse_rate_radps: {dist: normal, sigma: 1.0e-4}   # rad/s per axis: a residual nutation
  orbit.phase_deg: {dist: uniform, low: 0.0, high: 360.0}         # start anywhere along the orbit
  knowledge.hub_mass_fraction: {dist: normal, mean: 0.0, sigma: 0.01}
  knowledge.hub_inertia_fraction: {dist: normal, mean: 0.0, sigma: 0.04}
  knowledge.membrane_youngs_modulus_fraction: {dist: normal, mean: 0.0, sigma: 0.10}
  knowledge.membrane_areal_density_fraction: {dist: normal, mean: 0.0, sigma: 0.05}
  knowledge.loop_area_fraction: {dist: truncnormal, mean: -0.02, sigma: 0.01, low: -0.05, high: 0.0}
  knowledge.magnetometer_loop_coefficient_fraction: {dist: normal, mean: 0.0, sigma: 0.05}
  knowledge.magnetometer_mtq_coupling_fraction: {dist: normal, mean: 0.0, sigma: 0.04}
  knowledge.star_tracker_alignment_rad: {dist: normal, mean: 0.0, sigma: 4.8e-5}   # 10 arcsec per axis
  sensors.gyro.bias_radps: {dist: normal, mean: 0.0, sigma: 2.0e-5}   # ~4 deg/hr turn-on bias per axis
  sensors.magnetometer.hard_iron_t: {dist: normal, mean: 0.0, sigma: 3.0e-7}
criteria:                  # the acceptance criteria of tests/acceptance (issue 4): per run
  checks:
    - exit_status == completed
    - pointing_error_final_deg <= 0.1
    - convergence_time_s <= 4000
    - corner_displacement_max_fraction <= 0.015
    - fdir_events == 0
    - lockstep_misses == 0
  success_probability: 0.95
  confidence: 0.95
