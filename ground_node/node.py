"""ground_node: uploads the scenario's time-tagged command timeline, waits for every
acknowledgement, then follows /acs/status and logs mode changes and FDIR events."""

from __future__ import annotations

import json
import sys
import time
from typing import Any

from ground_node.timeline import parse_timeline
from membrane_sil import rosnode
from membrane_sil.commands import MODE_NAMES, ModeRequest
from membrane_sil.topics import ACS, GRAPH_NODES, GROUND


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
        self.timeline = parse_timeline(cfg.get("timeline", []))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(node, ["/ground/mode_cmd"])
        self.acks: dict[int, list[Any]] = {}
        rosnode.subscribe(node, "/acs/mode_ack", self._on_ack)
        rosnode.subscribe(node, "/acs/status", self._on_status)
        self.ready_pub = rosnode.ready_publisher(node)
        self.ready_nodes: set[str] = set()
        from membrane_sil_interfaces.msg import NodeReady

        node.create_subscription(
            NodeReady, rosnode.READY_TOPIC, lambda m: self.ready_nodes.add(m.node_name), rosnode.READY_QOS
        )
        self.last_mode: int | None = None
        self.last_fdir = 0
        path = cfg.get("telemetry_log", "")
        self.telemetry = open(path, "a") if path else None

    def _event(self, **fields: Any) -> None:
        if self.telemetry:
            self.telemetry.write(json.dumps(fields) + "\n")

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

    def _on_status(self, msg: Any) -> None:
        t = rosnode.stamp_ns(msg.header) * 1e-9
        if msg.mode != self.last_mode:
            self.log.info(f"t={t:.1f} s: mode {MODE_NAMES.get(msg.mode, msg.mode)} ({msg.mode_reason})")
            self._event(
                t=t, event="mode", mode=MODE_NAMES.get(msg.mode, str(msg.mode)), reason=msg.mode_reason
            )
            self.last_mode = msg.mode
        if msg.fdir_events != self.last_fdir:
            self._event(t=t, event="fdir", count=msg.fdir_events, last=msg.last_fdir_event)
            self.last_fdir = msg.fdir_events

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
    node = rosnode.make_node(GROUND)
    try:
        return GroundNode(node, rosnode.node_parameters(node), stop).run()
    finally:
        rosnode.shutdown(node)


if __name__ == "__main__":
    sys.exit(main())
