# Hub-mounted camera observation of membrane-edge particles (thesis eq. 5-26 input), on /sensors/membrane_camera.

# stamp: exposure time. frame_id: "body".
std_msgs/Header header

bool valid

# Indices of the observed particles (order as in docs/plant.md).
uint32[] particle_indices

# Displacement of each observed particle from its rest position in the spinning equilibrium,
# m, body axes, flattened (dx0, dy0, dz0, dx1, ...).
float64[] edge_displacement_body
