"""Typed parameter schemas: the building blocks every node's schema (`<node>/schema.py`) uses.

A schema is a pydantic model per parameter section: every key has a type, a unit, a range or a
length where one applies, and a one-line description; unknown keys, wrong types, text or NaN inside
nested lists, and out-of-range values are refused (`extra="forbid"`, strict types, finite floats).
Default *values* live in the node's one parameter file (`<node>/params/*.yaml`); the schema has no
defaults of its own, so a parameter file that misses a key is refused too.

`validate_section` turns pydantic's errors into one message naming the full dotted key, e.g.
`bad value for 'sensors.gyro.rate_hz': -3 (must be > 0, Hz)`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import UnionType
from typing import Annotated, Any, Literal, TypeVar, Union, get_args, get_origin

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError

__all__ = [
    "PpmVector3",
    "SchemaError",
    "Section",
    "SmallAngles3",
    "UnitVector3",
    "Vector2",
    "Vector3",
    "Vector4",
    "describe",
    "key",
    "validate_section",
]


class SchemaError(ValueError):
    """A parameter value or key is invalid; the message names the full dotted key."""


class Section(BaseModel):
    """One parameter section: strict types, no unknown keys, finite floats."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


def key(description: str, unit: str = "", **constraints: Any) -> Any:
    """A required key with its one-line description and unit (`""` = dimensionless or text)."""
    return Field(description=description, json_schema_extra={"unit": unit}, **constraints)


def _unit_norm(v: list[float]) -> list[float]:
    n = math.sqrt(sum(x * x for x in v))
    if abs(n - 1.0) > 1e-6:
        raise ValueError(f"must be a unit vector (norm {n:.6g})")
    return v


Vector2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Vector3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Vector4 = Annotated[list[float], Field(min_length=4, max_length=4)]
UnitVector3 = Annotated[Vector3, AfterValidator(_unit_norm)]
SmallAngles3 = Annotated[list[Annotated[float, Field(ge=-0.2, le=0.2)]], Field(min_length=3, max_length=3)]
PpmVector3 = Annotated[list[Annotated[float, Field(ge=-1e5, le=1e5)]], Field(min_length=3, max_length=3)]

M = TypeVar("M", bound=Section)

_EXPECTED = {
    "float_type": "a number",
    "int_type": "an integer",
    "bool_type": "a boolean",
    "string_type": "a string",
    "list_type": "a list",
}


def _constraint_text(err: Mapping[str, Any]) -> str:
    ctx = err.get("ctx") or {}
    t = err["type"]
    if t == "greater_than":
        return f"must be > {ctx['gt']}"
    if t == "greater_than_equal":
        return f"must be >= {ctx['ge']}"
    if t == "less_than":
        return f"must be < {ctx['lt']}"
    if t == "less_than_equal":
        return f"must be <= {ctx['le']}"
    if t in ("too_short", "too_long"):
        bound = "at least" if t == "too_short" else "at most"
        n = ctx.get("min_length") if t == "too_short" else ctx.get("max_length")
        return f"wrong length: {bound} {n} items, got {ctx.get('actual_length')}"
    if t == "literal_error":
        return f"must be one of {ctx.get('expected')}"
    if t == "finite_number":
        return "must be a finite number"
    if t in ("float_type", "int_type", "bool_type", "string_type", "list_type"):
        return "expected " + _EXPECTED[t]
    if t in ("model_type", "dict_type"):
        return "expected a mapping"
    return str(err["msg"]).removeprefix("Value error, ")


def _field_unit(model: type[BaseModel], loc: tuple[Any, ...]) -> str:
    """The unit of the key at `loc` (empty when it is not a plain field path)."""
    m: Any = model
    unit = ""
    for part in loc:
        if not (isinstance(part, str) and isinstance(m, type) and issubclass(m, BaseModel)):
            break
        f = m.model_fields.get(part)
        if f is None:
            return ""
        extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
        unit = str(extra.get("unit", ""))
        m = f.annotation
    return unit


