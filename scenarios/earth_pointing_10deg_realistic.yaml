# earth_pointing_10deg in the realistic world: the truth field is IGRF-14 and the orbit J2 (the scenario
# defaults, docs/environment.md), the flight software flies on its on-board IGRF and on a flight
# configuration with the knowledge errors of maneuver_10deg_realistic.yaml (sources there and in
# docs/flight_configuration.md). The thesis-world case is earth_pointing_10deg.yaml.
name: earth_pointing_10deg_realistic
description: NOMINAL Earth pointing over one orbit at i = 10 deg in the realistic world (IGRF-14, J2) with knowledge errors.
duration_s: 6301.0
seed: 1
orbit:
  phase_deg: 90.0           # start at local dawn/dusk: the zenith star tracker (body -z) sees the Sun near
                            # local noon (30 deg cone) and could not make its first fix at phase 0 (docs/sensors.md)
  inclination_deg: 10.0
initial:
  base_attitude: lvlh
  tilt_deg: 0.0
metrics:
  convergence_threshold_deg: 15.0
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
    - {t: 0.0, mode: NOMINAL}
sensors:
  gps:
    power_on_s: -60.0         # steady operations: the receiver has tracked since before t = 0 (fix at t = 0)
