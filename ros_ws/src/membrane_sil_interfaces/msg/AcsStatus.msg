# Status of the flight software, on /acs/status once per control step.

uint8 MODE_SAFE=0
uint8 MODE_NOMINAL=1
uint8 MODE_MANEUVER=2

# stamp: sim time of the control step.
std_msgs/Header header

uint64 step
uint8 mode

# Why the ACS is in this mode ("start-up", "ground command 3", "FDIR: rate limit ...").
string mode_reason
uint32 mode_changes

bool estimator_valid

# Estimated angle between the spin axis and its target, deg (-1 when the mode has no target).
float64 pointing_error_estimated_deg

# Target spin-axis direction, unit vector, eci (zero when the mode has no target).
geometry_msgs/Vector3 target_spin_axis_eci

# This step's actuator command, as sent on /acs/actuator_cmd (housekeeping for the ground segment):
# MTQ dipole, A m^2, body axes; current of each membrane loop, A.
geometry_msgs/Vector3 mtq_dipole_commanded
float64[] loop_currents_commanded

# Cumulative sim time with at least one actuator at its limit, s.
float64 saturation_time_s

# FDIR: number of events so far and the most recent one ("" if none).
uint32 fdir_events
string last_fdir_event

uint32 rejected_commands

# Attitude estimator: re-initialisations from a returning star tracker after an outage (not
# divergences, docs/estimator.md) and its most recent event ("" if none).
uint32 estimator_reacquisitions
string last_estimator_event

# FDIR level-1 warnings (a unit's data isolated, the mode kept: GPS, magnetometer): number so far and
# the most recent one ("" if none).
uint32 fdir_warnings
string last_fdir_warning

# FDIR monitors active at this step, comma-separated (faults holding SAFE, then warnings), e.g.
# "estimator,gps"; "" when none.
string active_faults
