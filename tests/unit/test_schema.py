"""The typed schemas: every parameter file fits its schema exactly, errors name the key."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from membrane_sil import params as P
from membrane_sil.schema import SchemaError, describe, validate_section
from sil.scenario import DEFAULTS_FILE, NODE_PARAM_FILES, plant_param_file
from sil.scenario_schema import NODE_SCHEMAS, ScenarioTop
from sim_node.schema import PLANT_SCHEMAS

ROOT = Path(__file__).resolve().parents[2]


def files() -> list[tuple[str, Any, Any]]:
    out = [("", ScenarioTop, P.load_yaml(DEFAULTS_FILE))]
    out += [("plant", s, P.load_yaml(plant_param_file(m))) for m, s in PLANT_SCHEMAS.items()]
    out += [(sec, NODE_SCHEMAS[sec], P.load_ros_params(f, n)) for sec, (f, n) in NODE_PARAM_FILES.items()]
    return out


def leaves(tree: Any, prefix: str = "") -> set[str]:
    if isinstance(tree, dict) and tree:
        return set().union(*(leaves(v, f"{prefix}.{k}" if prefix else str(k)) for k, v in tree.items()))
    return {prefix}


@pytest.mark.parametrize(("where", "schema", "defaults"), files(), ids=lambda x: getattr(x, "__name__", None))
def test_every_parameter_file_fits_its_schema_key_for_key(where: str, schema: Any, defaults: Any) -> None:
    validate_section(schema, defaults, where)
    described = {k for k, *_ in describe(schema) if "[]" not in k}
    assert described == leaves(defaults)


def test_a_parameter_file_missing_a_key_is_refused() -> None:
    _, schema, defaults = files()[-2]  # acs
    del defaults["fdir"]["max_rate_radps"]
    with pytest.raises(SchemaError, match=r"missing key 'acs\.fdir\.max_rate_radps'"):
        validate_section(schema, defaults, "acs")


def test_every_key_has_a_description() -> None:
    for where, schema, _ in files():
        for key, _kind, _unit, desc in describe(schema):
            assert desc.strip(), f"{where}.{key} has no description"


def test_sil_check_refuses_a_nested_nan_before_anything_starts() -> None:
    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "sil.cli",
            "check",
            str(ROOT / "scenarios" / "maneuver_10deg.yaml"),
            "--set",
            "ground.timeline=[{t: 1, mode: MANEUVER, target: {frame: orbit, direction: [0, .nan, 1]}}]",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert p.returncode == 2
    assert "ground.timeline[0].target.direction[1]" in p.stderr
