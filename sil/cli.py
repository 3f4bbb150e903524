"""The `sil` command."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _cmd_run(args: argparse.Namespace) -> int:
    import time

    launched = time.monotonic()
    from sil.scenario import ScenarioError, load_scenario

    try:
        scn = load_scenario(
            args.scenario, args.set or []
        )  # every key of every section, before anything starts
    except ScenarioError as e:
        print(f"sil run: invalid scenario: {e}", file=sys.stderr)
        return 2
    from sil.live_view import LiveViewError, check_port_free

    if args.foxglove is not None:
        try:
            check_port_free(args.foxglove)
        except LiveViewError as e:
            print(f"sil run: --foxglove: {e}", file=sys.stderr)
            return 2
    from sil.out_folder import OutFolderError
    from sil.runner import EXIT_FAILED, run_scenario

    try:
        result = run_scenario(
            scn,
            args.out,
            domain_id=args.domain_id,
            progress=not args.quiet,
            report=not args.no_report,
            launched_monotonic=launched,
            foxglove_port=args.foxglove,
        )
    except (FileExistsError, LiveViewError, OutFolderError) as e:  # bad input: refused before any node starts
        print(f"sil run: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a full disk, a file that cannot be written: what was opened is closed
        print(f"sil run: the run failed: {e}", file=sys.stderr)
        return EXIT_FAILED
    s = result.summary
    print(
        f"sil run: {s['exit_status']}: {s['sim_duration_s']:.1f} s simulated in {s['wall_time_s']:.1f} s "
        f"(RTF {s['real_time_factor']:.1f}x), lockstep misses {s['lockstep_misses']}, "
        f"final mode {s['final_mode']}"
    )
    print(
        f"  wall:    start-up {s['wall_time_startup_s']:.1f} s, stepping {s['wall_time_s']:.1f} s, "
        f"teardown {s['wall_time_teardown_s']:.1f} s"
        + (f", report {s['wall_time_report_s']:.1f} s" if "wall_time_report_s" in s else "")
    )
    if s.get("exit_detail"):
        print(f"  why:     {s['exit_detail']}")
    print(f"  bag:     {s['bag']}")
    print(f"  summary: {result.out_dir / 'summary.json'}")
    print(f"  logs:    {result.out_dir / 'logs'}")
    if "live_view" in s:
        print(f"  live:    {s['live_view']['url']} ({s['live_view']['forwarded']} messages forwarded)")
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


def _foxglove_port(text: str) -> int:
    from sil.live_view import LiveViewError, parse_port

    try:
        return parse_port(text)
    except LiveViewError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _cmd_check(args: argparse.Namespace) -> int:
    from sil.scenario import ScenarioError, load_scenario

    try:
        scn = load_scenario(args.scenario, args.set or [])
    except ScenarioError as e:
        print(f"sil check: invalid scenario: {e}", file=sys.stderr)
        return 2
    print(json.dumps(scn.data, indent=2) if args.verbose else f"sil check: {args.scenario}: ok")
    return 0


def _recover_if_cut(bag: str, prog: str) -> None:
    """A bag whose recording was cut (the recorder killed) is rewritten up to its last complete chunk."""
    from sil.bag_recovery import needs_recovery, recover_bag

    if needs_recovery(Path(bag)):
        print(f"{prog}: {bag}: {recover_bag(bag).text()}", file=sys.stderr)


def _cmd_report(args: argparse.Namespace) -> int:
    from sil.bag import BagError
    from sil.report import make_report

    try:
        _recover_if_cut(str(Path(args.run_dir) / "bag"), "sil report")
        path = make_report(args.run_dir)
    except (FileNotFoundError, ValueError, BagError) as e:
        print(f"sil report: {e}", file=sys.stderr)
        return 2
    print(f"sil report: {path}")
    return 0


def _cmd_replay(args: argparse.Namespace) -> int:
    from sil.bag import BagError, bag_folder

    try:
        args.bag = str(bag_folder(args.bag))
        _recover_if_cut(args.bag, "sil replay")
    except BagError as e:
        print(f"sil replay: {e}", file=sys.stderr)
        return 2
    if args.acs:
        from sil.fsw_replay import replay_acs

        try:
            report = replay_acs(args.bag, args.set or [])
        except (ValueError, FileNotFoundError, RuntimeError) as e:  # BagError, ScenarioError: ValueErrors
            print(f"sil replay: {e}", file=sys.stderr)
            return 2
        print(report.text())
        if args.json:
            with open(args.json, "w") as f:
                json.dump(report.as_dict(), f, indent=2)
        return 0 if report.identical else 1
    from membrane_sil.ros_env import ensure_localhost_discovery
    from sil.replay import ReplayError, replay

    ensure_localhost_discovery()
    try:
        stats = replay(
            args.bag,
            args.rate,
            args.topics,
            args.clock,
            delay_s=args.delay,
            domain_id=args.domain_id,
            wait_subscribers_s=args.wait_subscribers,
        )
    except ReplayError as e:
        print(f"sil replay: {e}", file=sys.stderr)
        return 2
    print(
        f"sil replay: {stats.messages} messages, {stats.bag_span_s:.2f} s of bag in {stats.wall_s:.2f} s "
        f"(rate {args.rate:g}), max lag {stats.max_lag_s * 1e3:.1f} ms"
    )
    return 0


def _cmd_cmd(args: argparse.Namespace) -> int:
    from ground_node.timeline import TimelineError, request_from_entry

    entry: dict[str, object] = {"t": args.at, "mode": args.mode}
    if args.frame:
        target: dict[str, object] = {"frame": args.frame}
        if args.frame == "ground_point":
            if args.lat is None or args.lon is None:
                print("sil cmd: --frame ground_point needs --lat and --lon", file=sys.stderr)
                return 2
            target |= {"latitude_deg": args.lat, "longitude_deg": args.lon, "altitude_m": args.alt}
        else:
            if args.direction is None:
                print(f"sil cmd: --frame {args.frame} needs --direction X Y Z", file=sys.stderr)
                return 2
            target["direction"] = list(args.direction)
        entry["target"] = target
    try:
        req = request_from_entry(entry, 0, "command")  # same validation as the ground node's
    except TimelineError as e:
        print(f"sil cmd: not sent: {e}", file=sys.stderr)
        return 2
    from membrane_sil.ros_env import ensure_localhost_discovery
    from sil.command_client import CommandError, send_command

    ensure_localhost_discovery()
    try:
        result = send_command(req, args.domain_id, args.timeout)
    except CommandError as e:
        print(f"sil cmd: {e}", file=sys.stderr)
        return 2
    if not result.sent:
        print(f"sil cmd: {result.reason}")
        return 1
    a = result.ack
    verdict = "accepted" if a.accepted else "REJECTED"
    print(f"sil cmd: command {result.command_id} {verdict} by the ACS: {a.reason}")
    return 0 if a.accepted else 1


def _cmd_bench(args: argparse.Namespace) -> int:
    rest = list(args.rest)
    if args.what == "graph":
        from sil.bench import graph

        return graph(rest)
    if args.what == "plant":
        from sil.bench_plant import main as plant_bench

        return int(plant_bench(rest))
    from sil.bench_acs import main as acs_bench

    return int(acs_bench(rest))


def _cmd_validate(args: argparse.Namespace) -> int:
    from sil.validation import main as validate

    return int(validate(list(args.rest)))


def _cmd_campaign(args: argparse.Namespace) -> int:
    from sil.campaign import main as campaign

    return campaign(list(args.rest))


def _cmd_faults(args: argparse.Namespace) -> int:
    from sil.faults import main as faults

    return faults(list(args.rest))


def build_parser() -> argparse.ArgumentParser:
    from sil.live_view import DEFAULT_PORT  # (socket only: foxglove itself is imported by a run that serves)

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
    run.add_argument(
        "--foxglove",
        nargs="?",
        const=DEFAULT_PORT,
        type=_foxglove_port,
        metavar="PORT",
        help="serve every topic live to Foxglove on ws://127.0.0.1:PORT (default 8765; docs/live_view.md)",
    )
    run.set_defaults(func=_cmd_run)
    check = sub.add_parser("check", help="validate a scenario without running it")
    check.add_argument("scenario")
    check.add_argument("--set", action="append", metavar="KEY=VALUE")
    check.add_argument("-v", "--verbose", action="store_true", help="print the merged scenario")
    check.set_defaults(func=_cmd_check)
    rep = sub.add_parser("replay", help="republish a bag at its recorded timing, or re-run the ACS on it")
    rep.add_argument("bag", help="a run folder or its bag folder (DIR or DIR/bag)")
    rep.add_argument("--rate", type=float, default=1.0, help="speed factor (default 1.0)")
    rep.add_argument("--topics", nargs="+", help="only these topics")
    rep.add_argument("--clock", action="store_true", help="also publish /clock from the bag stamps")
    rep.add_argument("--domain-id", type=int, default=None, help="ROS domain (default: ROS_DOMAIN_ID or 0)")
    rep.add_argument("--delay", type=float, default=0.5, help="seconds to wait before the first message")
    rep.add_argument(
        "--wait-subscribers",
        type=float,
        default=0.0,
        metavar="S",
        help="wait up to S seconds until every replayed topic has a subscriber",
    )
    rep.add_argument("--acs", action="store_true", help="re-run the flight software open-loop and compare")
    rep.add_argument(
        "--set", action="append", metavar="acs.KEY=VALUE", help="with --acs: change an ACS parameter"
    )
    rep.add_argument("--json", metavar="FILE", help="with --acs: write the comparison as JSON")
    rep.set_defaults(func=_cmd_replay)
    cmd = sub.add_parser("cmd", help="send a mode command to a running graph (through ground_node)")
    cmd.add_argument("mode", choices=["safe", "nominal", "maneuver", "SAFE", "NOMINAL", "MANEUVER"])
    cmd.add_argument(
        "--frame", choices=["eci", "orbit", "lvlh", "ground_point"], help="MANEUVER target frame"
    )
    cmd.add_argument("--direction", type=float, nargs=3, metavar=("X", "Y", "Z"), help="unit target vector")
    cmd.add_argument("--lat", type=float, help="ground point latitude, deg")
    cmd.add_argument("--lon", type=float, help="ground point longitude, deg")
    cmd.add_argument("--alt", type=float, default=0.0, help="ground point altitude, m")
    cmd.add_argument("--at", type=float, default=0.0, help="execute at this sim time, s (0: at once)")
    cmd.add_argument("--domain-id", type=int, required=True, help="ROS domain of the running graph")
    cmd.add_argument("--timeout", type=float, default=10.0, help="wall seconds to wait for the answer")
    cmd.set_defaults(func=_cmd_cmd)
    bench = sub.add_parser("bench", help="benchmarks that print figures: graph, plant, acs (--json FILE)")
    bench.add_argument("what", choices=["graph", "plant", "acs"])
    bench.add_argument("rest", nargs=argparse.REMAINDER, help="options of that benchmark (--help)")
    bench.set_defaults(func=_cmd_bench)
    val = sub.add_parser("validate", help="the plant against the thesis's validation targets (V1-V40)")
    val.add_argument("rest", nargs=argparse.REMAINDER, help="[--cases V1,V2,...] [--json FILE] [--quick]")
    val.set_defaults(func=_cmd_validate)
    camp = sub.add_parser("campaign", help="dispersed Monte Carlo on Dask: N runs, criteria, verdict, report")
    camp.add_argument(
        "rest",
        nargs=argparse.REMAINDER,
        help="SCENARIO --runs N [--out DIR] [--workers W | --scheduler A] ...",
    )
    camp.set_defaults(func=_cmd_campaign)
    faults = sub.add_parser("faults", help="the fault matrix: run the fault scenarios, tabulate detection")
    faults.add_argument(
        "rest", nargs=argparse.REMAINDER, help="[SCENARIO ...] --out DIR [--reuse] [--doc FILE]"
    )
    faults.set_defaults(func=_cmd_faults)
    report = sub.add_parser("report", help="plots and report.html of a finished run directory")
    report.add_argument("run_dir", help="directory written by `sil run --out`")
    report.set_defaults(func=_cmd_report)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["validate"]:  # argparse.REMAINDER drops leading options (`sil validate --json F`)
        return int(_cmd_validate(argparse.Namespace(rest=argv[1:])))
    if argv[:1] == ["faults"]:  # the same (`sil faults --out DIR`)
        return int(_cmd_faults(argparse.Namespace(rest=argv[1:])))
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
