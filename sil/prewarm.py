"""Fill the start-up caches for a scenario (`make setup` runs it for the default scenario).

    python -m sil.prewarm [SCENARIO ...]        # default: scenarios/maneuver_10deg.yaml

For each scenario: writes the node parameter files as `sil run` does (into a temporary directory),
then, in two processes at once, builds the plant and compiles its integrator (numba cache,
sim_node/plant/numba_cache.py) and builds the flight software (its linear model and feed-forward
split, acs_node/control/model_cache.py) exactly as sim_node and acs_node do, in the nodes'
environment (membrane_sil.ros_env.graph_environment: one BLAS thread). Nothing is downloaded and no
ROS graph is started.

A stamp in the cache directory (named by a hash of the scenarios, the parameter files and every
source file the caches are keyed on) makes a second call a no-op: it costs a hash of those files.
"""

from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_SCENARIO = REPO_ROOT / "scenarios" / "maneuver_10deg.yaml"
# what the cached values depend on (besides the numerical environment, hashed by the caches themselves)
_STAMP_INPUTS = (
    "sim_node/plant",
    "sim_node/params",
    "sim_node/plant_factory.py",
    "acs_node",
    "sensors_node/params",
    "ground_node/params",
    "membrane_sil",
    "sil/scenario.py",
    "sil/runner.py",
    "sil/prewarm.py",
    "scenarios",
)


def stamp_path(scenarios: list[Path]) -> Path:
    from membrane_sil import startup_cache as sc

    h = hashlib.sha256()
    h.update(sys.executable.encode())
    for s in scenarios:
        h.update(f"scenario\0{s.resolve()}\0".encode())
    files: list[Path] = []
    for rel in _STAMP_INPUTS:
        p = REPO_ROOT / rel
        files += (
            [p] if p.is_file() else [f for f in p.rglob("*") if f.is_file() and "__pycache__" not in f.parts]
        )
    h.update(sc.hash_files(files, REPO_ROOT).encode())
    return sc.cache_root() / "prewarm" / h.hexdigest()[:32]


def write_run_params(scenario: Path, out: Path) -> dict[str, dict[str, Any]]:
    """The parameter files of `sil run SCENARIO --out out` (out/params/), written by the runner's own code."""
    from membrane_sil.topics import GRAPH_NODES, RECORDER
    from sil.runner import write_node_parameters
    from sil.scenario import load_scenario

    return write_node_parameters(load_scenario(scenario), out, [*GRAPH_NODES, RECORDER])


def _node_config(params_dir: Path, node: str) -> dict[str, Any]:
    from membrane_sil.params import decode_tree, load_ros_params

    cfg: dict[str, Any] = decode_tree(load_ros_params(params_dir / f"{node}.yaml", node))
    return cfg


def warm_sim(params_dir: Path) -> None:
    """sim_node's construction: the plant and its integrator's compilation."""
    from membrane_sil.params import load_yaml
    from sim_node.plant_factory import make_plant

    cfg = _node_config(params_dir, "sim_node")
    plant = make_plant(cfg["plant_model"], load_yaml(cfg["plant_file"]), cfg["orbit"], cfg["initial"])
    warm_up = getattr(plant, "warm_up", None)
    if warm_up is not None:
        warm_up()


def warm_acs(params_dir: Path) -> None:
    """acs_node's construction: the flight software (its linear model, the feed-forward split)."""
    from acs_node.flight_software import FlightSoftware

    cfg = _node_config(params_dir, "acs_node")
    FlightSoftware(cfg, float(cfg["period_s"]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sil.prewarm", description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", type=Path, default=[DEFAULT_SCENARIO])
    ap.add_argument("--part", choices=("sim", "acs"), help=argparse.SUPPRESS)  # one child's work
    ap.add_argument("--params-dir", type=Path, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.part:
        (warm_sim if args.part == "sim" else warm_acs)(args.params_dir)
        return 0

    from membrane_sil import startup_cache as sc

    if not sc.enabled():
        print("prewarm: caches disabled (MEMBRANE_SIL_CACHE=off)")
        return 0
    stamp = stamp_path(args.scenarios)
    if stamp.is_file():
        print(f"prewarm: caches up to date ({sc.cache_root()})")
        return 0
    from membrane_sil.ros_env import graph_environment

    env = graph_environment(0)  # the nodes' environment (one BLAS thread: the cached values are the nodes')
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="membrane_sil_prewarm_") as tmp:
        for k, scenario in enumerate(args.scenarios):
            out = Path(tmp) / str(k)
            write_run_params(scenario, out)
            children = [
                subprocess.Popen(
                    [
                        sys.executable,
                        "-m",
                        "sil.prewarm",
                        "--part",
                        part,
                        "--params-dir",
                        str(out / "params"),
                    ],
                    cwd=REPO_ROOT,
                    env=env,
                    stdin=subprocess.DEVNULL,
                )
                for part in ("sim", "acs")
            ]
            codes = [c.wait() for c in children]
            if any(codes):
                print(f"prewarm: {scenario}: failed (exit codes {codes})", file=sys.stderr)
                return 1
    stamp.parent.mkdir(parents=True, exist_ok=True)
    stamp.write_text(" ".join(str(s) for s in args.scenarios) + "\n")
    print(f"prewarm: caches filled in {time.monotonic() - t0:.1f} s ({sc.cache_root()})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
