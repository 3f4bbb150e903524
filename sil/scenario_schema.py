"""The scenario's schema: its own top-level keys, sim_node's run sections, and one schema per node
section (`plant` by `plant_model`, `sensors`, `acs`, `ground`). Values of the defaults:
`scenarios/defaults.yaml` and each node's parameter file."""

from __future__ import annotations

from typing import Literal

from acs_node.schema import AcsParams
from ground_node.schema import GroundParams
from membrane_sil.schema import Section, key
from sensors_node.schema import SensorsParams
from sim_node.schema import PLANT_SCHEMAS, RunParams


class Metrics(Section):
    convergence_threshold_deg: float = key(
        "convergence_time_s: first time the pointing error stays below this", "deg", gt=0
    )


class Record(Section):
    truth_decimation: int = key("record every n-th /truth/state (1 = all)", "", ge=1)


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


NODE_SCHEMAS: dict[str, type[Section]] = {"sensors": SensorsParams, "acs": AcsParams, "ground": GroundParams}
SECTIONS: list[tuple[str, type[Section]]] = [
    ("", ScenarioTop),
    *((f"plant ({model})", schema) for model, schema in PLANT_SCHEMAS.items()),
    *NODE_SCHEMAS.items(),
]
