"""The scenario's schema: its own top-level keys, sim_node's run sections, and one schema per node
section (`plant` by `plant_model`, `sensors`, `acs`, `ground`). Values of the defaults:
`scenarios/defaults.yaml` and each node's parameter file."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from acs_node.schema import AcsParams
from ground_node.schema import GroundParams
from membrane_sil.schema import Section, SmallAngles3, key
from sensors_node.schema import SensorsParams
from sim_node.schema import PLANT_SCHEMAS, RunParams


class Metrics(Section):
    convergence_threshold_deg: float = key(
        "convergence_time_s: first time the pointing error stays below this", "deg", gt=0
    )


class Record(Section):
    truth_decimation: int = key("record every n-th /truth/state (1 = all)", "", ge=1)


Fraction = Annotated[float, Field(gt=-1, le=1)]


class Knowledge(Section):
    """The flight software's knowledge errors: its vehicle.yaml values with these applied, the plant
    keeps the truth (docs/flight_configuration.md). A fraction e makes a value x known as x (1 + e)."""

    hub_mass_fraction: float = key("error of the known hub mass, x (1 + e)", "", gt=-1, le=1)
    hub_inertia_fraction: Annotated[list[Fraction], Field(min_length=3, max_length=3)] = key(
        "per-axis error of the known hub principal inertia, I_k (1 + e_k); each > -1, <= 1", ""
    )
    membrane_youngs_modulus_fraction: float = key(
        "error of the known membrane Young's modulus, E (1 + e)", "", gt=-1, le=1
    )
    membrane_areal_density_fraction: float = key(
        "error of the known membrane areal density (applied to its density), rho (1 + e)", "", gt=-1, le=1
    )
    loop_area_fraction: float = key("error of the known area of every loop, A (1 + e)", "", gt=-1, le=1)
    magnetometer_loop_coefficient_fraction: float = key(
        "error of the compensation's loop coefficients at the magnetometer, c (1 + e)", "", gt=-1, le=1
    )
    magnetometer_mtq_coupling_fraction: float = key(
        "error of the compensation's MTQ dipole field at the magnetometer, (1 + e)", "", gt=-1, le=1
    )
    star_tracker_alignment_rad: SmallAngles3 = key(
        "error of the believed star-tracker mounting: added to vehicle.yaml's alignment_rad", "rad"
    )


class Criteria(Section):
    checks: list[str] = key("per-run checks 'metric <op> value' on summary.json (sil/criteria.py)", "")
    success_probability: float = key(
        "the campaign passes when its Clopper-Pearson lower bound is >= this", "", gt=0, lt=1
    )
    confidence: float = key("two-sided level of the Clopper-Pearson interval", "", gt=0, lt=1)


class ProcessFault(Section):
    """One entry of `process_faults` (sil/process_faults.py): a node killed or stalled by `sil run`."""

    t: float = key("sim time it is injected", "s", ge=0)
    node: Literal["sim_node", "sensors_node", "acs_node", "ground_node"] = key("the node's process", "")
    kind: Literal["kill", "stall"] = key("SIGKILL, or SIGSTOP for duration_s then SIGCONT", "")
    duration_s: float | None = Field(None, gt=0, description="stall length, wall-clock s")


class ScenarioTop(RunParams):
    """Top level of a scenario file (`scenarios/defaults.yaml`), without the node sections."""

    name: str = key("scenario name (summary, report)", "")
    description: str = key("one line for the report", "")
    duration_s: float = key("simulated time", "s", gt=0)
    seed: int = key("the run's seed; each sensor derives its own generator from it", "", ge=0, lt=2**63)
    plant_model: Literal["membrane", "standin"] = key(
        "membrane: the thesis 221-particle plant; standin: rigid", ""
    )
    metrics: Metrics
    record: Record
    knowledge: Knowledge
    dispersions: dict[str, dict[str, Any]] = key(
        "sil campaign: scenario key -> {dist: normal|truncnormal|uniform|choice, ...} (sil/dispersions.py)",
        "",
    )
    criteria: Criteria
    process_faults: list[ProcessFault] = key("node processes killed or stalled mid-run", "")


NODE_SCHEMAS: dict[str, type[Section]] = {"sensors": SensorsParams, "acs": AcsParams, "ground": GroundParams}
SECTIONS: list[tuple[str, type[Section]]] = [
    ("", ScenarioTop),
    *((f"plant ({model})", schema) for model, schema in PLANT_SCHEMAS.items()),
    *NODE_SCHEMAS.items(),
]
