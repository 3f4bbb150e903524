"""acs_node: thin rclpy adapter around `FlightSoftware`.

Each /sensors/frame(k) holds all of step k's measurements: one flight-software cycle per frame,
then /acs/actuator_cmd(k), /acs/status and /acs/attitude_estimate. Ground commands
(/ground/mode_cmd) are acknowledged on /acs/mode_ack.
Never subscribes to /truth/* and never imports sim_node.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from acs_node.fdir import WARNINGS
from acs_node.flight_software import ControlOutput, FlightSoftware
from acs_node.frame_cdr import decode_frame
from acs_node.inputs import mode_request
from membrane_sil import cdr, rosnode, simtime
from membrane_sil import viz_msgs as viz
from membrane_sil.commands import MODE_NAMES
from membrane_sil.msg_layouts import ACS_STATUS, ACTUATOR_COMMAND, ATTITUDE_ESTIMATE
from membrane_sil.topics import ACS, GRAPH_NODES, SENSOR_FRAME_TOPIC


class AcsNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        from membrane_sil_interfaces.msg import ModeAck

        self.node, self.stop = node, stop
        self.log = node.get_logger()
        self.fs = FlightSoftware(cfg, float(cfg["period_s"]))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(
            node,
            [
                "/acs/actuator_cmd",
                "/acs/status",
                "/acs/attitude_estimate",
                "/acs/mode_ack",
                "/tf",
                "/acs/target_pose",
                "/diagnostics",
            ],
        )
        # tool outputs, off the control path: the estimated body frame and the commanded spin axis
        period_ns = simtime.period_ns(float(cfg["period_s"]))
        self.viz_every = simtime.every_steps(float(cfg.get("viz_period_s", 0.0)), period_ns)
        self.diagnostics = rosnode.DiagnosticsPublisher(self.endpoints.pubs["/diagnostics"])
        rosnode.subscribe(node, SENSOR_FRAME_TOPIC, self._on_frame, raw=True)  # read by frame_cdr
        rosnode.subscribe(node, "/ground/mode_cmd", self._on_mode_cmd)
        self.ready_pub = rosnode.ready_publisher(node)
        self.last_step_ns = 0
        self.last_step = -1  # index of the last step processed (-1: none yet)
        from geometry_msgs.msg import PoseStamped, TransformStamped
        from tf2_msgs.msg import TFMessage

        self._tf, self._target_pose = TFMessage(transforms=[TransformStamped()]), PoseStamped()
        self._ack_cls = ModeAck

    # -- inputs ---------------------------------------------------------------------------
    def _on_frame(self, raw: bytes) -> None:
        out = self.fs.step(decode_frame(raw))
        self.last_step_ns = out.time_ns
        self.last_step = out.step
        self._publish(out)

    def _on_mode_cmd(self, msg: Any) -> None:
        self._publish_acks(self.fs.command(mode_request(msg), self.last_step_ns))

    def _publish(self, out: ControlOutput) -> None:
        # written as CDR bytes (membrane_sil/cdr.py, layouts in msg_layouts.py): rclpy's message objects
        # and their conversion cost more than the bytes; rclpy deserialises them to the same messages
        # (tests/unit/test_cdr_write.py)
        t = out.time_ns
        currents = [float(x) for x in out.loop_currents]
        pubs = self.endpoints.pubs
        pubs["/acs/actuator_cmd"].publish(
            cdr.encode(ACTUATOR_COMMAND, ((t, "body"), out.step, out.mtq_dipole, currents, out.mode))
        )
        status = (
            (t, ""),
            out.step,
            out.mode,
            out.mode_reason,
            out.mode_changes,
            out.estimator_valid,
            out.pointing_error_deg,
            out.target_spin_axis_eci,
            out.mtq_dipole,
            currents,
            out.saturation_time_s,
            out.fdir_events,
            out.last_fdir_event,
            out.rejected_commands,
            out.estimator_reacquisitions,
            out.estimator_event,
            out.fdir_warnings,
            out.last_fdir_warning,
            ",".join(out.active_faults),
        )
        pubs["/acs/status"].publish(cdr.encode(ACS_STATUS, status))
        estimate = (
            (t, "eci"),
            out.attitude_eci,
            out.rate_body,
            out.gyro_bias,
            np.asarray(out.covariance, dtype=np.float64).ravel(),  # float64[36]
            out.estimator_valid,
            out.nis,
        )
        pubs["/acs/attitude_estimate"].publish(cdr.encode(ATTITUDE_ESTIMATE, estimate))
        self._publish_acks(out.acks)
        if out.step % self.viz_every == 0:
            tf = self._tf.transforms[0]
            viz.fill_transform(tf, out.time_ns, viz.ECI, viz.BODY_ESTIMATED, out.attitude_eci)
            self.endpoints.pubs["/tf"].publish(self._tf)
            viz.fill_direction_pose(self._target_pose, out.time_ns, viz.ECI, out.target_spin_axis_eci)
            self.endpoints.pubs["/acs/target_pose"].publish(self._target_pose)
        # the level from the monitor names the cycle already listed; the reasons only when publishing
        fault = any(n not in WARNINGS for n in out.active_faults)
        levels = (rosnode.ERROR if fault else rosnode.WARN if out.active_faults else rosnode.OK,)
        fdir = self.fs.fdir
        self.diagnostics.maybe_publish(
            out.time_ns, levels, lambda: self._statuses(out, fdir.active, fdir.active_warnings)
        )

    @staticmethod
    def _statuses(
        out: ControlOutput, faults: dict[str, str], warnings: dict[str, str]
    ) -> list[tuple[str, int, str, dict[str, Any]]]:
        """The flight software's health: ERROR while an FDIR fault monitor is active (it sends the
        vehicle to SAFE), WARN while only level-1 warnings are (docs/faults.md), with their reasons."""
        level = rosnode.ERROR if faults else rosnode.WARN if warnings else rosnode.OK
        message = "; ".join([*faults.values(), *warnings.values()]) or MODE_NAMES.get(out.mode, str(out.mode))
        summary = {
            "mode": MODE_NAMES.get(out.mode, str(out.mode)),
            "mode_reason": out.mode_reason,
            "estimator_valid": out.estimator_valid,
            "pointing_error_estimated_deg": f"{out.pointing_error_deg:.4f}",
            "fdir_events": out.fdir_events,
            "last_fdir_event": out.last_fdir_event,
            "fdir_warnings": out.fdir_warnings,
            "last_fdir_warning": out.last_fdir_warning,
        }
        items = [(ACS, level, message, summary)]
        items += [(f"{ACS}/fdir/{n}", rosnode.ERROR, r, {}) for n, r in faults.items()]
        items += [(f"{ACS}/fdir/{n}", rosnode.WARN, r, {}) for n, r in warnings.items()]
        return items

    def _publish_acks(self, acks: list[Any]) -> None:
        for a in acks:
            msg = self._ack_cls()
            rosnode.stamp(msg.header, self.last_step_ns)
            msg.command_id, msg.accepted, msg.reason = a.command_id, a.accepted, a.reason
            msg.executed, msg.mode = a.executed, a.mode
            msg.received_after_step = self.last_step
            self.endpoints.pubs["/acs/mode_ack"].publish(msg)
            self.log.info(f"command {a.command_id}: {'accepted' if a.accepted else 'REJECTED'} - {a.reason}")

    def run(self) -> int:
        ok = rosnode.wait_until(
            self.executor, self.stop, lambda: not self.endpoints.matched(self.active_nodes), 120.0
        )
        if ok:
            rosnode.announce_ready(self.node, self.ready_pub)
        elif not self.stop.stop:
            self.log.error(f"unmatched publishers: {self.endpoints.matched(self.active_nodes)}")
            return 2
        rosnode.spin_until_stopped(self.executor, self.stop)
        return 0


def main(argv: list[str] | None = None) -> int:
    stop, _ = rosnode.init(argv)
    node = rosnode.make_node(ACS, use_sim_time=False)  # stamps come from the sensor frames (topics.py)
    rc = 1
    try:
        with stop.exit_on_signal():  # nothing produced yet: a signal ends the process at once
            core = AcsNode(node, rosnode.node_parameters(node), stop)
        rc = core.run()
    finally:
        rosnode.shutdown(node, rc)
    return rc
