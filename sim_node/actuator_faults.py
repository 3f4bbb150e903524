"""Actuator faults injected in the plant side (what really happens to a coil, whatever the
flight software commands), from the scenario's `actuator_faults` timeline.

Entry: {t: s, actuator: mtq, axis: x | y | z, kind: stuck | off, value_am2: A m^2, duration_s: s}
- stuck: the axis keeps producing `value_am2` (default: what it produced when the fault began);
- off: the axis produces nothing.
Without `duration_s` the fault lasts to the end of the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
AXES = {"x": 0, "y": 1, "z": 2}
KEYS = {"t", "actuator", "axis", "kind", "value_am2", "duration_s"}


class ActuatorFaultError(ValueError):
    pass


@dataclass
class ActuatorFault:
    start_s: float
    end_s: float
    axis: int
    kind: str
    value_am2: float | None


def parse_actuator_faults(entries: Any) -> list[ActuatorFault]:
    if not isinstance(entries, list):
        raise ActuatorFaultError(f"actuator_faults: expected a list, got {entries!r}")
    out = []
    for i, e in enumerate(entries):
        where = f"actuator_faults[{i}]"
        if not isinstance(e, dict):
            raise ActuatorFaultError(f"{where}: expected a mapping, got {e!r}")
        unknown = set(e) - KEYS
        if unknown:
            raise ActuatorFaultError(
                f"{where}: unknown key '{sorted(unknown)[0]}' (known: {', '.join(sorted(KEYS))})"
            )
        if e.get("actuator", "mtq") != "mtq":
            raise ActuatorFaultError(f"{where}.actuator: only 'mtq' faults exist, got {e.get('actuator')!r}")
        if e.get("axis") not in AXES:
            raise ActuatorFaultError(f"{where}.axis: expected x, y or z, got {e.get('axis')!r}")
        kind = e.get("kind")
        if kind not in ("stuck", "off"):
            raise ActuatorFaultError(f"{where}.kind: expected stuck or off, got {kind!r}")
        t = e.get("t")
        if not isinstance(t, (int, float)) or isinstance(t, bool) or t < 0:
            raise ActuatorFaultError(f"{where}.t: expected a time >= 0 s, got {t!r}")
        duration = e.get("duration_s")
        if duration is not None and (not isinstance(duration, (int, float)) or duration <= 0):
            raise ActuatorFaultError(f"{where}.duration_s: expected a duration > 0 s, got {duration!r}")
        value = e.get("value_am2")
        if value is not None and not isinstance(value, (int, float)):
            raise ActuatorFaultError(f"{where}.value_am2: expected a number, got {value!r}")
        end = float("inf") if duration is None else float(t) + float(duration)
        out.append(
            ActuatorFault(float(t), end, AXES[e["axis"]], str(kind), None if value is None else float(value))
        )
    return out


class ActuatorFaults:
    def __init__(self, faults: list[ActuatorFault]) -> None:
        self.faults = faults
        self.last_output = np.zeros(3)

    def apply(self, time_s: float, commanded: FloatArray) -> FloatArray:
        """The dipole the MTQ really produces over the step starting at `time_s`."""
        out = np.array(commanded, dtype=float)
        for f in self.faults:
            if f.start_s <= time_s + 1e-9 < f.end_s:
                if f.kind == "off":
                    out[f.axis] = 0.0
                else:
                    if f.value_am2 is None:
                        f.value_am2 = float(self.last_output[f.axis])
                    out[f.axis] = f.value_am2
        self.last_output = out
        return out
