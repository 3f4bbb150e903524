# Reference shape of the membrane, published once (transient local) by sim_node on /truth/membrane_reference.
# Displacements in plots and metrics are TruthState.membrane_positions_body minus these positions.

# stamp: sim time 0. frame_id: "body".
std_msgs/Header header

# Membrane side length, m, and the grid's cell count per side (particle order in docs/plant.md).
float64 membrane_size_m
uint32 cells_per_side

# Reference (spinning-equilibrium, or design when the plant has none) positions from the CM,
# body axes, m, flattened (x0, y0, z0, x1, ...).
uint32 particle_count
float64[] reference_positions_body

# Indices of the four membrane corners and of the outer-edge particles.
uint32[] corner_indices
uint32[] edge_indices
