"""The `sil` command."""

from __future__ import annotations

import argparse
import json
import sys


def _cmd_run(args: argparse.Namespace) -> int:
    from membrane_sil.scenario import ScenarioError, load_scenario

    try:
        scn = load_scenario(args.scenario, args.set or [])
        from ground_node.timeline import TimelineError, parse_timeline

        try:
            parse_timeline(scn.node_params["ground"]["timeline"])
        except TimelineError as e:
            raise ScenarioError(str(e)) from e
    except ScenarioError as e:
        print(f"sil run: invalid scenario: {e}", file=sys.stderr)
        return 2
    from membrane_sil.runner import run_scenario

    try:
        result = run_scenario(
            scn, args.out, domain_id=args.domain_id, progress=not args.quiet, report=not args.no_report
        )
    except FileExistsError as e:
        print(f"sil run: {e}", file=sys.stderr)
        return 2
    s = result.summary
    print(
        f"sil run: {s['exit_status']}: {s['sim_duration_s']:.1f} s simulated in {s['wall_time_s']:.1f} s "
        f"(RTF {s['real_time_factor']:.1f}x), lockstep misses {s['lockstep_misses']}, "
        f"final mode {s['final_mode']}"
    )
    print(f"  bag:     {s['bag']}")
    print(f"  summary: {result.out_dir / 'summary.json'}")
    print(f"  logs:    {result.out_dir / 'logs'}")
    if "report" in s:
        print(f"  report:  {s['report']}")
    for key in ("metrics_error", "report_error"):
        if key in s:
            print(f"sil run: WARNING: {key}: {s[key]}")
    if s["lockstep_misses"]:
        print(
            f"sil run: WARNING: {s['lockstep_misses']} lockstep misses (commands held); see logs/sim_node.log"
        )
    return result.exit_code


def _cmd_check(args: argparse.Namespace) -> int:
    from membrane_sil.scenario import ScenarioError, load_scenario

    try:
        scn = load_scenario(args.scenario, args.set or [])
    except ScenarioError as e:
        print(f"sil check: invalid scenario: {e}", file=sys.stderr)
        return 2
    print(json.dumps(scn.data, indent=2) if args.verbose else f"sil check: {args.scenario}: ok")
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from membrane_sil.report import make_report

    try:
        path = make_report(args.run_dir)
    except (FileNotFoundError, ValueError) as e:
        print(f"sil report: {e}", file=sys.stderr)
        return 2
    print(f"sil report: {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sil", description="membrane_sil software-in-the-loop runner")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario through the whole ROS graph and record a bag")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", required=True, help="output directory (bag, summary.json, logs, params)")
    run.add_argument(
        "--set", action="append", metavar="KEY=VALUE", help="override a scenario key (repeatable)"
    )
    run.add_argument(
        "--domain-id", type=int, default=None, help="ROS domain (default: a free one is reserved)"
    )
    run.add_argument("--quiet", action="store_true", help="no progress display")
    run.add_argument("--no-report", action="store_true", help="skip the plots and report.html")
    run.set_defaults(func=_cmd_run)
    check = sub.add_parser("check", help="validate a scenario without running it")
    check.add_argument("scenario")
    check.add_argument("--set", action="append", metavar="KEY=VALUE")
    check.add_argument("-v", "--verbose", action="store_true", help="print the merged scenario")
    check.set_defaults(func=_cmd_check)
    report = sub.add_parser("report", help="plots and report.html of a finished run directory")
    report.add_argument("run_dir", help="directory written by `sil run --out`")
    report.set_defaults(func=_cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
