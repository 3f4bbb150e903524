"""Parameter files: ROS-style YAML (`node: {ros__parameters: {...}}`) and nested-dict helpers.

Nodes get their parameters as ROS-style YAML through `--ros-args --params-file`; ROS
flattens nested keys with dots, and `unflatten` turns them back into the nested dict the
ROS-free cores take.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser: ~10x faster, same values


class Loader(_SafeLoader):  # type: ignore[misc, valid-type]
    """SafeLoader that also reads 1e-3 and 5E+2 as floats (YAML 1.2, as ROS 2 does)."""


Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def is_number(x: Any) -> bool:
    """An int or float from a parsed file, not a bool (YAML's true is an int to isinstance)."""
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def parse_yaml(text: str) -> Any:
    return yaml.load(text, Loader=Loader)


def load_yaml(path: str | Path) -> Any:
    with open(path) as f:
        return parse_yaml(f.read())


def load_ros_params(path: str | Path, node_name: str) -> dict[str, Any]:
    """The `ros__parameters` block of `node_name` in a ROS-style parameter file."""
    data = load_yaml(path) or {}
    try:
        return copy.deepcopy(data[node_name]["ros__parameters"])
    except (KeyError, TypeError) as e:
        raise ValueError(f"{path}: no '{node_name}: ros__parameters:' block") from e


def write_ros_params(path: str | Path, node_name: str, params: Mapping[str, Any]) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        yaml.safe_dump({node_name: {"ros__parameters": _ros_safe(params)}}, f, sort_keys=False)


def _ros_safe(value: Any) -> Any:
    """ROS parameters cannot hold lists of dicts or empty lists; encode those as YAML strings."""
    if isinstance(value, Mapping):
        return {k: _ros_safe(v) for k, v in value.items()}
    if isinstance(value, list) and (not value or any(isinstance(v, (Mapping, list)) for v in value)):
        return "yaml:" + yaml.safe_dump(value, default_flow_style=True).strip()
    if value is None:  # ROS parameters have no null
        return "yaml:null"
    return value


def decode_ros_value(value: Any) -> Any:
    if isinstance(value, str) and value.startswith("yaml:"):
        return parse_yaml(value[5:])
    return value


def decode_tree(tree: Any) -> Any:
    """Decode the `yaml:` strings of a nested ROS parameter block read back from a file."""
    if isinstance(tree, Mapping):
        return {k: decode_tree(v) for k, v in tree.items()}
    return decode_ros_value(tree)


def unflatten(flat: Mapping[str, Any]) -> dict[str, Any]:
    """{'a.b': 1, 'a.c': 2} -> {'a': {'b': 1, 'c': 2}}, decoding `yaml:` strings."""
    out: dict[str, Any] = {}
    for key, value in flat.items():
        parts = key.split(".")
        d = out
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = decode_ros_value(value)
    return out


def get_path(tree: Mapping[str, Any], dotted: str) -> Any:
    d: Any = tree
    for p in dotted.split("."):
        d = d[p]
    return d
