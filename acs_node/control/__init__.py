"""Thesis (Yamada 2021, Ch. 5) attitude-control laws for the spinning membrane, ROS-free.

Flight software: nothing here imports the plant (`sim_node`) or uses truth. The linear model is
built at start-up from the plant PARAMETER FILE (`sim_node/params/membrane.yaml`), read as YAML.
See docs/control.md.
"""
