"""Benchmark of the plant, reference RK4 and the fast formulation measured in the same run.

    sil bench plant [--json FILE] [--seconds S] [--repeats R]
    .venv/bin/python -m sil.bench_plant [--json FILE] [--seconds S]

For each formulation (`integrator.formulation` = reference: thesis RK4 at 5e-4 s; leapfrog, the
default: the same model, kick-drift-kick at 5e-4 s; scaled_inplane: docs/plant.md §10) it prints the
real-time factor, µs per step, µs per particle-step (221 particles) and µs per force evaluation,
and optionally writes them to JSON. `speedup` is the default formulation's RTF over the reference's.

Scenario: default membrane.yaml (gravity, dipole field, damping, bending on; i = 99.5 deg, 10 deg
tilt), I = 1 A in every loop, m_b = (10, 0, 20) A m^2. The cost per step does not depend on the
values. Timings are medians over repeats, single thread, after compilation; the two formulations
are measured alternately (ref, fast, ref, fast, ...) so that load from other processes on the
machine affects both alike.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant_interface import ActuatorInput

FORMULATIONS = ("reference", "leapfrog", "scaled_inplane")
DEFAULT = "leapfrog"


def _build(formulation: str) -> tuple[MembranePlant, ActuatorInput, float, float]:
    t0 = time.perf_counter()
    plant = MembranePlant.from_yaml(overrides={"integrator.formulation": formulation})
    build_s = time.perf_counter() - t0
    command = ActuatorInput(
        mtq_dipole_body=np.array([10.0, 0.0, 20.0]), loop_currents=np.ones(plant.loop_count)
    )
    t0 = time.perf_counter()
    plant.advance(plant.time_step_s, command)  # compiles the integrator (once per process)
    plant.state_derivative(command, 1)
    return plant, command, build_s, time.perf_counter() - t0


def run_benchmark(sim_seconds: float = 2.0, repeats: int = 3, rhs_calls: int = 20000) -> dict[str, Any]:
    """Return {formulation: {...figures...}, 'speedup': fast RTF / reference RTF}."""
    plants = {f: _build(f) for f in FORMULATIONS}
    rhs_t: dict[str, list[float]] = {f: [] for f in FORMULATIONS}
    step_t: dict[str, list[float]] = {f: [] for f in FORMULATIONS}
    for _ in range(repeats):
        for f in FORMULATIONS:
            plant, command, _, _ = plants[f]
            t0 = time.perf_counter()
            plant.state_derivative(command, rhs_calls)
            rhs_t[f].append((time.perf_counter() - t0) / rhs_calls)
            n_steps = max(1, round(sim_seconds / plant.time_step_s))
            t0 = time.perf_counter()
            plant.advance(n_steps * plant.time_step_s, command)
            step_t[f].append((time.perf_counter() - t0) / n_steps)
    out: dict[str, Any] = {}
    for f in FORMULATIONS:
        plant, _, build_s, compile_s = plants[f]
        us_step = statistics.median(step_t[f]) * 1e6
        out[f] = {
            "time_step_s": plant.time_step_s,
            "us_per_step": us_step,
            "us_per_particle_step": us_step / plant.particle_count,
            "us_per_rhs": statistics.median(rhs_t[f]) * 1e6,
            "real_time_factor": plant.time_step_s / (us_step * 1e-6),
            "particles": plant.particle_count,
            "build_s": build_s,
            "first_advance_s": compile_s,
            "simulated_s_per_repeat": sim_seconds,
            "repeats": repeats,
        }
    out["speedup"] = out[DEFAULT]["real_time_factor"] / out["reference"]["real_time_factor"]
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="sil bench plant", description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=Path, default=None, help="write the figures to this file")
    args = parser.parse_args(argv)
    if not args.seconds > 0 or args.repeats < 1:
        parser.error("--seconds must be > 0 and --repeats >= 1")
    r = run_benchmark(args.seconds, args.repeats)
    print(f"{'formulation':<16}{'dt (s)':>10}{'us/step':>10}{'us/particle-step':>18}{'us/rhs':>9}{'RTF':>9}")
    for f in FORMULATIONS:
        x = r[f]
        print(
            f"{f:<16}{x['time_step_s']:>10.2e}{x['us_per_step']:>10.1f}"
            f"{x['us_per_particle_step']:>18.3f}{x['us_per_rhs']:>9.1f}{x['real_time_factor']:>8.1f}x"
        )
    print(
        f"speed-up {DEFAULT} (default) / reference: {r['speedup']:.2f}x "
        f"(221 particles; {args.repeats} x {args.seconds} s simulated each; median)"
    )
    if args.json is not None:
        args.json.write_text(json.dumps(r, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
