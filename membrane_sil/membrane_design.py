"""The form of a membrane vehicle's design parameters, shared by the plant's parameter file (the
truth, `sim_node/schema.py`) and the flight software's configuration (its knowledge,
`acs_node/vehicle.py`): the keys both have, each side with its own values and its own extra keys.

The membrane, wire and hub blocks of `sim_node/params/membrane.yaml` and `acs_node/params/vehicle.yaml`
(docs/plant.md, docs/flight_configuration.md).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from membrane_sil.schema import Section, Vector4, key


class MembraneDesign(Section):
    side_m: float = key("side of the square membrane", "m", gt=0)
    cells_per_side: int = key(
        "grid cells per side (10: 11 x 11 nodes + 100 cell centres = 221 particles)", "", ge=2, le=40
    )
    thickness_m: float = key("membrane thickness", "m", gt=0)
    density_kg_m3: float = key("membrane density", "kg/m^3", gt=0)
    youngs_modulus_pa: float = key("membrane Young's modulus", "Pa", gt=0)
    poisson_ratio: float = key("membrane Poisson ratio", "", ge=0, lt=0.5)
    buckling_coefficient_g: float = key("g of the critical compressive displacement (3-7, erratum)", "", ge=0)


class WireDesign(Section):
    youngs_modulus_pa: float = key("wire Young's modulus (copper)", "Pa", gt=0)
    thickness_m: float = key("wire thickness", "m", gt=0)
    width_m: float = key("wire width", "m", gt=0)
    density_kg_m3: float = key("wire density", "kg/m^3", gt=0)
    total_mass_kg: float | None = key("total wire mass (null = density x length)", "kg", gt=0)
    loops_m: list[Vector4] = key(
        "loop rectangles (x_min, y_min, x_max, y_max) on grid nodes, body", "m", min_length=1
    )

    @model_validator(mode="after")
    def _rectangles(self) -> WireDesign:
        for k, (x0, y0, x1, y1) in enumerate(self.loops_m):
            if not (x1 > x0 and y1 > y0):
                raise ValueError(f"loops_m[{k}] needs x_max > x_min and y_max > y_min")
        return self


class HubDesign(Section):
    mass_kg: float = key("hub mass (attached membrane nodes are added on top)", "kg", gt=0)
    inertia_diag_kg_m2: Annotated[list[Annotated[float, Field(gt=0)]], Field(min_length=3, max_length=3)] = (
        key("hub principal inertia (attached node masses are added on top)", "kg m^2")
    )
    attach_half_width_m: float = key("membrane nodes with |x|, |y| <= this are rigidly attached", "m", gt=0)
