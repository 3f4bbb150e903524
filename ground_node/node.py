"""ground_node: uploads the scenario's time-tagged command timeline, waits for every
acknowledgement, then follows /acs/status and logs mode changes and FDIR events."""

from __future__ import annotations

import json
import time
from typing import Any

from ground_node.status_cdr import decode_status
from ground_node.timeline import parse_timeline, uplink_times
from membrane_sil import rosnode
from membrane_sil.commands import MODE_NAMES, ModeRequest, request_from_message, validate
from membrane_sil.topics import ACS, GRAPH_NODES, GROUND, SEND_COMMAND_SERVICE


def fill_command(msg: Any, req: ModeRequest) -> Any:
    msg.command_id, msg.mode, msg.target_frame = req.command_id, req.mode, req.target_frame
    msg.target_direction.x, msg.target_direction.y, msg.target_direction.z = req.target_direction
    msg.target_latitude_deg = req.target_latitude_deg
    msg.target_longitude_deg = req.target_longitude_deg
    msg.target_altitude_m = req.target_altitude_m
    msg.execute_at_s = req.execute_at_s
    return msg


class GroundNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        self.node, self.stop, self.cfg = node, stop, cfg
        self.log = node.get_logger()
        entries = cfg.get("timeline", [])
        timeline = parse_timeline(entries)
        uplinks = uplink_times(entries)
        self.timeline = [r for r, u in zip(timeline, uplinks, strict=True) if u is None]  # before step 1
        self.later = sorted(  # sent when on-board time reaches uplink_t
            ((u, r) for r, u in zip(timeline, uplinks, strict=True) if u is not None), key=lambda x: x[0]
        )
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(node, ["/ground/mode_cmd", "/diagnostics"])
        self.diagnostics = rosnode.DiagnosticsPublisher(self.endpoints.pubs["/diagnostics"])
        self.acks: dict[int, list[Any]] = {}
        rosnode.subscribe(node, "/acs/mode_ack", self._on_ack)
        # read from its CDR bytes (status_cdr.py): rclpy's message objects cost more than the ground's work
        rosnode.subscribe(node, "/acs/status", self._on_raw_status, rosnode.TELEMETRY_QOS, raw=True)
        self.onboard_time_ns = 0  # sim time of the newest /acs/status: ground's knowledge of on-board time
        self.telemetry_period_s = float(cfg.get("telemetry_period_s", 10.0))
        self.next_telemetry_s = 0.0
        self.ready_pub = rosnode.ready_publisher(node)
        self.ready_nodes: set[str] = set()
        from membrane_sil_interfaces.msg import NodeReady

        node.create_subscription(
            NodeReady, rosnode.READY_TOPIC, lambda m: self.ready_nodes.add(m.node_name), rosnode.READY_QOS
        )
        from membrane_sil_interfaces.srv import SendModeCommand

        self.next_command_id = len(timeline) + 1
        node.create_service(SendModeCommand, SEND_COMMAND_SERVICE, self._on_send_command)
        self.last_mode: int | None = None
        self.last_fdir = 0
        self.last_reacquisitions = 0
        path = cfg.get("telemetry_log", "")
        self.telemetry = open(path, "a") if path else None

    def _event(self, **fields: Any) -> None:
        if "t" in fields:
            fields["t"] = round(float(fields["t"]), 6)
        if self.telemetry:
            self.telemetry.write(json.dumps(fields) + "\n")

    def _on_send_command(self, request: Any, response: Any) -> Any:
        """`sil cmd`: validate, send, and return the id the ACS will acknowledge."""
        from membrane_sil_interfaces.msg import ModeCommand

        req = request_from_message(request, command_id=self.next_command_id)
        reason = validate(req)
        response.command_id = req.command_id
        if reason:
            response.sent, response.reason = False, f"rejected by ground: {reason}"
            self._event(event="rejected_by_ground", reason=reason)
            return response
        self.next_command_id += 1
        msg = fill_command(ModeCommand(), req)
        rosnode.stamp(msg.header, self.onboard_time_ns)  # on-board time of the newest telemetry
        self.endpoints.pubs["/ground/mode_cmd"].publish(msg)
        self.log.info(f"command {req.command_id} sent: {MODE_NAMES[req.mode]}")
        response.sent, response.reason = True, "sent"
        return response

    def _on_ack(self, msg: Any) -> None:
        self.acks.setdefault(int(msg.command_id), []).append(msg)
        t = rosnode.stamp_ns(msg.header) * 1e-9
        self._event(
            t=t,
            event="ack",
            command_id=msg.command_id,
            accepted=msg.accepted,
            reason=msg.reason,
            executed=msg.executed,
        )

    def _on_raw_status(self, raw: bytes) -> None:
        self._on_status(decode_status(raw))

    def _on_status(self, msg: Any) -> None:
        self.onboard_time_ns = max(self.onboard_time_ns, rosnode.stamp_ns(msg.header))
        t = rosnode.stamp_ns(msg.header) * 1e-9
        while self.later and self.later[0][0] <= t + 1e-9:
            from membrane_sil_interfaces.msg import ModeCommand

            _, req = self.later.pop(0)
            cmd = fill_command(ModeCommand(), req)
            rosnode.stamp(cmd.header, self.onboard_time_ns)
            self.endpoints.pubs["/ground/mode_cmd"].publish(cmd)
            self._event(
                t=t,
                event="uplink",
                command_id=req.command_id,
                mode=MODE_NAMES[req.mode],
                execute_at_s=req.execute_at_s,
            )
        if msg.mode != self.last_mode:
            self.log.info(f"t={t:.1f} s: mode {MODE_NAMES.get(msg.mode, msg.mode)} ({msg.mode_reason})")
            self._event(
                t=t, event="mode", mode=MODE_NAMES.get(msg.mode, str(msg.mode)), reason=msg.mode_reason
            )
            self.last_mode = msg.mode
        if msg.fdir_events != self.last_fdir:
            self.log.warning(f"t={t:.1f} s: FDIR event {msg.fdir_events}: {msg.last_fdir_event}")
            self._event(t=t, event="fdir", count=msg.fdir_events, last=msg.last_fdir_event)
            self.last_fdir = msg.fdir_events
        if msg.estimator_reacquisitions != self.last_reacquisitions:
            self.log.info(f"t={t:.1f} s: estimator: {msg.last_estimator_event}")
            self._event(
                t=t, event="estimator", count=msg.estimator_reacquisitions, last=msg.last_estimator_event
            )
            self.last_reacquisitions = msg.estimator_reacquisitions
        if t >= self.next_telemetry_s:
            self.next_telemetry_s = t + self.telemetry_period_s
            dipole = msg.mtq_dipole_commanded
            self._event(
                t=t,
                event="telemetry",
                mode=MODE_NAMES.get(msg.mode, str(msg.mode)),
                estimator_valid=bool(msg.estimator_valid),
                pointing_error_estimated_deg=round(float(msg.pointing_error_estimated_deg), 6),
                saturation_time_s=round(float(msg.saturation_time_s), 3),
                mtq_dipole_am2=[round(c, 3) for c in (dipole.x, dipole.y, dipole.z)],
                loop_currents_a=[round(float(c), 4) for c in msg.loop_currents_commanded],
                fdir_events=int(msg.fdir_events),
            )

        rejected = sum(1 for a in self.acks.values() if not a[0].accepted)
        levels = (rosnode.WARN if rejected else rosnode.OK,)
        self.diagnostics.maybe_publish(self.onboard_time_ns, levels, lambda: self._statuses(rejected))

    def _statuses(self, rejected: int) -> list[tuple[str, int, str, dict[str, Any]]]:
        """The ground segment: WARN once the ACS has refused a command (its reason in the ack)."""
        last = [a[-1] for _, a in sorted(self.acks.items())]
        message = f"{rejected} command(s) refused by the ACS" if rejected else "link nominal"
        values = {
            "commands_acknowledged": len(self.acks),
            "commands_refused": rejected,
            "commands_pending_uplink": len(self.later),
            "last_ack": f"{last[-1].command_id}: {last[-1].reason}" if last else "",
            "onboard_time_s": f"{self.onboard_time_ns * 1e-9:.1f}",
        }
        return [(GROUND, rosnode.WARN if rejected else rosnode.OK, message, values)]

    def upload_timeline(self) -> bool:
        from membrane_sil_interfaces.msg import ModeCommand

        for req in self.timeline:
            self.endpoints.pubs["/ground/mode_cmd"].publish(fill_command(ModeCommand(), req))
        deadline = float(self.cfg.get("ack_timeout_s", 20.0))
        ok = rosnode.wait_until(
            self.executor, self.stop, lambda: all(r.command_id in self.acks for r in self.timeline), deadline
        )
        if not ok:
            missing = [r.command_id for r in self.timeline if r.command_id not in self.acks]
            self.log.error(f"no acknowledgement for commands {missing}")
            return False
        rejected = [(i, a[0].reason) for i, a in self.acks.items() if not a[0].accepted]
        for i, reason in rejected:
            self.log.error(f"command {i} rejected by the ACS: {reason}")
        return not rejected

    def run(self) -> int:
        try:
            # The ACS announces ready once its ack publisher has matched us, so no ack is lost.
            acs_up = (lambda: ACS in self.ready_nodes) if ACS in self.active_nodes else (lambda: True)
            ok = rosnode.wait_until(
                self.executor,
                self.stop,
                lambda: not self.endpoints.matched(self.active_nodes) and acs_up(),
                120.0,
            )
            if not ok:
                return 0 if self.stop.stop else 2
            t0 = time.monotonic()
            if not self.upload_timeline():
                return 0 if self.stop.stop else 2
            self.log.info(
                f"timeline of {len(self.timeline)} command(s) acknowledged in {time.monotonic() - t0:.2f} s"
            )
            rosnode.announce_ready(self.node, self.ready_pub)
            rosnode.spin_until_stopped(self.executor, self.stop)
            return 0
        finally:
            if self.telemetry:
                self.telemetry.close()


def main(argv: list[str] | None = None) -> int:
    stop, _ = rosnode.init(argv)
    node = rosnode.make_node(GROUND, use_sim_time=False)  # on-board time from telemetry, not /clock
    rc = 1
    try:
        with stop.exit_on_signal():  # nothing produced yet: a signal ends the process at once
            core = GroundNode(node, rosnode.node_parameters(node), stop)
        rc = core.run()
    finally:
        rosnode.shutdown(node, rc)
    return rc
