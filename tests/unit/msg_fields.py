"""Every field of an rclpy message, flattened to dotted paths (arrays as lists, messages in them as
dicts): for comparing messages."""

from __future__ import annotations

from typing import Any


def message_fields(m: Any, prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in m.get_fields_and_field_types():
        v = getattr(m, name)
        if hasattr(v, "get_fields_and_field_types"):
            out |= message_fields(v, f"{prefix}{name}.")
        else:
            out[prefix + name] = _plain(v)
    return out


def _plain(v: Any) -> Any:
    if isinstance(v, str) or not hasattr(v, "__len__"):
        return v
    return [message_fields(e) if hasattr(e, "get_fields_and_field_types") else e for e in v]
