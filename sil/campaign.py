"""`sil campaign SCENARIO --runs N`: a dispersed Monte Carlo campaign on Dask distributed.

Each run is one `sil run` (its own ROS domain, its own lockstep core) with seed s and the scenario's
`dispersions:` drawn from s (sil/dispersions.py); its `criteria:` are evaluated per run and the
campaign's verdict is the success fraction with its Clopper–Pearson interval (sil/criteria.py).

* Cluster: by default a local Dask cluster of one single-threaded worker process per core (each
  graph reserves its own lockstep core, sil/cpu_affinity.py), listening on 127.0.0.1 only;
  `--scheduler ADDRESS` sends the runs to a running cluster (docs/campaigns.md). A task whose worker
  dies is rescheduled by the scheduler; its `sil run` child receives SIGTERM with the worker
  (PR_SET_PDEATHSIG) and closes its bag, and the rerun waits for it (a lock the child holds).
* Rows are appended to `runs.jsonl` as runs finish; the folder's `campaign.json` manifest holds the
  campaign's hash (the merged scenario with its dispersions and criteria), so `--resume` takes the
  runs of the same campaign that finished and runs the rest, and any other folder content is refused.
* Outputs: `campaign.csv`, `campaign_rows.json`, `campaign_summary.json` (verdict, percentiles) and
  `report/campaign.html` with its PNGs (sil/campaign_report.py).

Exit status: 0 the verdict passes (without criteria: every run completed), 1 it does not, 2 bad input
or a refused folder.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import ctypes
import fcntl
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sil.code_version import code_sha256
from sil.criteria import (
    NUMERIC_METRICS,
    TEXT_METRICS,
    Criteria,
    CriteriaError,
    parse_criteria,
    percentile_table,
    verdict,
)
from sil.dispersions import DispersionError, as_sets, draw, parse_dispersions
from sil.out_folder import OutFolderError, make_out_folder
from sil.scenario import ScenarioError, load_scenario

MANIFEST = "campaign.json"
ROWS = "runs.jsonl"
ATTEMPTS = "attempts.jsonl"
RUN_MARK = "campaign_run.json"  # in a run folder: written when its sil run has returned
METRICS = (*TEXT_METRICS, *NUMERIC_METRICS, "wall_time_total_s")  # the columns of a row, after the draws


class CampaignError(Exception):
    """The campaign cannot start: bad input or a folder it must not write into (exit 2)."""


@dataclass(frozen=True)
class RunSpec:
    """One run of a campaign, as sent to a Dask worker."""

    seed: int
    scenario: str  # absolute path
    sets: tuple[str, ...]  # the campaign's --set, then seed and the draws
    draws: Mapping[str, Any]
    run_dir: str  # absolute path
    campaign_sha256: str
    campaign_dir: str
    python: str
    cwd: str


def run_dir_name(seed: int) -> str:
    return f"seed_{seed:04d}"


def campaign_sha256(scenario_yaml: str, code: str) -> str:
    return hashlib.sha256(f"{scenario_yaml}\0{code}".encode()).hexdigest()


def _die_with_parent() -> None:  # in the child, before exec: SIGTERM when the worker thread's process dies
    with contextlib.suppress(Exception):
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG = 1


@contextlib.contextmanager
def _run_lock(path: Path) -> Iterator[int]:
    """Held by the task and by its `sil run` child (inherited fd): a rerun after a worker death waits
    until the orphaned child has closed its bag."""
    fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield fd
    finally:
        os.close(fd)


def _append_jsonl(path: Path, record: Mapping[str, Any]) -> None:
    with open(path, "a") as f:  # one write of one line: O_APPEND keeps concurrent writers apart
        f.write(json.dumps(record) + "\n")
        f.flush()
        os.fsync(f.fileno())


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Executed on a Dask worker: one `sil run`, its row. Safe to execute again after a worker death."""
    run_dir = Path(spec.run_dir)
    campaign_dir = Path(spec.campaign_dir)
    _append_jsonl(
        campaign_dir / ATTEMPTS,
        {"seed": spec.seed, "worker_pid": os.getpid(), "host": os.uname().nodename, "wall": time.time()},
    )
    cmd = [
        spec.python,
        "-m",
        "sil.cli",
        "run",
        spec.scenario,
        "--out",
        str(run_dir),
        "--quiet",
        "--no-report",
    ]
    for s in spec.sets:
        cmd += ["--set", s]
    with _run_lock(run_dir.with_name(run_dir.name + ".lock")) as lock_fd:
        for attempt in (1, 2):
            if run_dir.exists():
                shutil.rmtree(run_dir)  # an earlier attempt of this run, never a finished one
            p = subprocess.run(
                cmd,
                cwd=spec.cwd,
                capture_output=True,
                text=True,
                pass_fds=(lock_fd,),
                preexec_fn=_die_with_parent,
            )
            summary_file = run_dir / "summary.json"
            summary = json.loads(summary_file.read_text()) if summary_file.exists() else {}
            # A graph that never made its first step (start-up handshake timed out on a loaded
            # machine) has produced nothing: start it once more.
            if attempt == 2 or p.returncode == 0 or float(summary.get("sim_duration_s") or 0.0) > 0.0:
                break
        if not summary:
            summary = {"exit_status": f"sil run exit {p.returncode}", "exit_detail": p.stderr.strip()[-2000:]}
            run_dir.mkdir(parents=True, exist_ok=True)
            (run_dir / "sil_run.stderr").write_text(p.stderr)
        mark = {
            "campaign_sha256": spec.campaign_sha256,
            "seed": spec.seed,
            "draws": dict(spec.draws),
            "sets": list(spec.sets),
            "returncode": p.returncode,
            "summary": summary,
        }
        (run_dir / RUN_MARK).write_text(json.dumps(mark, indent=2) + "\n")
    return mark


