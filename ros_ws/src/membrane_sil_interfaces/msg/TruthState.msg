# True plant state at one lockstep step, published by sim_node on /truth/state.
# Flight software never subscribes to this; sensors_node, the recorder and tests do.

# stamp: sim time of the state. frame_id: "eci".
std_msgs/Header header

# Lockstep control-step index k.
uint64 step

# Hub attitude: body frame relative to eci, (x, y, z, w), v_eci = q v_body q*.
geometry_msgs/Quaternion hub_attitude_eci

# Hub angular velocity w.r.t. eci, rad/s, body axes.
geometry_msgs/Vector3 hub_angular_velocity_body

# System centre of mass from the Earth centre, m, eci.
geometry_msgs/Point position_eci

# Velocity of the centre of mass, m/s, eci.
geometry_msgs/Vector3 velocity_eci

# Geomagnetic field at the centre of mass, T, eci and body axes.
geometry_msgs/Vector3 magnetic_field_eci
geometry_msgs/Vector3 magnetic_field_body

# Spin axis (body +z) as a unit vector in eci.
geometry_msgs/Vector3 spin_axis_eci

# Unit vector from the Earth centre to the Sun, eci; true when the CM is in the Earth's shadow.
geometry_msgs/Vector3 sun_direction_eci
bool in_eclipse

# Membrane particles: count and positions from the system CM in body axes, m,
# flattened (x0, y0, z0, x1, ...). Particle order is documented in docs/plant.md.
uint32 particle_count
float64[] membrane_positions_body

# Actuator command the plant actually applied over the step that ended here (after rejection of bad input).
geometry_msgs/Vector3 mtq_dipole_applied
float64[] loop_currents_applied

# Cumulative count of actuator commands rejected as non-finite or out of range.
uint32 rejected_commands

# Total mechanical energy in the CM frame, J (for physics checks and plots).
float64 energy_j
