"""Short benchmark of the plant: us per force evaluation, us per RK4 step, real-time factor.

    .venv/bin/python -m sim_node.plant.bench [--seconds 2] [--repeats 3]

Scenario: default membrane.yaml (gravity, dipole field, damping, bending on; i = 99.5 deg, 10 deg
tilt), I = 1 A in every loop, m_b = (10, 0, 20) A m^2. The cost does not depend on the values.
Timings are medians over repeats, single thread, after compilation.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence

import numpy as np

from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant_interface import ActuatorInput


def run_benchmark(sim_seconds: float = 2.0, repeats: int = 3, rhs_calls: int = 20000) -> dict[str, float]:
    """Return {'us_per_rhs', 'us_per_step', 'real_time_factor', 'compile_s', 'build_s'}."""
    t0 = time.perf_counter()
    plant = MembranePlant.from_yaml()
    build_s = time.perf_counter() - t0
    command = ActuatorInput(
        mtq_dipole_body=np.array([10.0, 0.0, 20.0]), loop_currents=np.ones(plant.loop_count)
    )
    t0 = time.perf_counter()
    plant.advance(plant.time_step_s, command)  # compiles the integrator
    plant.state_derivative(command, 1)
    compile_s = time.perf_counter() - t0

    rhs_times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        plant.state_derivative(command, rhs_calls)
        rhs_times.append((time.perf_counter() - t0) / rhs_calls)
    step_times = []
    n_steps = round(sim_seconds / plant.time_step_s)
    for _ in range(repeats):
        t0 = time.perf_counter()
        plant.advance(n_steps * plant.time_step_s, command)
        step_times.append((time.perf_counter() - t0) / n_steps)
    us_step = statistics.median(step_times) * 1e6
    return {
        "us_per_rhs": statistics.median(rhs_times) * 1e6,
        "us_per_step": us_step,
        "real_time_factor": plant.time_step_s / (us_step * 1e-6),
        "compile_s": compile_s,
        "build_s": build_s,
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    r = run_benchmark(args.seconds, args.repeats)
    print(f"plant build (geometry + Newton-Raphson equilibrium): {r['build_s']:.2f} s")
    print(f"first advance (integrator compile, kernels cached):   {r['compile_s']:.2f} s")
    print(f"force evaluation (rhs):                               {r['us_per_rhs']:.1f} us")
    print(f"RK4 step at dt = 5e-4 s:                              {r['us_per_step']:.1f} us")
    print(f"real-time factor:                                     {r['real_time_factor']:.2f} x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
