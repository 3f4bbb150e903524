"""Build the plant named by the scenario's `plant_model`."""

from __future__ import annotations

from typing import Any

from sim_node.plant_interface import Plant


def make_plant(
    model: str,
    params: dict[str, Any],
    orbit: dict[str, Any],
    initial: dict[str, Any],
    environment: dict[str, Any] | None = None,
    duration_s: float | None = None,
) -> Plant:
    """`environment`: the scenario's section (truth field and orbit models, docs/environment.md)."""
    if model == "standin":
        from sim_node import standin_plant

        return standin_plant.create(params, orbit, initial, environment)
    if model == "membrane":
        from sim_node.plant import membrane_plant  # issue 7: the thesis's 221-particle model

        return membrane_plant.create(params, orbit, initial, environment, duration_s)
    raise ValueError(f"unknown plant_model '{model}' (standin, membrane)")
