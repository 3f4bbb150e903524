"""The flight software's knowledge errors (scenario section `knowledge`, docs/flight_configuration.md).

The plant keeps the truth (`plant.*`, `sensors.*`); the flight software gets its own configuration,
acs_node/params/vehicle.yaml, with the scenario's errors applied (`effective_vehicle`): a fraction ε
multiplies a value by (1 + ε), the star-tracker error δ adds to the believed mounting rotation. With
every error zero the effective configuration is vehicle.yaml's values exactly. The runner writes it to
out_dir/params/vehicle.yaml (`vehicle_yaml`) and hands acs_node its path.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import yaml

from acs_node.vehicle import DEFAULT_VEHICLE_YAML, Vehicle, load_vehicle
from membrane_sil.schema import validate_section


def _scaled(value: float, fraction: float) -> float:
    return float(value) * (1.0 + float(fraction))


def effective_vehicle(
    knowledge: Mapping[str, Any], vehicle: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The flight configuration the flight software gets: `vehicle` (default: acs_node's own
    vehicle.yaml) with the `knowledge` errors applied."""
    v = copy.deepcopy(dict(vehicle) if vehicle is not None else load_vehicle(DEFAULT_VEHICLE_YAML))
    k = knowledge
    hub, mem, wire = v["hub"], v["membrane"], v["wire"]
    hub["mass_kg"] = _scaled(hub["mass_kg"], k["hub_mass_fraction"])
    hub["inertia_diag_kg_m2"] = [
        _scaled(i, e) for i, e in zip(hub["inertia_diag_kg_m2"], k["hub_inertia_fraction"], strict=True)
    ]
    mem["youngs_modulus_pa"] = _scaled(mem["youngs_modulus_pa"], k["membrane_youngs_modulus_fraction"])
    mem["density_kg_m3"] = _scaled(mem["density_kg_m3"], k["membrane_areal_density_fraction"])
    wire["loop_areas_m2"] = [_scaled(a, k["loop_area_fraction"]) for a in wire["loop_areas_m2"]]
    mag = v["magnetometer_coupling"]
    mag["mtq_field_scale"] = _scaled(mag["mtq_field_scale"], k["magnetometer_mtq_coupling_fraction"])
    mag["loop_coefficients_t_per_a"] = [
        [_scaled(c, k["magnetometer_loop_coefficient_fraction"]) for c in row]
        for row in mag["loop_coefficients_t_per_a"]
    ]
    st = v["star_tracker"]
    st["alignment_rad"] = [
        float(a) + float(d) for a, d in zip(st["alignment_rad"], k["star_tracker_alignment_rad"], strict=True)
    ]
    return v


def vehicle_yaml(knowledge: Mapping[str, Any]) -> str:
    """The run's flight configuration file (out_dir/params/vehicle.yaml), as text."""
    header = (
        "# The run's flight configuration: acs_node/params/vehicle.yaml with the scenario's knowledge.*\n"
        "# errors applied (sil/knowledge.py, docs/flight_configuration.md). Written by sil run.\n"
    )
    return header + yaml.safe_dump(effective_vehicle(knowledge), sort_keys=False)


def check_knowledge(knowledge: Mapping[str, Any]) -> None:
    """The effective flight configuration passes acs_node's own schema (SchemaError naming the key)."""
    validate_section(Vehicle, effective_vehicle(knowledge), "vehicle (with knowledge.* applied)")
