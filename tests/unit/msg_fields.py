"""Every field of an rclpy message, flattened to dotted paths (arrays as lists): for comparing messages."""

from __future__ import annotations

from typing import Any


def message_fields(m: Any, prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in m.get_fields_and_field_types():
        v = getattr(m, name)
        if hasattr(v, "get_fields_and_field_types"):
            out |= message_fields(v, f"{prefix}{name}.")
        else:
            out[prefix + name] = list(v) if hasattr(v, "__len__") and not isinstance(v, str) else v
    return out
