"""acs_node: the flight software. Sees sensor topics and ground commands only: it never
imports plant code (sim_node) and never subscribes to /truth/*."""
