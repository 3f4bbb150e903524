"""`sil run`: start the four node processes in their own ROS domain, record every topic,
show progress, stop cleanly, and write summary.json.

Exit codes: 0 completed; 1 the run failed (start-up timeout, node crash, plant error);
130 interrupted by SIGINT/SIGTERM. (2, a bad scenario, is raised before anything starts.)
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from membrane_sil import params as P
from membrane_sil.commands import MODE_NAMES
from membrane_sil.ros_env import ensure_localhost_discovery, graph_environment
from membrane_sil.topics import ACS, GRAPH_NODES, GROUND, RECORDER, SENSORS, SIM
from sil.cpu_affinity import (
    chain_policy_batch,
    child_setup,
    node_cores,
    off_chain_cores,
    pipelined_recorder_batch,
    reserve_chain_core,
)
from sil.out_folder import make_out_folder
from sil.process_faults import ProcessFaultInjector, hold_steps, parse_process_faults
from sil.scenario import Scenario

if TYPE_CHECKING:
    from sil.live_view import LiveView

NODE_MODULES = {SIM: "sim_node", SENSORS: "sensors_node", ACS: "acs_node", GROUND: "ground_node"}  # python -m
EXIT_OK, EXIT_FAILED, EXIT_INTERRUPTED = 0, 1, 130
ACS_WAIT_S = 5.0  # wall s after sim_node's final diagnostics for acs_node's last outputs
STOP_GRACE_S = 20.0  # wall s between SIGINT and SIGKILL (sim_node's final acks take up to 5 s + linger)
VEHICLE_FILE = "vehicle.yaml"  # out_dir/params/: the run's flight configuration (acs_node's knowledge)


@dataclass
class RunResult:
    exit_code: int
    summary: dict[str, Any]
    out_dir: Path
    node_exit_codes: dict[str, int | None] = field(default_factory=dict)


def node_parameters(scn: Scenario, out_dir: Path, active: list[str]) -> dict[str, dict[str, Any]]:
    """The ROS parameters of every node for this run (written to out_dir/params/)."""
    d = scn.data
    common: dict[str, Any] = {"graph_nodes": active}
    return {
        SIM: common
        | {
            "exit_on_completion": False,  # the runner stops the graph once the final state is recorded
            "plant_model": d["plant_model"],
            "plant_file": str(out_dir / "params" / "plant.yaml"),
            "duration_s": d["duration_s"],
            "lockstep": d["lockstep"],
            "outputs": d["outputs"],
            "orbit": d["orbit"],
            "initial": d["initial"],
            "environment": d["environment"],
            "actuator_faults": d["actuator_faults"],
            # where it stops itself for `sil run` to inject a process fault (sil/process_faults.py)
            "hold_steps": hold_steps(parse_process_faults(d["process_faults"]), d["lockstep"]["period_s"]),
        },
        SENSORS: common | scn.node_params["sensors"] | {"seed": scn.seed},
        ACS: common
        | scn.node_params["acs"]
        # the on-board clock: period of the control step, and UTC at t = 0 (synchronised to GPS time)
        | {"period_s": d["lockstep"]["period_s"], "epoch_utc": d["environment"]["epoch_utc"]}
        # ... and when its commands act (the lockstep's actuation delay: FDIR and the magnetometer
        # compensation compare with the command in force, not the newest)
        | {"actuation_delay_steps": d["lockstep"]["actuation_delay_steps"]}
        # tool outputs (/tf eci -> body_estimated, /acs/target_pose), off the control path
        | {"viz_period_s": d["outputs"]["viz_period_s"]}
        # its own knowledge of the vehicle: the flight configuration with the scenario's knowledge errors
        # (sil/knowledge.py), never the plant's parameter file
        | {"vehicle_file": str(out_dir / "params" / VEHICLE_FILE)},
        GROUND: common
        | scn.node_params["ground"]
        | {"telemetry_log": str(out_dir / "ground_telemetry.jsonl")},
    }


def write_node_parameters(scn: Scenario, out_dir: Path, active: list[str]) -> dict[str, dict[str, Any]]:
    """out_dir/params/: the plant parameter file (the truth), the flight configuration (the flight
    software's knowledge, `VEHICLE_FILE`) and every node's ROS parameter file of this run."""
    import yaml

    from sil.knowledge import vehicle_yaml

    params_dir = out_dir / "params"
    params_dir.mkdir(parents=True, exist_ok=True)
    with open(params_dir / "plant.yaml", "w") as f:
        yaml.safe_dump(scn.plant_params, f, sort_keys=False)
    (params_dir / VEHICLE_FILE).write_text(vehicle_yaml(scn.data["knowledge"]))
    configs = node_parameters(scn, out_dir, active)
    for node, cfg in configs.items():
        P.write_ros_params(params_dir / f"{node}.yaml", node, cfg)
    return configs


def flight_configuration_sha256(out_dir: Path) -> str:
    """SHA-256 of the bytes of the run's flight configuration (out_dir/params/vehicle.yaml)."""
    return hashlib.sha256((out_dir / "params" / VEHICLE_FILE).read_bytes()).hexdigest()


@contextlib.contextmanager
def allocated_domain(domain_id: int | None) -> Iterator[int]:
    """A ROS domain for this run: the given one, or a free one reserved machine-wide."""
    if domain_id is not None:
        yield domain_id
        return
    from membrane_sil.ros_env import reserve_domain

    with reserve_domain() as did:
        yield int(did)


class _Progress:
    def __init__(self, stream: TextIO, total_s: float, enabled: bool) -> None:
        self.stream, self.total_s, self.enabled = stream, total_s, enabled
        self.tty = enabled and stream.isatty()
        self.last_print = 0.0
        self.last_fraction = -1.0

    def update(self, sim_s: float, wall_s: float, mode: str, misses: str) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        rtf = sim_s / wall_s if wall_s > 0 else 0.0
        line = (
            f"t = {sim_s:8.1f} / {self.total_s:.0f} s   RTF {rtf:6.1f}x   "
            f"mode {mode:<8}   lockstep misses {misses}"
        )
        if self.tty:
            if now - self.last_print > 0.25:
                self.stream.write("\r" + line)
                self.stream.flush()
                self.last_print = now
        else:
            fraction = sim_s / self.total_s if self.total_s else 1.0
            if fraction - self.last_fraction >= 0.1 or now - self.last_print > 30.0:
                self.stream.write(line + "\n")
                self.stream.flush()
                self.last_print, self.last_fraction = now, fraction

    def done(self) -> None:
        if self.tty:
            self.stream.write("\n")


def run_scenario(
    scn: Scenario,
    out_dir: str | Path,
    domain_id: int | None = None,
    progress: bool = True,
    stream: TextIO | None = None,
    report: bool = True,
    launched_monotonic: float | None = None,
    foxglove_port: int | None = None,
) -> RunResult:
    """`launched_monotonic`: when the user's command started (time.monotonic), so that the summary's
    start-up time includes loading the scenario; default: now. `foxglove_port`: serve every topic
    live on ws://127.0.0.1:PORT (sil/live_view.py; LiveViewError if the port cannot be bound).
    `stream`: where the domain line and progress go; default: sys.stderr at the time of the call."""
    stream = sys.stderr if stream is None else stream
    ensure_localhost_discovery()
    out = make_out_folder(out_dir)  # OutFolderError, naming the folder, if it cannot be made
    bag_path = out / "bag"
    if bag_path.exists():
        raise FileExistsError(f"{bag_path} already exists; choose an empty --out directory")
    (out / "logs").mkdir(exist_ok=True)
    active = [*GRAPH_NODES, RECORDER]
    params_dir = out / "params"
    configs = write_node_parameters(scn, out, active)
    (out / "scenario.yaml").write_text(scn.to_yaml())
    from sil.code_version import code_sha256

    code_version = code_sha256()  # as sil campaign identifies the code; hashed before it runs

    stop = {"signal": 0}

    def _on_signal(signum: int, _frame: Any) -> None:
        stop["signal"] = signum

    wall0 = time.monotonic()
    launched = wall0 if launched_monotonic is None else launched_monotonic
    placement = str(scn.data["lockstep"]["cpu_affinity"])
    pipelined = int(scn.data["lockstep"]["actuation_delay_steps"]) > 0
    all_cores = set(os.sched_getaffinity(0))
    with (
        _caller_process_kept(_on_signal),
        allocated_domain(domain_id) as did,
        reserve_chain_core(placement) as chain_core,
    ):
        # at once, before the graph starts: a user attaches tools (an echo, Foxglove, a recorder) by
        # pasting it; extra subscribers never slow or stop the run (docs/frames.md, "Attaching tools")
        stream.write(f"export ROS_DOMAIN_ID={did} ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST  # this run\n")
        stream.flush()
        if chain_core is not None:  # the recorder (this process's threads, created below) off the chain
            os.sched_setaffinity(0, off_chain_cores(chain_core, all_cores))
        if pipelined_recorder_batch(chain_core, pipelined):  # inherited by the threads created below
            os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))
        from sil.bag import BagWriter, make_typestore
        from sil.recorder import Recorder

        typestore = make_typestore()  # one for the live view's schemas and the bag's
        with contextlib.ExitStack() as opened:  # closed here if the bag or the recorder cannot start
            # after the affinity above: the server's threads stay off the lockstep core too
            live = _start_live_view(foxglove_port, scn.name, stream, typestore)
            if live is not None:
                opened.callback(live.close)
            writer = BagWriter(bag_path, typestore=typestore)
            opened.callback(writer.close)
            writer.set_metadata("sil.scenario", scn.to_yaml())
            for node in configs:
                writer.set_metadata(f"membrane_sil.params.{node}", (params_dir / f"{node}.yaml").read_text())
            recorder = Recorder(writer, did, int(scn.data["record"]["truth_decimation"]), live)
            opened.pop_all()  # started: the `finally` below closes them (recorder.close closes the bag)
        env = graph_environment(did)
        procs: dict[str, subprocess.Popen[bytes]] = {}
        logs: dict[str, Any] = {}
        injector: ProcessFaultInjector | None = None
        try:
            for node, module in NODE_MODULES.items():
                logs[node] = open(out / "logs" / f"{node}.log", "wb")
                procs[node] = subprocess.Popen(
                    [
                        sys.executable,
                        "-m",
                        module,
                        "--ros-args",
                        "--params-file",
                        str(params_dir / f"{node}.yaml"),
                    ],
                    env=env,
                    stdout=logs[node],
                    stderr=subprocess.STDOUT,
                    stdin=subprocess.DEVNULL,
                    start_new_session=True,  # a terminal's Ctrl-C reaches sil only; sil stops the nodes
                    preexec_fn=child_setup(
                        node_cores(node, chain_core, all_cores, pipelined),
                        chain_policy_batch(node, chain_core, pipelined),
                    ),
                )
            injector = ProcessFaultInjector(
                parse_process_faults(scn.data["process_faults"]),
                {n: p.pid for n, p in procs.items()},
                float(scn.data["lockstep"]["period_s"]),
                lambda step: recorder.step_complete(step, _command_per_state(scn, recorder)),
            )
            status, crashed = _monitor(scn, procs, recorder, stop, progress, stream, wall0, injector)
        finally:
            if injector is not None:
                injector.resume_all()  # a stopped node must be able to take its SIGINT
            codes, usage = _stop_all(procs)
            for f in logs.values():
                f.close()
            recorder.close()
            if live is not None:
                live.close()
    import resource

    own = resource.getrusage(resource.RUSAGE_SELF)
    usage["sil (recorder)"] = {
        "cpu_s": round(own.ru_utime + own.ru_stime, 3),
        "max_rss_mb": round(own.ru_maxrss / 1024, 1),
    }
    diag = recorder.sim_diagnostics
    if stop["signal"]:
        exit_status, code = "interrupted", EXIT_INTERRUPTED
    elif crashed:
        exit_status, code = f"node_crashed: {crashed}", EXIT_FAILED
    else:
        exit_status = diag.get("exit_status", status)
        code = EXIT_OK if exit_status == "completed" and all(c == 0 for c in codes.values()) else EXIT_FAILED
        if exit_status == "completed" and code != EXIT_OK:
            exit_status = "completed_with_node_errors"
        elif (
            exit_status == "completed"
            and scn.data["lockstep"]["mode"] == "lockstep"
            and int(diag.get("lockstep_misses", 0)) > 0
        ):  # steps ran on a held command: not the deterministic run that was asked for
            exit_status, code = "completed_with_lockstep_misses", EXIT_FAILED
    final_status = recorder.status
    summary = {
        "scenario": scn.name,
        "scenario_file": scn.source,
        "seed": scn.seed,
        "plant_model": scn.data["plant_model"],
        # what the flight software knew of the vehicle: SHA-256 of the run's params/vehicle.yaml bytes
        "flight_configuration_sha256": flight_configuration_sha256(out),
        "code_sha256": code_version,
        "lockstep_mode": scn.data["lockstep"]["mode"],
        "period_s": scn.data["lockstep"]["period_s"],
        "sim_duration_s": float(diag.get("sim_time_s", 0.0)),
        "wall_time_s": float(diag.get("wall_time_s", 0.0)),
        "wall_time_total_s": 0.0,  # set below, once the metrics are in
        "real_time_factor": float(diag.get("real_time_factor", 0.0)),
        "lockstep_misses": int(diag.get("lockstep_misses", 0)),
        "lockstep_missed_steps": [int(s) for s in str(diag.get("missed_steps", "")).split(",") if s],
        "process_faults_injected": injector.injected if injector is not None else [],
        "sim_wall_plant_s": float(diag.get("wall_plant_s", 0.0)),
        "sim_wall_waiting_for_command_s": float(diag.get("wall_waiting_s", 0.0)),
        "rejected_actuator_commands": int(diag.get("rejected_commands", 0)),
        "exit_status": exit_status,
        "exit_detail": diag.get("exit_detail", ""),
        "final_mode": MODE_NAMES.get(final_status.mode, str(final_status.mode)) if final_status else "none",
        "mode_changes": int(final_status.mode_changes) if final_status else 0,
        "fdir_events": int(final_status.fdir_events) if final_status else 0,
        "estimator_reacquisitions": int(final_status.estimator_reacquisitions) if final_status else 0,
        "domain_id": did,
        "node_exit_codes": codes,
        "node_resources": usage,
        "bag": str(bag_path),
        "message_counts": dict(writer.counts),
        "recorder_error": recorder.error,
    }
    if live is not None:
        summary["live_view"] = {"url": live.url, "forwarded": live.forwarded, "errors": live.errors}
        if live.last_error:
            summary["live_view"]["last_error"] = live.last_error
    summary |= _truth_metrics(scn, bag_path)
    summary |= _wall_split(launched, recorder.first_state_monotonic, summary["wall_time_s"])
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if report:
        t_report = time.monotonic()
        try:
            from sil.report import make_report

            summary["report"] = str(make_report(out))
        except Exception as e:  # a failed plot must not lose the run's results
            summary["report_error"] = f"{type(e).__name__}: {e}"
        summary["wall_time_report_s"] = round(time.monotonic() - t_report, 3)
        (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return RunResult(code, summary, out, codes)


@contextlib.contextmanager
def _caller_process_kept(on_signal: Callable[[int, Any], None]) -> Iterator[None]:
    """SIGINT/SIGTERM to `on_signal` for the run; the caller's handlers, CPU affinity and scheduling
    policy (the run moves this process off the chain's core, and under SCHED_BATCH when pipelined)
    restored whatever ends the run, an exception included (a busy live-view port: LiveViewError)."""
    cores = os.sched_getaffinity(0)
    policy, param = os.sched_getscheduler(0), os.sched_getparam(0)
    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        os.sched_setaffinity(0, cores)
        if os.sched_getscheduler(0) != policy:
            os.sched_setscheduler(0, policy, param)


def _start_live_view(port: int | None, name: str, stream: TextIO, typestore: Any) -> LiveView | None:
    """The Foxglove server of `sil run --foxglove PORT` (None without it), started before any node
    and before the bag is opened (LiveViewError if the port cannot be bound)."""
    if port is None:
        return None
    from sil.live_view import LiveView

    live = LiveView(port, typestore, name=f"membrane_sil: {name}")
    stream.write(f"sil run: live view on {live.url} (Foxglove: Open connection, Foxglove WebSocket)\n")
    stream.flush()
    return live


def _wall_split(launched: float, first_state: float | None, stepping_s: float) -> dict[str, float]:
    """Where the wall time of a run went: start-up (command start to the first state: scenario, node
    processes, plant and flight-software construction, discovery), stepping (sim_node's own
    wall_time_s), teardown (last step to the metrics written: final acks, stopping the nodes, closing
    the bag, the metrics). The report comes after, in wall_time_report_s."""
    now = time.monotonic()
    startup = (first_state - launched) if first_state is not None else now - launched
    return {
        "wall_time_total_s": round(now - launched, 3),
        "wall_time_startup_s": round(startup, 3),
        "wall_time_teardown_s": round(max(0.0, now - launched - startup - stepping_s), 3),
    }


def _truth_metrics(scn: Scenario, bag: Path) -> dict[str, Any]:
    """The convergence metrics, computed from the recorded truth (not from what the ACS believes)."""
    from sil import analysis

    limits = scn.node_params["acs"]["limits"]
    try:
        data = analysis.load_run(bag)
        return analysis.metrics(
            data,
            float(scn.data["metrics"]["convergence_threshold_deg"]),
            float(limits["mtq_dipole_am2"]),
            float(limits["loop_current_a"]),
        )
    except Exception as e:
        return {"metrics_error": f"{type(e).__name__}: {e}"}


def _monitor(
    scn: Scenario,
    procs: dict[str, subprocess.Popen[bytes]],
    recorder: Any,
    stop: dict[str, int],
    progress: bool,
    stream: TextIO,
    wall0: float,
    injector: ProcessFaultInjector | None = None,
) -> tuple[str, str]:
    """Wait for the sim to finish (or a crash, or a signal). Returns (status, crashed node)."""
    bar = _Progress(stream, scn.duration_s, progress)
    stepping_since: float | None = None
    while True:
        if stop["signal"]:
            bar.done()
            return "interrupted", ""
        for node, p in procs.items():
            rc = _reap(p)
            if rc is not None and node != SIM:
                bar.done()
                return "node_crashed", f"{node} {_exit_text(rc)} (see logs/{node}.log)"
        sim_rc = _reap(procs[SIM])
        sim_s = recorder.clock_ns * 1e-9
        if injector is not None:
            injector.poll()
        if sim_s > 0 and stepping_since is None:
            stepping_since = time.monotonic()
        status = recorder.status
        mode = MODE_NAMES.get(status.mode, "?") if status is not None else "-"
        wall = time.monotonic() - (stepping_since or wall0)
        bar.update(sim_s, wall, mode, recorder.sim_diagnostics.get("lockstep_misses", "0"))
        if recorder.sim_final.is_set():
            _wait_for(lambda: recorder.acs_output_complete(_command_per_state(scn, recorder)), ACS_WAIT_S)
            bar.done()
            return recorder.sim_diagnostics.get("exit_status", "unknown"), ""
        if sim_rc is not None:
            recorder.sim_final.wait(timeout=5.0)
            _wait_for(lambda: recorder.acs_output_complete(_command_per_state(scn, recorder)), ACS_WAIT_S)
            bar.done()
            if sim_rc != 0:
                return "sim_failed", f"sim_node {_exit_text(sim_rc)} (see logs/sim_node.log)"
            return recorder.sim_diagnostics.get("exit_status", f"sim_node exit {sim_rc}"), ""
        # A process fault lands while sim_node holds at its step, so the 50 ms poll costs a hold at most
        # 50 ms of wall time and never moves the step (polling at 2 ms until the last fault was in took
        # 4-12 % of a core here for the whole run before it); while a stalled node waits for its
        # SIGCONT, 2 ms keeps the stall's wall duration to within 2 ms.
        time.sleep(0.002 if injector is not None and injector.stopped else 0.05)


def _exit_text(rc: int) -> str:
    if rc < 0:
        with contextlib.suppress(ValueError):
            return f"killed by {signal.Signals(-rc).name}"
    return f"exited with {rc}"


def _command_per_state(scn: Scenario, recorder: Any) -> bool:
    """Lockstep without a miss: every published state has its command (the last one included)."""
    misses = recorder.sim_diagnostics.get("lockstep_misses", "0")
    return bool(scn.data["lockstep"]["mode"] == "lockstep" and misses == "0")


def _wait_for(condition: Callable[[], bool], timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


_USAGE: dict[int, dict[str, float]] = {}


def _reap(p: subprocess.Popen[bytes], block: bool = False) -> int | None:
    """Popen.poll() that also keeps the child's resource use (CPU time, peak RSS)."""
    if p.returncode is not None:
        return p.returncode
    try:
        pid, status, ru = os.wait4(p.pid, 0 if block else os.WNOHANG)
    except ChildProcessError:
        return p.poll()
    if pid:
        p.returncode = os.waitstatus_to_exitcode(status)
        _USAGE[p.pid] = {
            "cpu_s": round(ru.ru_utime + ru.ru_stime, 3),
            "max_rss_mb": round(ru.ru_maxrss / 1024, 1),
        }
    return p.returncode


def _stop_all(
    procs: dict[str, subprocess.Popen[bytes]],
) -> tuple[dict[str, int | None], dict[str, dict[str, float]]]:
    """SIGINT every node, wait (then SIGKILL), and collect exit codes and resource use."""
    for p in procs.values():
        if _reap(p) is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(p.pid, signal.SIGINT)
    deadline = time.monotonic() + STOP_GRACE_S
    for p in procs.values():
        while _reap(p) is None:
            if time.monotonic() > deadline:
                p.kill()
                _reap(p, block=True)
                break
            time.sleep(0.02)
    codes = {node: p.returncode for node, p in procs.items()}
    usage = {node: _USAGE.pop(p.pid) for node, p in procs.items() if p.pid in _USAGE}
    return codes, usage