def _path(where: str, loc: tuple[Any, ...]) -> str:
    out = where
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif isinstance(part, str) and not part.startswith(("function-", "constrained-")):
            out = f"{out}.{part}" if out else part
    return out


def validate_section(model: type[M], data: Any, where: str) -> M:
    """`data` as a `model`; SchemaError naming the first bad key (`where` is the dotted prefix)."""
    try:
        return model.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        loc = tuple(err["loc"])
        path = _path(where, loc)
        if err["type"] == "extra_forbidden":
            parent: type[BaseModel] = model
            for part in loc[:-1]:
                f = parent.model_fields.get(part) if isinstance(part, str) else None
                ann = f.annotation if f is not None else None
                if isinstance(ann, type) and issubclass(ann, BaseModel):
                    parent = ann
            known = ", ".join(sorted(parent.model_fields)) or "none"
            raise SchemaError(f"unknown key '{path}' (known keys here: {known})") from None
        if err["type"] == "missing":
            raise SchemaError(f"missing key '{path}'") from None
        unit = _field_unit(model, loc)
        text = _constraint_text(err)
        raise SchemaError(
            f"bad value for '{path}': {err['input']!r} ({text}{', ' + unit if unit else ''})"
        ) from None


def describe(model: type[BaseModel], prefix: str = "") -> list[tuple[str, str, str, str]]:
    """(dotted key, type, unit, description) of every leaf key of a schema, in declaration order;
    the keys of list entries (timelines, fault lists) follow their list as `key[].field`."""
    rows: list[tuple[str, str, str, str]] = []
    for name, f in model.model_fields.items():
        path = f"{prefix}.{name}" if prefix else name
        ann = f.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            rows += describe(ann, path)
            continue
        extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
        bounds = [
            f"{op} {getattr(m, attr)}"
            for m in f.metadata
            for attr, op in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<="))
            if getattr(m, attr, None) is not None
        ]
        kind = _type_text(ann, f.metadata)
        desc = (f.description or "") + "".join(f"; {b}" for b in bounds)
        if not f.is_required():
            desc += f"; default {f.default!r}"
        rows.append((path, kind, str(extra.get("unit", "")), desc))
        entry = _list_entry_model(ann)
        if entry is not None:
            rows += describe(entry, f"{path}[]")
        optional = [a for a in get_args(ann) if _is_model(a)] if get_origin(ann) in (Union, UnionType) else []
        for sub in optional:  # an optional mapping (a timeline entry's target)
            rows += describe(sub, path)
    return rows


def _is_model(ann: Any) -> bool:
    return isinstance(ann, type) and issubclass(ann, BaseModel)


def _list_entry_model(ann: Any) -> Any:
    args = get_args(ann) if get_origin(ann) is list else ()
    return args[0] if args and _is_model(args[0]) else None


def _length(metadata: Any) -> int | None:
    lo = [m.min_length for m in metadata if hasattr(m, "min_length")]
    hi = [m.max_length for m in metadata if hasattr(m, "max_length")]
    return lo[0] if lo and hi and lo[0] == hi[0] else None


def _type_text(ann: Any, metadata: Any = ()) -> str:
    """A reader's type: float, float[3], list of float[4], one of a, b, entry, ... or null."""
    origin, args = get_origin(ann), get_args(ann)
    n = _length(metadata)
    if origin is Annotated:
        inner = [
            x for a in args[1:] for x in (getattr(a, "metadata", None) or [a])
        ]  # Field(...) -> its constraints
        return _type_text(args[0], list(metadata) + inner)
    if origin is Literal:
        return "one of " + ", ".join(map(str, args))
    if origin is list:
        item = _type_text(args[0]) if args else "any"
        if n is not None:
            return f"{item}[{n}]"
        return "list of entries" if _is_model(args[0]) else f"list of {item}"
    if origin in (Union, UnionType):
        return " or ".join("null" if a is type(None) else _type_text(a) for a in args)
    if _is_model(ann):
        return "mapping"
    return getattr(ann, "__name__", str(ann))
