"""Reading the plant parameter file and the control parameter fragment (plain YAML, no plant code)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from membrane_sil import params as P

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_MEMBRANE_YAML = REPO_ROOT / "sim_node" / "params" / "membrane.yaml"
DEFAULT_CONTROL_YAML = REPO_ROOT / "acs_node" / "params" / "acs.yaml"


def load_yaml(path: str | Path) -> dict[str, Any]:
    """A parameter file through the project's one YAML loader (membrane_sil.params)."""
    data = P.load_yaml(path)
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping at top level")
    return data


def load_control_params(path: str | Path = DEFAULT_CONTROL_YAML) -> dict[str, Any]:
    """The `control` block of acs.yaml, with the actuator limits (kept once, under `limits`) folded in."""
    data = load_yaml(path)
    try:
        ros = data["acs_node"]["ros__parameters"]
        control = dict(ros["control"])
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: missing acs_node.ros__parameters.control") from exc
    control["limits"] = dict(control.get("limits", {})) | {
        "mtq_dipole_am2": ros["limits"]["mtq_dipole_am2"],
        "loop_current_a": ros["limits"]["loop_current_a"],
    }
    return control
