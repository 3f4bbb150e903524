"""Process faults: a node of the graph killed or stalled mid-run, from the scenario's `process_faults`.

Entry: {t: s, node: sim_node | sensors_node | acs_node | ground_node, kind: kill | stall, duration_s: s}
- kill: SIGKILL to the node's process when the sim time reaches `t` (a crash: nothing is flushed);
- stall: SIGSTOP at `t`, SIGCONT `duration_s` wall-clock seconds later (a node that hangs: a blocked
  call, a starved CPU). Wall time, because a stalled graph's sim time does not advance.

`sil run` injects them (sil/runner.py) and lists them in summary.json `process_faults_injected`.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time
from dataclasses import dataclass
from typing import Any

from membrane_sil.params import is_number
from membrane_sil.topics import ACS, GROUND, SENSORS, SIM

NODES = (SIM, SENSORS, ACS, GROUND)
KEYS = {"t", "node", "kind", "duration_s"}


class ProcessFaultError(ValueError):
    pass


@dataclass
class ProcessFault:
    index: int
    t_s: float
    node: str
    kind: str
    duration_s: float


def parse_process_faults(entries: Any) -> list[ProcessFault]:
    """Validate the entries (their times against the run's duration: sil/scenario.py)."""
    if not isinstance(entries, list):
        raise ProcessFaultError(f"process_faults: expected a list, got {entries!r}")
    out = []
    for i, e in enumerate(entries):
        where = f"process_faults[{i}]"
        if not isinstance(e, dict):
            raise ProcessFaultError(f"{where}: expected a mapping, got {e!r}")
        unknown = set(e) - KEYS
        if unknown:
            raise ProcessFaultError(
                f"{where}: unknown key '{sorted(unknown)[0]}' (known: {', '.join(sorted(KEYS))})"
            )
        if e.get("node") not in NODES:
            raise ProcessFaultError(
                f"{where}.node: expected one of {', '.join(NODES)}, got {e.get('node')!r}"
            )
        kind = e.get("kind")
        if kind not in ("kill", "stall"):
            raise ProcessFaultError(f"{where}.kind: expected kill or stall, got {kind!r}")
        t: Any = e.get("t")
        if not is_number(t) or t < 0:
            raise ProcessFaultError(f"{where}.t: expected a time >= 0 s, got {t!r}")
        duration: Any = e.get("duration_s")
        if kind == "stall" and (not is_number(duration) or duration <= 0):
            raise ProcessFaultError(f"{where}.duration_s: a stall needs a duration > 0 s, got {duration!r}")
        if kind == "kill" and duration is not None:
            raise ProcessFaultError(f"{where}.duration_s: a kill has no duration")
        out.append(ProcessFault(i, float(t), str(e["node"]), str(kind), float(duration or 0.0)))
    return out


class ProcessFaultInjector:
    """Polled by the runner's monitor loop with the sim time; signals the node processes."""

    def __init__(self, faults: list[ProcessFault], pids: dict[str, int]) -> None:
        self.pending = sorted(faults, key=lambda f: f.t_s)
        self.pids = pids
        self.stopped: dict[str, float] = {}  # node -> wall time (monotonic) to continue it
        self.injected: list[dict[str, Any]] = []

    def poll(self, sim_s: float) -> None:
        now = time.monotonic()
        while self.pending and self.pending[0].t_s <= sim_s:
            f = self.pending.pop(0)
            pid = self.pids[f.node]
            sig = signal.SIGKILL if f.kind == "kill" else signal.SIGSTOP
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, sig)
            if f.kind == "stall":
                self.stopped[f.node] = now + f.duration_s
            self.injected.append(
                {"entry": f.index, "node": f.node, "kind": f.kind, "sim_time_s": round(sim_s, 3)}
                | ({"wall_duration_s": f.duration_s} if f.kind == "stall" else {})
            )
        for node, until in list(self.stopped.items()):
            if now >= until:
                self.resume(node)

    def resume(self, node: str) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(self.pids[node], signal.SIGCONT)
        self.stopped.pop(node, None)

    def resume_all(self) -> None:
        for node in list(self.stopped):
            self.resume(node)
