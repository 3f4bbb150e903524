"""`sil campaign SCENARIO --seeds N`: a Monte Carlo set of runs, in parallel on the machine's cores,
each in its own ROS domain (reserved by `sil run`), with seeded dispersions of the initial state on
top of the per-seed sensor noise; one table of the truth-based metrics (CSV + JSON)."""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from sil.scenario import ScenarioError, load_scenario

COLUMNS = (
    "seed",
    "tilt_deg",
    "transverse_rate_radps",
    "exit_status",
    "pointing_error_final_deg",
    "pointing_error_max_deg",
    "convergence_time_s",
    "corner_displacement_max_m",
    "actuator_saturation_time_s",
    "mode_changes",
    "fdir_events",
    "transverse_rate_final_radps",
    "spin_rate_final_radps",
    "real_time_factor",
    "lockstep_misses",
    "attempts",
)


def dispersed(base: dict[str, Any], seed: int, tilt_sigma_deg: float, rate_sigma_radps: float) -> list[str]:
    """--set overrides of one run: its seed and its initial-state dispersion (seeded by the run seed)."""
    rng = np.random.default_rng([seed, 7919])
    tilt = float(np.clip(base["initial"]["tilt_deg"] + tilt_sigma_deg * rng.standard_normal(), 0.0, 90.0))
    rate = [
        float(w + rate_sigma_radps * rng.standard_normal()) for w in base["initial"]["transverse_rate_radps"]
    ]
    return [
        f"seed={seed}",
        f"initial.tilt_deg={tilt!r}",
        f"initial.transverse_rate_radps=[{rate[0]!r}, {rate[1]!r}]",
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sil campaign")
    ap.add_argument("scenario")
    ap.add_argument("--seeds", type=int, required=True, help="number of runs (seeds 1..N)")
    ap.add_argument("--out", default="bags/campaign", help="output directory")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at once (default: cores)")
    ap.add_argument("--tilt-sigma-deg", type=float, default=1.0, help="1-sigma initial tilt dispersion")
    ap.add_argument("--rate-sigma-radps", type=float, default=1e-4, help="1-sigma transverse rate dispersion")
    ap.add_argument("--set", action="append", metavar="KEY=VALUE", default=[])
    args = ap.parse_args(argv)
    if args.seeds < 1 or args.jobs < 1:
        print("sil campaign: --seeds and --jobs must be >= 1", file=sys.stderr)
        return 2
    try:
        base = load_scenario(args.scenario, args.set)
    except ScenarioError as e:
        print(f"sil campaign: {e}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    def one(seed: int) -> dict[str, Any]:
        sets = [*args.set, *dispersed(base.data, seed, args.tilt_sigma_deg, args.rate_sigma_radps)]
        run_dir = out / f"seed_{seed:03d}"
        cmd = [
            sys.executable,
            "-m",
            "sil.cli",
            "run",
            args.scenario,
            "--out",
            str(run_dir),
            "--quiet",
            "--no-report",
        ]
        for s in sets:
            cmd += ["--set", s]
        attempts = 0
        while True:
            attempts += 1
            p = subprocess.run(cmd, capture_output=True, text=True)
            summary = (
                json.loads((run_dir / "summary.json").read_text())
                if (run_dir / "summary.json").exists()
                else {}
            )
            # A graph that never made its first step (start-up handshake timed out: several graphs
            # starting at once on a loaded machine) has produced nothing: start it once more.
            if attempts >= 2 or p.returncode == 0 or float(summary.get("sim_duration_s", 0.0) or 0.0) > 0.0:
                break
            print(f"  seed {seed}: did not start ({summary.get('exit_status')}); retrying once", flush=True)
            shutil.move(str(run_dir), str(run_dir.with_name(run_dir.name + "_not_started")))
        scn = load_scenario(args.scenario, sets)
        row = {k: summary.get(k) for k in COLUMNS}
        row |= {
            "seed": seed,
            "tilt_deg": scn.data["initial"]["tilt_deg"],
            "transverse_rate_radps": scn.data["initial"]["transverse_rate_radps"],
        }
        row["exit_status"] = summary.get("exit_status", f"sil run exit {p.returncode}")
        row["attempts"] = attempts
        print(
            f"  seed {seed}: {row['exit_status']}, final error {row['pointing_error_final_deg']}", flush=True
        )
        return row

    print(f"campaign: {args.seeds} runs of {args.scenario}, {args.jobs} at a time")
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(one, range(1, args.seeds + 1)))
    with open(out / "campaign.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    (out / "campaign.json").write_text(json.dumps(rows, indent=2) + "\n")
    print(f"campaign: table in {out / 'campaign.csv'}")
    return 0 if all(r["exit_status"] == "completed" for r in rows) else 1
