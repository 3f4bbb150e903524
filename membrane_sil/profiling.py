"""Optional per-process profile of a node: with MEMBRANE_SIL_PROFILE_DIR=DIR in the environment,
`python -m <node>` runs its main() under cProfile and writes DIR/<node>.prof (pstats format), e.g.
`MEMBRANE_SIL_PROFILE_DIR=/tmp/prof sil bench graph --duration 200`, then
`python -m pstats /tmp/prof/sim_node.prof`. Without the variable main() runs untouched.
MEMBRANE_SIL_PROFILE_CLOCK=cpu times with the process's CPU clock instead of the wall clock: on two
shared cores a wall-clock profile counts the time a node is preempted by the others (a publish that
wakes a reader on the same core) and its idle waits as its own."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

PROFILE_DIR_ENV = "MEMBRANE_SIL_PROFILE_DIR"
PROFILE_CLOCK_ENV = "MEMBRANE_SIL_PROFILE_CLOCK"


def run_main(name: str, main: Callable[[], int]) -> int:
    out_dir = os.environ.get(PROFILE_DIR_ENV)
    if not out_dir:
        return main()
    import cProfile
    import time

    clock = os.environ.get(PROFILE_CLOCK_ENV, "wall")
    if clock not in ("wall", "cpu"):
        raise SystemExit(f"{PROFILE_CLOCK_ENV}={clock!r}: give 'wall' or 'cpu'")
    profiler = cProfile.Profile(time.process_time) if clock == "cpu" else cProfile.Profile()
    try:
        return profiler.runcall(main)
    finally:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
        profiler.dump_stats(str(Path(out_dir) / f"{name}.prof"))
