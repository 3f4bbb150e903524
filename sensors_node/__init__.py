"""sensors_node: sensor models fed by /truth/state only (ROS-free cores + rclpy adapter)."""
