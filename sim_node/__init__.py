"""sim_node: the plant (orbit, field, hub + membrane) and the only clock of the graph.

ROS-free core modules live beside `node.py`, the thin rclpy adapter.
"""
