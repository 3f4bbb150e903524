"""Thesis (Yamada 2021, Ch. 5) attitude-control laws for the spinning membrane, ROS-free.

Flight software: nothing here imports the plant (`sim_node`) or uses truth. The linear model is
built at start-up from the flight configuration's model blocks (`acs_node/params/vehicle.yaml`, the
flight software's own knowledge; docs/flight_configuration.md), read as YAML.
See docs/control.md.
"""
