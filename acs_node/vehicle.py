"""The flight configuration: the flight software's own knowledge of the vehicle
(`acs_node/params/vehicle.yaml`, or the run's out_dir/params/vehicle.yaml; docs/flight_configuration.md).

Mass properties, the membrane and wire model the controllers linearise, the loop layout and areas,
the coupling of our own MTQ and loops into the magnetometer, and the believed star-tracker mounting.
The membrane, wire and hub blocks have the plant file's form (`membrane_sil/membrane_design.py`: the
keys the model needs, acs_node's own values). Loaded strictly (`load_vehicle`): unknown keys, missing
keys, wrong types and non-finite values are a `SchemaError` naming the key. acs_node reads nothing of
the plant's or the sensors' parameter files.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from acs_node.control.config import DEFAULT_VEHICLE_YAML, load_yaml, model_params
from membrane_sil.membrane_design import HubDesign, MembraneDesign, WireDesign
from membrane_sil.schema import SchemaError, Section, SmallAngles3, Vector3, key, validate_section

__all__ = ["DEFAULT_VEHICLE_YAML", "Vehicle", "load_vehicle", "magnetometer_compensation", "model_params"]

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class Wire(WireDesign):
    loop_areas_m2: list[Positive] = key("magnetic area of each loop", "m^2", min_length=1)


class OperatingPoint(Section):
    spin_rate_radps: float = key("nominal spin rate the model is linearised about", "rad/s", gt=0)


class MagnetometerCoupling(Section):
    magnetometer_position_body_m: Vector3 = key("magnetometer position, body", "m")
    mtq_position_body_m: Vector3 = key("MTQ dipole position, body", "m")
    mtq_field_scale: float = key("gain on the MTQ point-dipole field at the magnetometer", "", gt=0)
    loop_coefficients_t_per_a: list[Vector3] = key("field per ampere of each loop at the magnetometer", "T/A")


class StarTracker(Section):
    alignment_rad: SmallAngles3 = key("believed residual mounting rotation, body", "rad")
    alignment_sigma_rad: Annotated[list[NonNegative], Field(min_length=3, max_length=3)] = key(
        "stated 1-sigma of the alignment calibration per body axis (the estimator's consider covariance)",
        "rad",
    )


class Vehicle(Section):
    membrane: MembraneDesign
    wire: Wire
    hub: HubDesign
    initial: OperatingPoint
    magnetometer_coupling: MagnetometerCoupling
    star_tracker: StarTracker


def load_vehicle(path: str | Path = DEFAULT_VEHICLE_YAML) -> dict[str, Any]:
    """The flight configuration at `path`, validated (SchemaError naming the key, e.g.
    `bad value for 'vehicle.hub.mass_kg'`). Returns the file's own mapping (values as written)."""
    data = load_yaml(path)
    try:
        validate_section(Vehicle, data, "vehicle")
    except SchemaError as e:
        raise SchemaError(f"{path}: {e}") from None
    n = len(data["wire"]["loops_m"])
    for name, rows in (
        ("wire.loop_areas_m2", data["wire"]["loop_areas_m2"]),
        (
            "magnetometer_coupling.loop_coefficients_t_per_a",
            data["magnetometer_coupling"]["loop_coefficients_t_per_a"],
        ),
    ):
        if len(rows) != n:
            raise SchemaError(f"{path}: bad value for 'vehicle.{name}': {len(rows)} entries for {n} loops")
    return data


def magnetometer_compensation(vehicle: dict[str, Any], enabled: bool) -> dict[str, Any]:
    """What `mag_calibration.own_field` takes: the vehicle's coupling and acs.yaml's switch."""
    return {"enabled": bool(enabled)} | dict(vehicle["magnetometer_coupling"])
