"""sim_node: thin rclpy adapter around the plant and the lockstep stepper.

It is the graph's only clock. Per control step k it publishes /truth/state(k) (stamped t_k; /clock = t_k
too while a tool reads it), waits (lockstep mode) for /acs/actuator_cmd stamped k - d, and integrates to
k+1 (d = `lockstep.actuation_delay_steps`: 0, the serial chain; 1, pipelined: the plant integrates
[t_k, t_k+1] with the command of step k-1 while sensors and ACS work on step k; the first d steps
hold zero actuation). A command that does not arrive within `lockstep.timeout_s` is a counted, logged miss
(the last command is held). In free mode it paces t_k against the wall clock at
`lockstep.real_time_factor` and applies the newest command it has.

At each step of `hold_steps` (written by `sil run` from the scenario's process faults) it stops its own
process (SIGSTOP) before that step's state goes out; `sil run` injects the faults due there and
continues it (sil/process_faults.py), so a process fault lands at an exact step.
"""

from __future__ import annotations

import array
import math
import os
import signal
import time
from typing import Any

import numpy as np
from rclpy.duration import Duration

from membrane_sil import astro as sun
from membrane_sil import cdr, membrane_layout, rosnode, simtime
from membrane_sil import viz_msgs as viz
from membrane_sil.msg_layouts import TRUTH_STATE
from membrane_sil.params import load_yaml
from membrane_sil.topics import GRAPH_NODES, SIM
from sim_node.actuator_faults import ActuatorFaults, parse_actuator_faults
from sim_node.plant_factory import make_plant
from sim_node.plant_interface import PlantStateError, PlantTruth
from sim_node.stepper import Stepper

EXIT_OK, EXIT_STARTUP, EXIT_PLANT = 0, 2, 3
ACK_BUDGET_S = 5.0  # wall s for the final samples to be acknowledged by every reader


