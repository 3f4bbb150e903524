"""Reading the flight configuration's model blocks and the control parameter fragment (plain YAML)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from membrane_sil import params as P

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_VEHICLE_YAML = REPO_ROOT / "acs_node" / "params" / "vehicle.yaml"  # the flight configuration
DEFAULT_CONTROL_YAML = REPO_ROOT / "acs_node" / "params" / "acs.yaml"


def load_yaml(path: str | Path) -> dict[str, Any]:
    """A parameter file through the project's one YAML loader (membrane_sil.params)."""
    data = P.load_yaml(path)
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping at top level")
    return data


# the blocks of a flight configuration (vehicle.yaml) the linear membrane model is built from
MODEL_BLOCKS = ("membrane", "wire", "hub", "initial")


def model_params(vehicle: dict[str, Any]) -> dict[str, Any]:
    """The linear model's inputs: the `MODEL_BLOCKS` of a flight configuration (what
    `MembraneModel.from_params` takes and the start-up cache keys on)."""
    try:
        return {block: vehicle[block] for block in MODEL_BLOCKS}
    except KeyError as exc:
        raise ValueError(f"flight configuration: missing block {exc.args[0]!r}") from exc


def control_params(acs: dict[str, Any]) -> dict[str, Any]:
    """The `control` block of acs_node's parameters with the actuator limits (kept once, under the
    top-level `limits`) folded in: what `Controllers` takes."""
    control = dict(acs["control"])
    control["limits"] = dict(control.get("limits", {})) | {
        "mtq_dipole_am2": acs["limits"]["mtq_dipole_am2"],
        "loop_current_a": acs["limits"]["loop_current_a"],
    }
    return control


def load_control_params(path: str | Path = DEFAULT_CONTROL_YAML) -> dict[str, Any]:
    """`control_params` of the acs.yaml at `path`."""
    data = load_yaml(path)
    try:
        return control_params(data["acs_node"]["ros__parameters"])
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: missing acs_node.ros__parameters.control or limits") from exc
