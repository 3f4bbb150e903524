"""Actuator faults injected in the plant side (what really happens to a coil or a membrane loop,
whatever the flight software commands), from the scenario's `actuator_faults` timeline.

Entry: {t: s, actuator: mtq, axis: x | y | z, kind: stuck | off, value_am2: A m^2, duration_s: s}
   or  {t: s, actuator: loop, loop: index, kind: stuck | off, value_a: A, duration_s: s}
- stuck: the axis (loop) keeps producing `value_am2` (`value_a`) (default: what it produced when the
  fault began);
- off: the axis produces nothing; for a loop, an open circuit (zero current).
Without `duration_s` the fault lasts to the end of the run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from membrane_sil.params import is_number

FloatArray = NDArray[np.float64]
AXES = {"x": 0, "y": 1, "z": 2}
KEYS = {
    "mtq": {"t", "actuator", "axis", "kind", "value_am2", "duration_s"},
    "loop": {"t", "actuator", "loop", "kind", "value_a", "duration_s"},
}


class ActuatorFaultError(ValueError):
    pass


@dataclass
class ActuatorFault:
    start_s: float
    end_s: float
    index: int  # MTQ axis (0, 1, 2), or loop index
    kind: str
    value: float | None  # the stuck value: A m^2 (MTQ) or A (loop); None: the value when it began
    actuator: str = "mtq"


def parse_actuator_faults(entries: Any, loop_count: int | None = None) -> list[ActuatorFault]:
    """Validate the timeline; `loop_count`: the plant's loops (None: the index is only checked >= 0)."""
    if not isinstance(entries, list):
        raise ActuatorFaultError(f"actuator_faults: expected a list, got {entries!r}")
    out = []
    for i, e in enumerate(entries):
        where = f"actuator_faults[{i}]"
        if not isinstance(e, dict):
            raise ActuatorFaultError(f"{where}: expected a mapping, got {e!r}")
        actuator = e.get("actuator", "mtq")
        if actuator not in KEYS:
            raise ActuatorFaultError(f"{where}.actuator: expected mtq or loop, got {actuator!r}")
        unknown = set(e) - KEYS[actuator]
        if unknown:
            raise ActuatorFaultError(
                f"{where}: unknown key '{sorted(unknown)[0]}' for a {actuator} fault "
                f"(known: {', '.join(sorted(KEYS[actuator]))})"
            )
        index: Any
        value: Any
        if actuator == "mtq":
            if e.get("axis") not in AXES:
                raise ActuatorFaultError(f"{where}.axis: expected x, y or z, got {e.get('axis')!r}")
            index, value = AXES[e["axis"]], e.get("value_am2")
        else:
            index, value = e.get("loop"), e.get("value_a")
            bad = not isinstance(index, int) or isinstance(index, bool) or index < 0
            if bad or (loop_count is not None and index >= loop_count):
                n = "" if loop_count is None else f" 0..{loop_count - 1}"
                raise ActuatorFaultError(f"{where}.loop: expected a loop index{n}, got {index!r}")
        kind = e.get("kind")
        if kind not in ("stuck", "off"):
            raise ActuatorFaultError(f"{where}.kind: expected stuck or off, got {kind!r}")
        t: Any = e.get("t")
        if not is_number(t) or t < 0:
            raise ActuatorFaultError(f"{where}.t: expected a time >= 0 s, got {t!r}")
        duration: Any = e.get("duration_s")
        if duration is not None and (not is_number(duration) or duration <= 0):
            raise ActuatorFaultError(f"{where}.duration_s: expected a duration > 0 s, got {duration!r}")
        if value is not None and not is_number(value):
            raise ActuatorFaultError(f"{where}: expected a number for the stuck value, got {value!r}")
        end = float("inf") if duration is None else float(t) + float(duration)
        out.append(
            ActuatorFault(
                float(t), end, int(index), str(kind), None if value is None else float(value), actuator
            )
        )
    return out


class ActuatorFaults:
    def __init__(self, faults: list[ActuatorFault]) -> None:
        self.faults = faults
        self.last_output: dict[str, FloatArray | None] = {"mtq": np.zeros(3), "loop": None}

    def _apply(self, actuator: str, time_s: float, commanded: FloatArray) -> FloatArray:
        out = np.array(commanded, dtype=float)
        last = self.last_output[actuator]
        for f in self.faults:
            if f.actuator == actuator and f.start_s <= time_s + 1e-9 < f.end_s and f.index < out.size:
                if f.kind == "off":
                    out[f.index] = 0.0
                else:
                    if f.value is None:
                        f.value = 0.0 if last is None else float(last[f.index])
                    out[f.index] = f.value
        self.last_output[actuator] = out
        return out

    def apply(self, time_s: float, commanded: FloatArray) -> FloatArray:
        """The dipole the MTQ really produces over the step starting at `time_s`."""
        return self._apply("mtq", time_s, commanded)

    def apply_loops(self, time_s: float, commanded: FloatArray) -> FloatArray:
        """The currents the membrane loops really carry over the step starting at `time_s`."""
        return self._apply("loop", time_s, commanded)
