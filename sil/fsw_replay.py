"""Open-loop replay of the flight software on a recorded bag (`sil replay BAG --acs`).

Each recorded /sensors/frame is one control step's inputs, ground commands are re-injected after
the step the ACS had processed when it received them (ModeAck.received_after_step), and a fresh
`FlightSoftware`, built from the parameters stored in the bag (optionally changed with
`--set acs.key=value`), runs every step. Its commands, status and estimates are compared with the
recorded ones: the same code gives identical output; changed code or parameters give a report of
where (first step, field) and by how much (max |difference|).

The re-run is a child process (`python -m sil.fsw_replay`) started with the nodes' environment
(`ros_env.child_environment`: one BLAS thread). A multi-threaded BLAS sums in an order that depends
on its thread count, and OpenBLAS fixes that count when it loads, from the environment: a process
that has numpy loaded already (`sil`, a test, a notebook) cannot be switched over reliably (runtime
limits would have to reach every BLAS copy loaded, numpy's and scipy's, and would change the
caller's process), and re-run with its own threads it computed commands that differed from acs_node's
in the last bits from the first MANEUVER step on (up to 2e-5 A m^2, 7e-8 A). The child costs one or
two seconds of start-up.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from membrane_sil import params as P
from membrane_sil.ros_env import child_environment, die_with_parent
from membrane_sil.topics import SENSOR_FRAME_TOPIC
from sil.bag import custom_data, read_messages
from sil.scenario import ScenarioError, merge_checked, parse_set

if TYPE_CHECKING:
    from acs_node.flight_software import ControlOutput

ROOT = Path(__file__).resolve().parent.parent

COMPARED = {
    "/acs/actuator_cmd": ("mtq_dipole", "loop_currents", "mode"),
    "/acs/status": (
        "mode",
        "mode_changes",
        "pointing_error_estimated_deg",
        "target_spin_axis_eci",
        "saturation_time_s",
        "fdir_events",
    ),
    "/acs/attitude_estimate": ("orientation", "angular_velocity", "valid"),
}


def _flat(value: Any) -> list[float]:
    if hasattr(value, "w"):
        return [value.x, value.y, value.z, value.w]
    if hasattr(value, "x"):
        return [value.x, value.y, value.z]
    if isinstance(value, (list, tuple, np.ndarray)):
        return [float(v) for v in value]
    return [float(value)]


def _outputs_as_messages(out: ControlOutput) -> dict[str, dict[str, list[float]]]:
    q = out.attitude_eci
    return {
        "/acs/actuator_cmd": {
            "mtq_dipole": _flat(out.mtq_dipole),
            "loop_currents": _flat(out.loop_currents),
            "mode": [float(out.mode)],
        },
        "/acs/status": {
            "mode": [float(out.mode)],
            "mode_changes": [float(out.mode_changes)],
            "pointing_error_estimated_deg": [float(out.pointing_error_deg)],
            "target_spin_axis_eci": _flat(out.target_spin_axis_eci),
            "saturation_time_s": [float(out.saturation_time_s)],
            "fdir_events": [float(out.fdir_events)],
        },
        "/acs/attitude_estimate": {
            "orientation": [float(v) for v in q],
            "angular_velocity": _flat(out.rate_body),
            "valid": [float(out.estimator_valid)],
        },
    }


@dataclass
class FieldDiff:
    topic: str
    field: str
    first_step: int
    max_abs: float
    steps_differing: int


@dataclass
class ReplayReport:
    steps: int
    identical: bool
    differences: list[FieldDiff] = field(default_factory=list)
    missing_steps: list[int] = field(default_factory=list)
    cut_steps: int = 0  # steps of a recovered bag whose outputs fell after the cut: not compared

    def text(self) -> str:
        cut = (
            f" ({self.cut_steps} step(s) after the cut of the recovered bag not compared)"
            if self.cut_steps
            else ""
        )
        if self.identical:
            return f"open-loop ACS replay: {self.steps} steps, outputs identical to the recording{cut}"
        lines = [f"open-loop ACS replay: {self.steps} steps, outputs DIFFER from the recording{cut}"]
        if self.missing_steps:
            lines.append(f"  steps with no recorded output: {self.missing_steps[:10]}")
        lines.append(f"  {'topic':<24} {'field':<30} {'first step':>10} {'steps':>7} {'max |diff|':>12}")
        for d in self.differences:
            lines.append(
                f"  {d.topic:<24} {d.field:<30} {d.first_step:>10} {d.steps_differing:>7} {d.max_abs:>12.4g}"
            )
        return "\n".join(lines)

    def as_dict(self) -> dict[str, Any]:
        return {
            "steps": self.steps,
            "identical": self.identical,
            "missing_steps": self.missing_steps,
            "differences": [d.__dict__ for d in self.differences],
            "cut_steps": self.cut_steps,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ReplayReport:
        return cls(
            steps=int(d["steps"]),
            identical=bool(d["identical"]),
            differences=[FieldDiff(**x) for x in d["differences"]],
            missing_steps=[int(x) for x in d["missing_steps"]],
            cut_steps=int(d.get("cut_steps", 0)),
        )


def recorded_acs_params(bag: str | Path, sets: list[str] | tuple[str, ...] = ()) -> dict[str, Any]:
    data = custom_data(bag)
    if "membrane_sil.params.acs_node" not in data:
        raise ValueError(f"{bag}: no ACS parameters in the bag metadata (not a membrane_sil run bag?)")
    params = P.decode_tree(
        (P.parse_yaml(data["membrane_sil.params.acs_node"]) or {})["acs_node"]["ros__parameters"]
    )
    for assignment in sets:
        key, value = parse_set(assignment)
        if not key.startswith("acs."):
            raise ScenarioError(f"--set {key}: only acs.* keys can change in an ACS replay")
        override: dict[str, Any] = {}
        d = override
        parts = key.split(".")[1:]
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = value
        params = merge_checked(params, override, "acs")
    return params


def replay_acs(bag: str | Path, sets: list[str] | tuple[str, ...] = ()) -> ReplayReport:
    """The flight software re-run on `bag`, in a child process with the nodes' numerics (module doc).

    ValueError for a bad bag or `--set` (said before the child starts where the metadata shows it);
    RuntimeError if the child dies."""
    recorded_acs_params(bag, sets)
    env = child_environment()
    # the child runs this code, not whatever `sil` an installed environment would find first
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    with tempfile.TemporaryDirectory(prefix="sil-fsw-replay-") as tmp:
        out = Path(tmp) / "report.json"
        cmd = [sys.executable, "-m", "sil.fsw_replay", str(bag), "--json", str(out)]
        cmd += [f"--set={s}" for s in sets]
        p = subprocess.run(
            cmd, env=env, capture_output=True, text=True, stdin=subprocess.DEVNULL, preexec_fn=die_with_parent
        )
        result = json.loads(out.read_text()) if out.is_file() else {}
        if p.returncode == 2 and "error" in result:
            raise ValueError(result["error"])
        if p.returncode != 0 or "report" not in result:
            tail = "\n".join(p.stderr.strip().splitlines()[-5:])
            raise RuntimeError(f"the flight-software re-run failed (exit {p.returncode}): {tail}")
        return ReplayReport.from_dict(result["report"])


def replay_acs_here(bag: str | Path, sets: list[str] | tuple[str, ...] = ()) -> ReplayReport:
    """The re-run in this process, with whatever numerics it has (replay_acs runs this in a child)."""
    from acs_node.flight_software import FlightSoftware
    from acs_node.inputs import mode_request, sensor_frame

    params = recorded_acs_params(bag, sets)
    fs = FlightSoftware(params, float(params["period_s"]))
    frames: list[Any] = []
    recorded: dict[str, dict[int, Any]] = defaultdict(dict)
    commands: dict[int, Any] = {}
    received_after: dict[int, int] = {}
    estimate_index = 0
    topics = [SENSOR_FRAME_TOPIC, "/ground/mode_cmd", "/acs/mode_ack", *COMPARED]
    for topic, _, m in read_messages(bag, topics):
        if topic == SENSOR_FRAME_TOPIC:
            frames.append(m)
        elif topic == "/ground/mode_cmd":
            commands[int(m.command_id)] = m
        elif topic == "/acs/mode_ack":
            received_after.setdefault(int(m.command_id), int(m.received_after_step))
        elif topic == "/acs/attitude_estimate":
            recorded[topic][estimate_index] = m  # one per step, in step order
            estimate_index += 1
        else:
            recorded[topic][int(m.step)] = m
    if not frames:
        raise ValueError(
            f"{bag}: no {SENSOR_FRAME_TOPIC} messages: no control steps to re-run (a bag recorded "
            "before the sensor frame has its samples on one topic per sensor and cannot be replayed)"
        )
    injections: dict[int, list[Any]] = defaultdict(list)
    for cid, msg in sorted(commands.items()):
        injections[received_after.get(cid, -1)].append(msg)
    outputs: dict[int, dict[str, dict[str, list[float]]]] = {}
    last_step, last_ns = -1, 0
    for cmd in injections.get(-1, []):
        fs.command(mode_request(cmd), last_ns)
    for msg in sorted(frames, key=lambda m: int(m.step)):
        out = fs.step(sensor_frame(msg))
        outputs[out.step] = _outputs_as_messages(out)
        last_step, last_ns = out.step, out.time_ns
        for cmd in injections.get(last_step, []):
            fs.command(mode_request(cmd), last_ns)
    cut = 0
    if "sil.recovered" in custom_data(bag):
        # a recovered bag ends where its last complete chunk ended, which can be inside a step: after
        # that step's sensors and before some of its outputs
        last = min((max(recorded[t]) if recorded.get(t) else -1) for t in COMPARED)
        cut = sum(1 for k in outputs if k > last)
        outputs = {k: v for k, v in outputs.items() if k <= last}
    report = compare(outputs, recorded)
    report.cut_steps = cut
    return report


def compare(
    outputs: dict[int, dict[str, dict[str, list[float]]]], recorded: dict[str, dict[int, Any]]
) -> ReplayReport:
    report = ReplayReport(steps=len(outputs), identical=True)
    for topic, fields in COMPARED.items():
        for name in fields:
            first, worst, count = -1, 0.0, 0
            for step, out in sorted(outputs.items()):
                rec = recorded.get(topic, {}).get(step)
                if rec is None:
                    if step not in report.missing_steps:
                        report.missing_steps.append(step)
                    continue
                a = np.asarray(out[topic][name], dtype=float)
                b = np.asarray(_flat(getattr(rec, name)), dtype=float)
                if a.shape != b.shape:
                    diff = math.inf
                else:
                    diff = float(np.max(np.abs(a - b))) if a.size else 0.0
                    if np.isnan(diff):
                        diff = 0.0 if np.array_equal(np.isnan(a), np.isnan(b)) else math.inf
                if diff != 0.0:
                    count += 1
                    worst = max(worst, diff)
                    first = step if first < 0 else first
            if count:
                report.differences.append(FieldDiff(topic, name, first, worst, count))
    report.identical = not report.differences and not report.missing_steps
    return report


def main(argv: list[str] | None = None) -> int:
    """The child of replay_acs: {"report": ...} in the JSON file, or {"error": reason} and exit 2 for
    a bad bag or parameter."""
    ap = argparse.ArgumentParser(prog="python -m sil.fsw_replay")
    ap.add_argument("bag")
    ap.add_argument("--json", required=True)
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args(argv)
    try:
        report = replay_acs_here(args.bag, args.set)
    except (ValueError, FileNotFoundError) as e:  # BagError and ScenarioError are ValueErrors
        Path(args.json).write_text(json.dumps({"error": str(e)}))
        return 2
    Path(args.json).write_text(json.dumps({"report": report.as_dict()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