def finished_run(run_dir: Path, sha: str) -> dict[str, Any] | None:
    """The mark of a run of this campaign that has returned (None: absent, interrupted or foreign)."""
    f = run_dir / RUN_MARK
    if not f.is_file():
        return None
    try:
        mark = json.loads(f.read_text())
    except json.JSONDecodeError:
        return None
    return mark if mark.get("campaign_sha256") == sha else None


def _attempts(campaign_dir: Path) -> dict[int, int]:
    counts: dict[int, int] = {}
    f = campaign_dir / ATTEMPTS
    if f.is_file():
        for line in f.read_text().splitlines():
            with contextlib.suppress(json.JSONDecodeError, KeyError):
                s = int(json.loads(line)["seed"])
                counts[s] = counts.get(s, 0) + 1
    return counts


def row_of(mark: Mapping[str, Any], criteria: Criteria, run_dir: Path) -> dict[str, Any]:
    summary = mark["summary"]
    failed = criteria.failed_checks(summary)
    row: dict[str, Any] = {"seed": mark["seed"]}
    row |= {k: v for k, v in mark["draws"].items()}
    row |= {k: summary.get(k) for k in METRICS}
    row["criteria_met"] = not failed
    row["failed_checks"] = failed
    row["run_dir"] = str(run_dir)
    return row


