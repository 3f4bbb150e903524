"""Process faults: a node of the graph killed or stalled mid-run, from the scenario's `process_faults`.

Entry: {t: s, node: sim_node | sensors_node | acs_node | ground_node, kind: kill | stall, duration_s: s}
- kill: SIGKILL to the node's process at `t` (a crash: nothing is flushed);
- stall: SIGSTOP at `t`, SIGCONT `duration_s` wall-clock seconds later (a node that hangs: a blocked
  call, a starved CPU). Wall time, because a stalled graph's sim time does not advance.

A fault lands at an exact step, whatever the machine's speed: the first step k with t_k >= t
(`hold_step`). sim_node stops its own process before step k's state goes out (its `hold_steps`); the
injector sees it stopped, waits until the flight software's outputs of step k-1 are recorded (every
node has then finished that step), signals the node(s), and continues sim_node. `sil run` injects them
(sil/runner.py) and lists them in summary.json `process_faults_injected`.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from membrane_sil import simtime
from membrane_sil.params import is_number
from membrane_sil.topics import ACS, GROUND, SENSORS, SIM

NODES = (SIM, SENSORS, ACS, GROUND)
KEYS = {"t", "node", "kind", "duration_s"}
SETTLE_S = 5.0  # wall time allowed for step k-1's outputs to be recorded before a fault lands anyway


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


def hold_step(t_s: float, period_s: float) -> int:
    """The step a fault at `t_s` lands before: the first k with t_k >= t."""
    return -(-round(t_s * 1e9) // simtime.period_ns(period_s))  # integer ceil, in ns as sim time is


def hold_steps(faults: list[ProcessFault], period_s: float) -> list[int]:
    """sim_node's `hold_steps`: where it stops itself for the injector."""
    return sorted({hold_step(f.t_s, period_s) for f in faults})


def is_stopped(pid: int) -> bool:
    """The process is stopped by a signal (state T in /proc/PID/stat)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] == "T"


class ProcessFaultInjector:
    """Polled by the runner's monitor loop; signals the node processes when sim_node holds at a
    fault's step k. `settled(k)`: the states before k and the flight software's outputs for them
    are recorded."""

    def __init__(
        self,
        faults: list[ProcessFault],
        pids: dict[str, int],
        period_s: float,
        settled: Callable[[int], bool] = lambda _step: True,
    ) -> None:
        self.pending = sorted(faults, key=lambda f: f.t_s)
        self.pids = pids
        self.period_s = period_s
        self.settled = settled
        self.stopped: dict[str, float] = {}  # node -> wall time (monotonic) to continue it
        self.injected: list[dict[str, Any]] = []

    def poll(self) -> None:
        if self.pending and SIM not in self.stopped and is_stopped(self.pids[SIM]):
            self._inject_at_hold()
        now = time.monotonic()
        for node, until in list(self.stopped.items()):
            if now >= until:
                self.resume(node)

    def _inject_at_hold(self) -> None:
        step = hold_step(self.pending[0].t_s, self.period_s)
        deadline = time.monotonic() + SETTLE_S
        while not self.settled(step) and time.monotonic() < deadline:
            time.sleep(0.001)
        killed_sim = False
        now = time.monotonic()
        while self.pending and hold_step(self.pending[0].t_s, self.period_s) == step:
            f = self.pending.pop(0)
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pids[f.node], signal.SIGKILL if f.kind == "kill" else signal.SIGSTOP)
            if f.kind == "stall":
                self.stopped[f.node] = now + f.duration_s
            killed_sim |= f.node == SIM and f.kind == "kill"
            self.injected.append(
                {
                    "entry": f.index,
                    "node": f.node,
                    "kind": f.kind,
                    "sim_time_s": round(simtime.to_seconds(step * simtime.period_ns(self.period_s)), 9),
                    "step": step,
                }
                | ({"wall_duration_s": f.duration_s} if f.kind == "stall" else {})
            )
        if not killed_sim and SIM not in self.stopped:  # a stalled sim_node is continued when it is due
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pids[SIM], signal.SIGCONT)

    def resume(self, node: str) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(self.pids[node], signal.SIGCONT)
        self.stopped.pop(node, None)

    def resume_all(self) -> None:
        """Every node stopped by a stall, and sim_node if it holds (a run that ends or is interrupted
        there: each must be able to take its SIGINT)."""
        for node in list(self.stopped):
            self.resume(node)
        if is_stopped(self.pids[SIM]):
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pids[SIM], signal.SIGCONT)
