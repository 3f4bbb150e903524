"""`sil faults`: the fault matrix through the whole graph.

    sil faults [SCENARIO ...] --out DIR [--reuse] [--doc docs/faults.md] [--domain-id N]

Runs each fault scenario (default: every `scenarios/fault_*.yaml`) with `sil run` into DIR/<name> and
tabulates what happened, from each run's own records (never typed by hand):

* the fault: the scenario's `sensors.faults`, `actuator_faults` and `process_faults` entries;
* who detected it and when: the first FDIR event or warning at or after the injection (the monitors
  named in `/acs/status.active_faults`), or, for a process fault, `sil run` itself (the node's exit) or
  sim_node's lockstep timeout (the missed steps);
* the response: the mode after the detection and its reason;
* the ground commands refused or cancelled, and the recovery (the first ground-commanded mode after the
  fault's end);
* how the run ended: `exit_status`, the final mode, and what the bag holds.

`--reuse` tabulates a run folder that already has a `summary.json` instead of running it again.
Writes DIR/faults.md and DIR/faults.json; `--doc FILE` also replaces the table between the
`<!-- sil faults: begin -->` and `<!-- sil faults: end -->` lines of FILE.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import yaml

from membrane_sil.commands import MODE_NAMES
from sil.out_folder import OutFolderError, make_out_folder

ROOT = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- sil faults: begin -->", "<!-- sil faults: end -->"


@dataclass
class FaultRow:
    scenario: str
    fault: str
    injected_s: float
    detected_by: str
    detected_s: float | None
    latency_s: float | None
    response: str
    ground: str
    commands_refused: int  # refused or cancelled
    recovery: str
    fdir_events: int
    fdir_warnings: int
    exit_status: str
    final_mode: str
    bag: str


# -- the fault entries of a scenario ----------------------------------------------------------------
def _span(e: dict[str, Any]) -> tuple[float, float]:
    t = float(e["t"])
    d = e.get("duration_s")
    return t, (math.inf if d is None else t + float(d))


def _when(t0: float, t1: float) -> str:
    return f"{t0:g}–{t1:g} s" if math.isfinite(t1) else f"from {t0:g} s"


def describe_faults(scenario: dict[str, Any]) -> tuple[str, float, float, list[dict[str, Any]]]:
    """(text, first injection, last end, the process faults) of a merged scenario."""
    parts: list[tuple[float, float, str]] = []
    for e in scenario.get("sensors", {}).get("faults", []) or []:
        t0, t1 = _span(e)
        kind = "off" if e["fault"] is False else str(e["fault"])
        detail = ""
        if "value" in e:
            detail = " [" + ", ".join(f"{float(v):.4g}" for v in e["value"]) + "]"
        if "axis" in e:
            detail = f" axis {e['axis']}"
        if kind == "spike":
            t1 = t0
            parts.append((t0, t1, f"{e['sensor']} spike{detail} at {t0:g} s"))
        else:
            parts.append((t0, t1, f"{e['sensor']} {kind}{detail} {_when(t0, t1)}"))
    for e in scenario.get("actuator_faults", []) or []:
        t0, t1 = _span(e)
        unit = f"MTQ {e['axis']} axis" if e.get("actuator", "mtq") == "mtq" else f"loop {e['loop']}"
        kind = "open" if e.get("actuator") == "loop" and e["kind"] == "off" else e["kind"]
        value, si = (
            (e.get("value_am2"), "A m²") if e.get("actuator", "mtq") == "mtq" else (e.get("value_a"), "A")
        )
        at = f" at {value:g} {si}," if value is not None else ""
        parts.append((t0, t1, f"{unit} {kind}{at} {_when(t0, t1)}"))
    process = list(scenario.get("process_faults", []) or [])
    for e in process:
        t0 = float(e["t"])
        what = "killed (SIGKILL)" if e["kind"] == "kill" else f"stalled {e['duration_s']:g} s wall (SIGSTOP)"
        parts.append((t0, t0, f"{e['node']} {what} at {t0:g} s"))
    if not parts:
        return "none", math.nan, math.nan, process
    parts.sort()
    return "; ".join(p[2] for p in parts), parts[0][0], max(p[1] for p in parts), process


# -- what the run recorded ---------------------------------------------------------------------------
@dataclass
class StatusEvent:
    t: float
    kind: str  # "fault" | "warning"
    text: str
    monitors: list[str]
    mode: str


def status_events(bag: Path) -> list[StatusEvent]:
    """FDIR events and warnings from /acs/status, with the monitors active at that step."""
    import numpy as np

    from sil.analysis import counter_changes, stamps
    from sil.bag import read_columns

    c = read_columns(bag, ["/acs/status"])["/acs/status"]
    if not len(c):
        return []
    t = stamps(c)
    modes = c.scalar("mode").astype(int)
    out: list[StatusEvent] = []
    for kind, count_path, text_path in (
        ("fault", "fdir_events", "last_fdir_event"),
        ("warning", "fdir_warnings", "last_fdir_warning"),
    ):
        try:
            counts = c.scalar(count_path).astype(np.int64)
        except KeyError:  # a bag from before warnings existed
            continue
        rows = counter_changes(counts)
        texts = c.strings(text_path, rows)
        try:
            active = c.strings("active_faults", rows)
        except KeyError:
            active = [""] * len(rows)
        for r, text, a in zip(rows, texts, active, strict=True):
            mode = MODE_NAMES.get(int(modes[r]), str(modes[r]))
            out.append(StatusEvent(float(t[r]), kind, text, [m for m in a.split(",") if m], mode))
    return sorted(out, key=lambda e: e.t)


def _ground_events(run: Path) -> list[dict[str, Any]]:
    path = run / "ground_telemetry.jsonl"
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def tabulate(run: Path) -> FaultRow:
    """The matrix row of one finished run folder."""
    summary = json.loads((run / "summary.json").read_text())
    scenario = yaml.safe_load((run / "scenario.yaml").read_text())
    text, t0, t_end, process = describe_faults(scenario)
    bag = Path(summary.get("bag") or run / "bag")
    if not bag.exists():
        bag = run / "bag"
    events = status_events(bag) if bag.exists() else []
    ground = _ground_events(run)
    detected_by, detected_s, response = "not detected", None, ""
    after = [e for e in events if math.isfinite(t0) and e.t >= t0 - 1e-6]
    if after:
        first = after[0]
        monitors = ", ".join(first.monitors) or "?"
        detected_by = f"FDIR {'warning' if first.kind == 'warning' else 'fault'}: {monitors}"
        detected_s = first.t
        if first.kind == "fault":
            response = f"{first.mode}: {first.text}"
        else:
            response = f"{first.mode} kept (level 1): {first.text}"
    injected = summary.get("process_faults_injected") or []
    if process and injected:
        p = injected[0]
        detected_s = float(p["sim_time_s"])
        if p["kind"] == "kill":
            detected_by = "sil run: the node's exit"
            response = f"run stopped: {summary['exit_status']}"
        else:
            steps = summary.get("lockstep_missed_steps") or []
            timeout = float(scenario.get("lockstep", {}).get("timeout_s", 0.0))
            detected_by = f"sim_node: lockstep timeout ({timeout:g} s wall)"
            if steps:  # the first step that ran on a held command
                detected_s = float(steps[0]) * float(summary.get("period_s", 0.1))
            response = f"{summary.get('lockstep_misses', 0)} step(s) on the held command"
    refused = [
        g
        for g in ground
        if g.get("event") == "ack"
        and not g.get("accepted", True)
        and str(g.get("reason", "")).startswith(("refused", "cancelled"))
    ]
    ground_text = (
        "; ".join(
            f"{'cancelled' if str(g['reason']).startswith('cancelled') else 'refused'} at {g['t']:g} s"
            for g in refused
        )
        or "none"
    )
    recovery = "not needed (mode kept)" if not any(e.kind == "fault" for e in events) else "none"
    if any(e.kind == "fault" for e in events):
        for g in ground:
            if (
                g.get("event") == "mode"
                and g.get("mode") != "SAFE"
                and str(g.get("reason", "")).startswith("ground command")
                and g["t"] >= (t_end if math.isfinite(t_end) else t0)
            ):
                recovery = f"{g['mode']} at {g['t']:g} s ({g['reason']})"
                break
    if process:
        recovery = "—"
    counts = summary.get("message_counts", {})
    n = sum(int(v) for v in counts.values())
    bag_text = f"{n} messages to {summary.get('sim_duration_s', 0.0):.1f} s"
    last_mode = summary.get("final_mode", "?")
    return FaultRow(
        scenario=str(scenario.get("name", run.name)),
        fault=text,
        injected_s=t0,
        detected_by=detected_by,
        detected_s=detected_s,
        latency_s=None if detected_s is None else round(detected_s - t0, 3),
        response=response or "—",
        ground=ground_text,
        commands_refused=len(refused),
        recovery=recovery,
        fdir_events=sum(1 for e in events if e.kind == "fault"),
        fdir_warnings=sum(1 for e in events if e.kind == "warning"),
        exit_status=str(summary.get("exit_status", "?")),
        final_mode=str(last_mode),
        bag=bag_text,
    )


def markdown(rows: list[FaultRow], command: str) -> str:
    head = (
        "| scenario | fault | detected by | at (latency) | response | ground commands | recovery | "
        "FDIR events / warnings | run end |\n|---|---|---|---|---|---|---|---|---|\n"
    )
    lines = []
    for r in rows:
        at = "—" if r.detected_s is None else f"{r.detected_s:.1f} s (+{r.latency_s:.1f} s)"
        cells = [
            f"`{r.scenario}`",
            r.fault,
            r.detected_by,
            at,
            r.response,
            r.ground,
            r.recovery,
            f"{r.fdir_events} / {r.fdir_warnings}",
            f"`{r.exit_status}`, {r.final_mode}; bag {r.bag}",
        ]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return f"Produced by `{command}`.\n\n" + head + "\n".join(lines) + "\n"


def write_doc(doc: Path, table: str) -> None:
    text = doc.read_text()
    if BEGIN not in text or END not in text:
        raise ValueError(f"{doc}: no '{BEGIN}' ... '{END}' block to replace")
    start, stop = text.index(BEGIN) + len(BEGIN), text.index(END)
    doc.write_text(text[:start] + "\n" + table + text[stop:])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sil faults", description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", help="fault scenarios (default: scenarios/fault_*.yaml)")
    ap.add_argument("--out", required=True, help="folder of the runs and of faults.md / faults.json")
    ap.add_argument("--reuse", action="store_true", help="tabulate finished runs instead of re-running")
    ap.add_argument("--doc", help="replace the sil faults block of this markdown file")
    ap.add_argument("--domain-id", type=int, default=None, help="ROS domain (default: a free one)")
    ap.add_argument(
        "--set", action="append", metavar="KEY=VALUE", default=[], help="override a key in every run"
    )
    args = ap.parse_args(argv)
    scenarios = [Path(s) for s in args.scenarios] or sorted((ROOT / "scenarios").glob("fault_*.yaml"))
    from sil.scenario import ScenarioError, load_scenario

    loaded = []
    for s in scenarios:  # every scenario checked before the first run starts
        try:
            loaded.append(load_scenario(s, args.set))
        except ScenarioError as e:
            print(f"sil faults: invalid scenario {s}: {e}", file=sys.stderr)
            return 2
    try:
        out = make_out_folder(args.out)
    except OutFolderError as e:
        print(f"sil faults: {e}", file=sys.stderr)
        return 2
    rows = []
    for source, scn in zip(scenarios, loaded, strict=True):
        run = out / scn.name
        if not (args.reuse and (run / "summary.json").exists()):
            if run.exists() and any(run.iterdir()):
                print(f"sil faults: {run} is not empty (use --reuse, or another --out)", file=sys.stderr)
                return 2
            print(f"sil faults: running {scn.name}", file=sys.stderr, flush=True)
            # each run in its own `sil run` process, as a user runs it (the recorder node lives in the
            # runner's process: a second run in the same process would meet the first one's)
            cmd = [sys.executable, "-m", "sil.cli", "run", str(source.resolve()), "--out", str(run.resolve())]
            cmd += ["--quiet"] + [a for kv in args.set for a in ("--set", kv)]
            cmd += ["--no-report"] + ([] if args.domain_id is None else ["--domain-id", str(args.domain_id)])
            p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
            if not (run / "summary.json").exists():
                print(f"sil faults: {scn.name}: no summary.json\n{p.stdout}{p.stderr}", file=sys.stderr)
                return 1
            status = json.loads((run / "summary.json").read_text())["exit_status"]
            print(f"sil faults: {scn.name}: {status} (exit {p.returncode})", file=sys.stderr, flush=True)
        rows.append(tabulate(run))
    names = "".join(f" {s}" for s in args.scenarios) + "".join(f" --set {kv}" for kv in args.set)
    table = markdown(rows, f"sil faults{names} --out DIR")
    (out / "faults.md").write_text(table)
    (out / "faults.json").write_text(json.dumps([asdict(r) for r in rows], indent=2) + "\n")
    print(table)
    if args.doc:
        write_doc(Path(args.doc), table)
    return 0