def prepare(args: argparse.Namespace) -> tuple[Any, Criteria, list[RunSpec], str]:
    """Everything checked before a run starts: the scenario, its dispersions and criteria, every run's
    drawn scenario, and the output folder."""
    try:
        base = load_scenario(args.scenario, args.set)
    except ScenarioError as e:
        raise CampaignError(str(e)) from e
    merged = {**base.data, "plant": base.plant_params, **base.node_params}
    try:
        dispersions = parse_dispersions(base.data["dispersions"], merged)
        criteria = parse_criteria(base.data["criteria"])
    except (DispersionError, CriteriaError) as e:
        raise CampaignError(str(e)) from e
    sha = campaign_sha256(base.to_yaml() + json.dumps(sorted(args.set)), code_sha256())
    out = Path(args.out).resolve()
    seeds = range(args.first_seed, args.first_seed + args.runs)
    specs = []
    for seed in seeds:
        draws = draw(dispersions, merged, seed)
        sets = (*args.set, f"seed={seed}", *as_sets(draws))
        try:
            load_scenario(args.scenario, list(sets))
        except ScenarioError as e:
            raise CampaignError(f"run with seed {seed}: its drawn values are refused: {e}") from e
        specs.append(
            RunSpec(
                seed=seed,
                scenario=str(Path(args.scenario).resolve()),
                sets=tuple(sets),
                draws=draws,
                run_dir=str(out / "runs" / run_dir_name(seed)),
                campaign_sha256=sha,
                campaign_dir=str(out),
                python=sys.executable,
                cwd=str(Path.cwd()),
            )
        )
    return base, criteria, specs, sha


def check_folder(out: Path, sha: str, resume: bool) -> None:
    manifest = out / MANIFEST
    if manifest.is_file():
        try:
            old = json.loads(manifest.read_text())
        except json.JSONDecodeError:
            raise CampaignError(f"{manifest} is not a campaign manifest; choose another --out") from None
        code, old_code = code_sha256(), str(old.get("code_sha256"))
        if old.get("campaign_sha256") != sha and old.get("code_sha256") not in (None, code):
            raise CampaignError(
                f"{out} holds runs of other code (code hash {old_code[:12]}, now {code[:12]}): "
                "every run of a campaign runs one version; choose another --out"
            )
        if old.get("campaign_sha256") != sha:
            raise CampaignError(
                f"{out} holds runs of another campaign (scenario {old.get('scenario')!r}, hash "
                f"{str(old.get('campaign_sha256'))[:12]}; this one {sha[:12]}): choose another --out"
            )
        if not resume:
            raise CampaignError(f"{out} already holds this campaign: --resume to finish it, or another --out")
    elif out.exists() and any(out.iterdir()):
        raise CampaignError(f"{out} is not empty and holds no campaign: choose another --out")


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int) -> Iterator[Any]:
    from dask.distributed import Client, LocalCluster

    if scheduler:
        with Client(scheduler) as client:
            yield client
        return
    # The scheduler's HTTP server (health, metrics) listens on 127.0.0.1 like the cluster; when its
    # default port 8787 is taken it moves to a free one and says so: not a problem for a campaign.
    warnings.filterwarnings("ignore", message="Port 8787 is already in use")
    with (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            worker_dashboard_address=None,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)))


