# Actuator command from acs_node to sim_node for one lockstep control step.
# The plant holds it constant (zero-order hold) until the next command.

# stamp: sim time of the control step this command answers (equals the /truth/state stamp of step `step`).
# frame_id: "body".
std_msgs/Header header

# Lockstep control-step index k this command is for (sim_node waits for exactly this index).
uint64 step

# Magnetic torquer dipole m_b, A m^2, body axes.
geometry_msgs/Vector3 mtq_dipole

# Current in each membrane wire loop, A. Positive = loop dipole along +z_body
# (thesis §3.1: "clockwise about the spin axis"). Length = number of loops.
float64[] loop_currents

# ACS mode that produced this command (AcsStatus.MODE_* values).
uint8 mode