def _doubles(a: np.ndarray) -> array.array:
    out = array.array("d")
    out.frombytes(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return out


_NO_MEMBRANE = np.zeros(0)


class SimNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        from rosgraph_msgs.msg import Clock

        self.node, self.cfg, self.stop = node, cfg, stop
        self.log = node.get_logger()
        lock = cfg["lockstep"]
        self.mode = lock["mode"]
        self.timeout_s = float(lock["timeout_s"])
        self.max_consecutive_misses = int(lock["max_consecutive_misses"])
        self.rtf = float(lock["real_time_factor"])
        self.max_speed = float(lock["max_speed"])
        self.delay_steps = int(lock.get("actuation_delay_steps", 0))
        self.startup_timeout_s = float(lock["startup_timeout_s"])
        self.period_ns = simtime.period_ns(float(lock["period_s"]))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.exit_on_completion = bool(cfg.get("exit_on_completion", True))
        self.hold_steps = {int(k) for k in cfg.get("hold_steps", [])}
        env = cfg["environment"]
        self.epoch_jd = sun.parse_epoch(str(env["epoch_utc"]))
        self.shadow_radius_m = float(env["shadow_earth_radius_m"])
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(
            node,
            [
                "/clock",
                "/truth/state",
                "/truth/membrane_reference",
                "/sim/diagnostics",
                "/diagnostics",
                "/tf",
                "/truth/membrane_cloud",
                "/truth/sun_pose",
            ],
        )
        outputs = cfg["outputs"]
        self.membrane_every = simtime.every_steps(float(outputs["membrane_period_s"]), self.period_ns)
        self.viz_every = simtime.every_steps(float(outputs["viz_period_s"]), self.period_ns)
        self.pending: dict[int, Any] = {}
        rosnode.subscribe(node, "/acs/actuator_cmd", self._on_command)
        self.ready: set[str] = set()
        from membrane_sil_interfaces.msg import NodeReady

        node.create_subscription(NodeReady, rosnode.READY_TOPIC, self._on_ready, rosnode.READY_QOS)
        self._clock_msg = Clock()
        self._clock_pub = self.endpoints.pubs["/clock"]
        from geometry_msgs.msg import PoseStamped, TransformStamped
        from sensor_msgs.msg import PointCloud2
        from tf2_msgs.msg import TFMessage

        self._tf_msg = TFMessage(transforms=[TransformStamped()])
        self._sun_pose, self._cloud = PoseStamped(), PointCloud2()
        self.exit_status = "running"
        self.exit_detail = ""  # why the run ended, where the status alone does not say
        self.wall_start = 0.0
        self.wall_end = 0.0  # when stepping ended (0: still stepping)
        self.wall_plant_s = 0.0  # wall time inside the plant's advance (the graph's critical path ...)
        self.wall_waiting_s = 0.0  # ... and waiting for the ACS command of the step (sensors + ACS + DDS)
        # the plant last (1-2 s: numba code from the cache, the equilibrium): the other nodes discover
        # this one's endpoints meanwhile
        plant_params = load_yaml(cfg["plant_file"])
        t_plant = time.monotonic()
        plant = make_plant(
            cfg["plant_model"],
            plant_params,
            cfg["orbit"],
            cfg["initial"],
            cfg["environment"],
            float(cfg["duration_s"]),
        )
        warm_up = getattr(plant, "warm_up", None)
        if warm_up is not None:
            warm_up()  # compile before the graph starts, so that the run's wall time is the run's
        self.plant_build_s = time.monotonic() - t_plant
        faults = ActuatorFaults(parse_actuator_faults(cfg.get("actuator_faults", [])))
        self.stepper = Stepper(plant, self.period_ns * 1e-9, float(cfg["duration_s"]), faults)

    def _on_command(self, msg: Any) -> None:
        if msg.step >= self.stepper.step - self.delay_steps:
            self.pending[int(msg.step)] = msg
        else:
            self.log.warning(
                f"late actuator command for step {msg.step} (now at {self.stepper.step}); ignored"
            )

    def _on_ready(self, msg: Any) -> None:
        self.ready.add(msg.node_name)

    # -- start-up -------------------------------------------------------------------------
    def _missing(self) -> list[str]:
        want = [n for n in self.active_nodes if n != SIM]
        missing = [f"node {n}" for n in want if n not in self.ready]
        return missing + self.endpoints.matched(self.active_nodes)

    def wait_for_graph(self) -> bool:
        ok = rosnode.wait_until(self.executor, self.stop, lambda: not self._missing(), self.startup_timeout_s)
        if not ok and not self.stop.stop:
            self.log.error(
                f"start-up timeout after {self.startup_timeout_s:.0f} s; missing: {self._missing()}"
            )
        return ok

    def foreign_endpoints(self) -> list[str]:
        """Publishers beyond this graph's on its topics: another graph shares the domain (its nodes
        would answer our steps). Checked before the first step and once per sim second."""
        return rosnode.foreign_publishers(self.node, self.active_nodes)

    def _refuse_foreign_graph(self) -> bool:
        """Checked before the first step and once per sim second (discovery can lag by ~2 s)."""
        foreign = self.foreign_endpoints()
        if not foreign:
            return False
        domain = os.environ.get("ROS_DOMAIN_ID", "0")
        self.log.error(f"ROS domain {domain} is shared with another graph, refusing to run: {foreign}")
        self.exit_status = "foreign_graph_in_domain"
        self.exit_detail = f"ROS domain {domain}: " + "; ".join(foreign)
        self.publish_diagnostics(final=True)
        return True

    # -- publishing -------------------------------------------------------------------------
    def publish_state(self, truth: PlantTruth) -> None:
        t_ns = self.stepper.step * self.period_ns
        q = truth.hub_attitude_eci
        sun_eci = sun.sun_direction_eci(self.epoch_jd + t_ns * 1e-9 / 86400.0)
        # the membrane (5.3 kB of the 5.6 kB message) only every outputs.membrane_period_s: the
        # camera's samples and the tools need no more (docs/frames.md)
        with_membrane = self.stepper.step % self.membrane_every == 0
        membrane = truth.membrane_positions_body
        # written as CDR bytes (membrane_sil/cdr.py): rclpy's message objects cost more than the bytes
        state = (
            (t_ns, "eci"),
            self.stepper.step,
            q,
            truth.hub_angular_velocity_body,
            truth.position_eci,
            truth.velocity_eci,
            truth.magnetic_field_eci,
            truth.magnetic_field_body,
            truth.spin_axis_eci,
            sun_eci,
            sun.in_cylindrical_shadow(truth.position_eci, sun_eci, self.shadow_radius_m),
            int(membrane.shape[0]),
            membrane.ravel() if with_membrane else _NO_MEMBRANE,
            self.stepper.produced.mtq_dipole_body,
            self.stepper.produced.loop_currents,
            self.stepper.counters.rejected_commands,
            truth.energy_j,
        )
        self.endpoints.pubs["/truth/state"].publish(cdr.encode(TRUTH_STATE, state))
        if with_membrane:
            viz.fill_cloud(self._cloud, t_ns, viz.BODY, truth.membrane_positions_body)
            self.endpoints.pubs["/truth/membrane_cloud"].publish(self._cloud)
        if self.stepper.step % self.viz_every == 0:
            viz.fill_transform(self._tf_msg.transforms[0], t_ns, viz.ECI, viz.BODY, q)
            self.endpoints.pubs["/tf"].publish(self._tf_msg)
            viz.fill_direction_pose(self._sun_pose, t_ns, viz.ECI, sun_eci)
            self.endpoints.pubs["/truth/sun_pose"].publish(self._sun_pose)
        # /clock after the truth, which starts the step's chain, and only for tools (use_sim_time): no
        # node takes it and the recorder writes the bag's /clock from the truth's stamps (topics.py)
        if self._clock_pub.get_subscription_count():
            self._clock_msg.clock.sec, self._clock_msg.clock.nanosec = simtime.split_ns(t_ns)
            self._clock_pub.publish(self._clock_msg)

    def publish_reference(self) -> None:
        from membrane_sil_interfaces.msg import MembraneReference

        plant = self.stepper.plant
        reference = getattr(plant, "membrane_reference_body", None)
        cells = round(math.sqrt(2 * plant.particle_count - 1) - 1) // 2  # (n+1)^2 + n^2 particles
        size = float(getattr(plant, "membrane_size_m", 15.0))
        if reference is None:
            reference = membrane_layout.design_positions(cells, size)
        m = MembraneReference()
        m.header.frame_id = "body"
        m.membrane_size_m = size
        m.cells_per_side = cells
        m.particle_count = plant.particle_count
        m.reference_positions_body = _doubles(np.asarray(reference).ravel())
        m.corner_indices = [int(i) for i in membrane_layout.corner_indices(cells)]
        m.edge_indices = [int(i) for i in membrane_layout.edge_indices(cells)]
        self.endpoints.pubs["/truth/membrane_reference"].publish(m)

    def publish_diagnostics(self, final: bool) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        c = self.stepper.counters
        # Before the first step nothing has run: wall time 0, not the age of the monotonic clock; after
        # the last, the stepping's own (the final acknowledgements are teardown).
        end = self.wall_end or time.monotonic()
        wall = max(end - self.wall_start, 1e-9) if self.wall_start else 1e-9
        sim_s = self.stepper.step * self.period_ns * 1e-9
        values = {
            "step": self.stepper.step,
            "steps_total": self.stepper.step_count,
            "sim_time_s": f"{sim_s:.6f}",
            "wall_time_s": f"{wall:.3f}",
            "real_time_factor": f"{sim_s / wall:.3f}",
            "lockstep_misses": c.lockstep_misses,
            "missed_steps": ",".join(map(str, c.missed_steps[:50])),
            "rejected_commands": c.rejected_commands,
            "last_rejection": c.last_rejection,
            "wall_plant_s": f"{self.wall_plant_s:.3f}",
            "wall_waiting_s": f"{self.wall_waiting_s:.3f}",
            "mode": self.mode,
            "exit_status": self.exit_status,
            "exit_detail": self.exit_detail,
            "final": str(final).lower(),
        }
        status = DiagnosticStatus()
        status.name = SIM
        status.hardware_id = "plant"
        ok = self.exit_status in ("running", "completed")
        status.level = DiagnosticStatus.OK if ok else DiagnosticStatus.ERROR
        status.message = self.exit_status
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray()
        rosnode.stamp(msg.header, self.stepper.step * self.period_ns)
        msg.status = [status]
        self.endpoints.pubs["/sim/diagnostics"].publish(msg)
        self.endpoints.pubs["/diagnostics"].publish(msg)

    # -- the loop -------------------------------------------------------------------------
    def _wait_command(self) -> Any:
        k = self.stepper.step - self.delay_steps  # the command that acts over [t_step, t_step+1]
        got = rosnode.wait_until(
            self.executor, self.stop, lambda: k in self.pending, self.timeout_s, poll_s=0.5
        )
        if not got:
            return None
        return self.pending.pop(k)

    def _hold(self) -> None:
        """Stopped here until `sil run` has injected the process faults of this step and continues
        this process. Pipelined, the previous step's command is awaited first: every node has then
        finished its step (as in the serial chain at this point), so the fault lands between steps."""
        k = self.stepper.step
        if self.mode == "lockstep" and self.delay_steps and k >= self.delay_steps:
            rosnode.wait_until(
                self.executor, self.stop, lambda: k - 1 in self.pending, self.timeout_s, poll_s=0.5
            )
        self.log.info(f"holding at step {k} (t = {k * self.period_ns * 1e-9:g} s) for a process fault")
        os.kill(os.getpid(), signal.SIGSTOP)

    def _pace(self, t_ns: int, speed: float) -> None:
        target = self.wall_start + t_ns * 1e-9 / speed
        while not self.stop.stop:
            dt = target - time.monotonic()
            if dt <= 0:
                break
            self.executor.spin_once(timeout_sec=min(dt, 0.05))

    def run(self) -> int:
        if not self.wait_for_graph():
            self.exit_status = "interrupted" if self.stop.stop else "startup_timeout"
            if not self.stop.stop:
                self.exit_detail = "missing: " + ", ".join(self._missing())
            return EXIT_OK if self.stop.stop else EXIT_STARTUP
        if self._refuse_foreign_graph():
            return EXIT_STARTUP
        self.log.info(
            f"graph ready ({', '.join(sorted(self.ready))}); {self.stepper.step_count} steps of "
            f"{self.period_ns * 1e-9:g} s, mode {self.mode}, actuation delay {self.delay_steps} step(s); "
            f"{rosnode.since_process_start():.2f} s after the process started (plant built in "
            f"{self.plant_build_s:.2f} s)"
        )
        self.publish_reference()
        self.wall_start = time.monotonic()
        diag_every = max(1, round(1e9 / self.period_ns))  # about once per sim second
        rc = EXIT_OK
        consecutive = 0  # lockstep misses in a row
        try:
            while not self.stop.stop:
                if self.stepper.step in self.hold_steps:
                    self._hold()
                self.publish_state(self.stepper.truth())
                if self.stepper.step % diag_every == 0:
                    if self._refuse_foreign_graph():
                        return EXIT_STARTUP
                    self.publish_diagnostics(final=False)
                if self.stepper.finished:
                    self.exit_status = "completed"
                    break
                if self.mode == "lockstep" and self.stepper.step < self.delay_steps:
                    cmd = None  # pipelined start: nothing computed yet, the initial (zero) actuation holds
                elif self.mode == "lockstep":
                    t_wait = time.monotonic()
                    cmd = self._wait_command()
                    self.wall_waiting_s += time.monotonic() - t_wait
                    if self.stop.stop:
                        break
                    if cmd is None:
                        self.stepper.miss()
                        consecutive += 1
                        self.log.warning(
                            f"lockstep miss at step {self.stepper.step}: "
                            f"no command within {self.timeout_s:g} s "
                            f"(total {self.stepper.counters.lockstep_misses})"
                        )
                        if 0 < self.max_consecutive_misses <= consecutive:
                            self.exit_status = "lockstep_stalled"
                            self.exit_detail = (
                                f"no ACS command for {consecutive} consecutive steps "
                                f"({consecutive * self.timeout_s:g} s), steps "
                                f"{self.stepper.step - consecutive + 1}-{self.stepper.step}"
                            )
                            self.log.error(f"stopping the run: {self.exit_detail}")
                            break
                    else:
                        consecutive = 0
                else:
                    self._pace(self.stepper.step * self.period_ns, self.rtf)
                    self.executor.spin_once(timeout_sec=0.0)
                    ready = [s for s in self.pending if s <= self.stepper.step]
                    cmd = self.pending[max(ready)] if ready else None
                    for s in ready:
                        del self.pending[s]
                if cmd is not None:
                    reason = self.stepper.accept_command(
                        np.array([cmd.mtq_dipole.x, cmd.mtq_dipole.y, cmd.mtq_dipole.z]),
                        np.asarray(cmd.loop_currents, dtype=float),
                    )
                    if reason:
                        self.log.error(f"actuator command rejected at step {self.stepper.step}: {reason}")
                if self.mode == "lockstep" and self.max_speed > 0:
                    self._pace((self.stepper.step + 1) * self.period_ns, self.max_speed)
                t_plant = time.monotonic()
                self.stepper.advance()
                self.wall_plant_s += time.monotonic() - t_plant
            else:
                self.exit_status = "interrupted"
        except PlantStateError as e:
            self.exit_status = f"plant_error: {e}"
            self.log.error(f"plant state error, stopping the run: {e}")
            rc = EXIT_PLANT
        self.wall_end = time.monotonic()
        # The last samples reach their readers before the final diagnostics go out: the runner stops
        # the graph when it sees them, and a writer then waits for acknowledgements from readers that
        # have left until its budget ends. One 5 s budget for all publishers (not 5 s each, which under
        # load outlasted the runner's stop grace and got the node SIGKILLed).
        deadline = time.monotonic() + ACK_BUDGET_S
        t_acks = time.monotonic()
        # all writers at once: each learns of its acknowledgements at its own heartbeat (~2 s here), so
        # waiting on them one after the other would add those periods up
        pending = {n: p for n, p in self.endpoints.pubs.items() if n != "/sim/diagnostics"}
        while pending and time.monotonic() < deadline:
            pending = {n: p for n, p in pending.items() if not p.wait_for_all_acked(Duration(seconds=0))}
            if pending:
                time.sleep(0.01)
        for name in pending:
            self.log.warning(f"{name}: not every reader acknowledged the last samples")
        self.publish_diagnostics(final=True)
        self.endpoints.pubs["/sim/diagnostics"].wait_for_all_acked(
            Duration(seconds=max(0.0, deadline - time.monotonic()))
        )
        self.log.info(f"final samples acknowledged in {time.monotonic() - t_acks:.2f} s")
        # Under `sil run` the runner stops the graph once it has the final diagnostics; exiting
        # right after publishing could drop the last samples still in flight to the recorder.
        linger_s = 1.0 if self.exit_on_completion else 1e9
        rosnode.wait_until(self.executor, self.stop, lambda: False, linger_s, poll_s=0.1)
        return rc


def main(argv: list[str] | None = None) -> int:
    stop, _ = rosnode.init(argv)
    node = rosnode.make_node(SIM, use_sim_time=False)
    rc = 1
    try:
        with stop.exit_on_signal():  # building the plant takes seconds: nothing to lose yet
            sim = SimNode(node, rosnode.node_parameters(node), stop)
        rc = sim.run()
    finally:
        rosnode.shutdown(node, rc)
    return rc
