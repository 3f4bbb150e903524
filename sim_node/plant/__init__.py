"""ROS-free nonlinear plant of the thesis: 221-particle membrane + rigid hub + orbit + dipole field.

`MembranePlant` (membrane_plant.py) implements `sim_node.plant_interface.Plant`. Parameters live in
`sim_node/params/membrane.yaml`; see docs/plant.md. Exports are lazy so that importing
`sim_node.plant.parameters` does not pull in numba.
"""

from __future__ import annotations

from typing import Any

__all__ = ["MembranePlant", "ParameterError", "PlantParameters", "load_parameters"]


def __getattr__(name: str) -> Any:
    if name == "MembranePlant":
        from sim_node.plant.membrane_plant import MembranePlant

        return MembranePlant
    if name in ("PlantParameters", "ParameterError", "load_parameters"):
        from sim_node.plant import parameters

        return getattr(parameters, name)
    raise AttributeError(f"module 'sim_node.plant' has no attribute {name!r}")
