"""ROS-free nonlinear plant of the thesis: 221-particle membrane + rigid hub + orbit + dipole field.

`MembranePlant` (membrane_plant.py) implements `sim_node.plant_interface.Plant`. Parameters live in
`sim_node/params/membrane.yaml`; see docs/plant.md. Exports are lazy so that importing
`sim_node.plant.parameters` does not pull in numba. Importing the package points numba's cache at a
directory keyed by this package's source (numba_cache.py).
"""

from __future__ import annotations

from typing import Any

from sim_node.plant import numba_cache

numba_cache.configure()  # before forces.py / integrators.py decorate: numba picks the cache dir then

__all__ = ["MembranePlant", "ParameterError", "PlantParameters", "load_parameters"]


def __getattr__(name: str) -> Any:
    if name == "MembranePlant":
        from sim_node.plant.membrane_plant import MembranePlant

        return MembranePlant
    if name in ("PlantParameters", "ParameterError", "load_parameters"):
        from sim_node.plant import parameters

        return getattr(parameters, name)
    raise AttributeError(f"module 'sim_node.plant' has no attribute {name!r}")
