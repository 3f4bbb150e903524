"""Optional per-process profile of a node: with MEMBRANE_SIL_PROFILE_DIR=DIR in the environment,
`python -m <node>` runs its main() under cProfile and writes DIR/<node>.prof (pstats format), e.g.
`MEMBRANE_SIL_PROFILE_DIR=/tmp/prof sil bench graph --duration 200`, then
`python -m pstats /tmp/prof/sim_node.prof`. Without the variable main() runs untouched."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

PROFILE_DIR_ENV = "MEMBRANE_SIL_PROFILE_DIR"


def run_main(name: str, main: Callable[[], int]) -> int:
    out_dir = os.environ.get(PROFILE_DIR_ENV)
    if not out_dir:
        return main()
    import cProfile

    profiler = cProfile.Profile()
    try:
        return profiler.runcall(main)
    finally:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
        profiler.dump_stats(str(Path(out_dir) / f"{name}.prof"))