def write_tables(out: Path, rows: list[dict[str, Any]]) -> None:
    columns: list[str] = []
    for r in rows:
        columns += [k for k in r if k not in columns]
    with open(out / "campaign.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: json.dumps(v) if isinstance(v, (list, dict)) else v for k, v in r.items()})
    (out / "campaign_rows.json").write_text(json.dumps(rows, indent=2) + "\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sil campaign", description=__doc__.split("\n")[0])
    ap.add_argument("scenario")
    ap.add_argument("--runs", "--seeds", dest="runs", type=int, required=True, help="number of runs")
    ap.add_argument("--first-seed", type=int, default=1, help="seeds first..first+runs-1 (default 1)")
    ap.add_argument("--out", default="bags/campaign", help="campaign folder")
    ap.add_argument("--workers", type=int, default=None, help="local cluster workers (default: cores)")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS", help="a running Dask scheduler")
    ap.add_argument("--resume", action="store_true", help="finish a campaign in --out")
    ap.add_argument("--no-report", action="store_true", help="skip report/campaign.html")
    ap.add_argument("--set", action="append", metavar="KEY=VALUE", default=[])
    args = ap.parse_args(argv)
    try:
        if args.runs < 1 or (args.workers is not None and args.workers < 1) or args.first_seed < 0:
            raise CampaignError("--runs and --workers must be >= 1, --first-seed >= 0")
        if args.scheduler and args.workers is not None:
            raise CampaignError("--workers sizes the local cluster; a --scheduler cluster has its own")
        base, criteria, specs, sha = prepare(args)
        out = Path(args.out).resolve()
        check_folder(out, sha, args.resume)
        make_out_folder(out)
    except (CampaignError, OutFolderError) as e:
        print(f"sil campaign: {e}", file=sys.stderr)
        return 2
    (out / "runs").mkdir(exist_ok=True)
    (out / MANIFEST).write_text(
        json.dumps(
            {
                "scenario": base.name,
                "scenario_file": args.scenario,
                "campaign_sha256": sha,
                "code_sha256": code_sha256(),
                "sets": args.set,
                "dispersions": base.data["dispersions"],
                "criteria": base.data["criteria"],
            },
            indent=2,
        )
        + "\n"
    )
    (out / "scenario.yaml").write_text(base.to_yaml())
    marks: dict[int, dict[str, Any]] = {}
    todo = []
    for spec in specs:
        mark = finished_run(Path(spec.run_dir), sha)
        if mark is not None:
            marks[spec.seed] = mark
        else:
            todo.append(spec)
    workers = args.workers or default_workers()
    where = args.scheduler or f"a local Dask cluster of {workers} worker(s)"
    print(
        f"campaign: {len(specs)} runs of {args.scenario} ({len(marks)} already done), {len(todo)} on {where}",
        flush=True,
    )
    by_seed = {s.seed: s for s in specs}
    t0 = time.monotonic()
    if todo:
        from dask.distributed import as_completed

        with dask_client(args.scheduler, workers) as client:
            futures = [
                client.submit(run_one, s, key=f"sil-run-{sha[:12]}-{s.seed}", pure=False, retries=1)
                for s in todo
            ]
            for done, fut in enumerate(as_completed(futures), 1):
                mark = fut.result()
                marks[mark["seed"]] = mark
                row = row_of(mark, criteria, Path(by_seed[mark["seed"]].run_dir))
                _append_jsonl(out / ROWS, row)
                outcome = "ok" if row["criteria_met"] else "FAILED " + "; ".join(row["failed_checks"])
                print(
                    f"  [{done}/{len(todo)}] seed {row['seed']}: {row['exit_status']}, final error "
                    f"{row['pointing_error_final_deg']}, {outcome}",
                    flush=True,
                )
    wall = time.monotonic() - t0
    attempts = _attempts(out)
    rows = []
    for spec in specs:
        row = row_of(marks[spec.seed], criteria, Path(spec.run_dir))
        row["attempts"] = attempts.get(spec.seed, 0)
        rows.append(row)
    write_tables(out, rows)
    summaries = [marks[s.seed]["summary"] for s in specs]
    v = verdict(criteria, summaries)
    passed = v.passed if criteria.checks else all(s.get("exit_status") == "completed" for s in summaries)
    result = {
        "scenario": base.name,
        "campaign_sha256": sha,
        "runs": len(specs),
        "runs_this_session": len(todo),
        "wall_time_s": round(wall, 1),
        "runs_per_hour": round(3600.0 * len(todo) / wall, 2) if todo and wall > 0 else None,
        "workers": None if args.scheduler else workers,
        "criteria": [c.text for c in criteria.checks],
        "verdict": v.as_dict() | {"passed": passed},
        "percentiles": percentile_table(summaries),
        "dispersions": base.data["dispersions"],
    }
    (out / "campaign_summary.json").write_text(json.dumps(result, indent=2) + "\n")
    no_criteria = ("PASS" if passed else "FAIL") + " (no criteria: every run completed?)"
    print(f"campaign: {v.line() if criteria.checks else no_criteria}")
    if not args.no_report:
        from sil.campaign_report import write_report

        html = write_report(out, rows, result, criteria)
        print(f"campaign: report {html}")
    print(f"campaign: table {out / 'campaign.csv'}")
    return 0 if passed else 1
