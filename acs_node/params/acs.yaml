# acs_node parameters. The controllers and the estimator are STAND-INS until issue 4
# (multiplicative EKF, modal estimate, thesis §5.2/§5.3 laws).
acs_node:
  ros__parameters:
    loop_count: 4
    limits:
      mtq_dipole_am2: 1000.0      # per axis (issue 4 default: realistic MTQ)
      loop_current_a: 5.0
    safe:
      bdot_gain: 2.0e9            # A m^2 per (T/s); stand-in B-dot damping
    pointing:
      kp: 0.05                    # stand-in spin-axis law: N m along the target error
      kd: 1.0                     # N m s on the transverse rate (nutation damping)
      convergence_deg: 0.1
    open_loop:                    # constant actuator command instead of the control laws (thesis open-loop
      enabled: false              # cases, Table 4-5 and the 5.2 feed-forward); limits still apply
      mtq_dipole_am2: [0.0, 0.0, 0.0]
      loop_current_a: 0.0         # the same current in every loop, A
    fdir:
      max_rate_radps: 0.5         # body rate magnitude beyond which the ACS goes to SAFE
      sensor_timeout_s: 5.0       # no gyro sample for this long -> SAFE
