"""sensors_node: thin rclpy adapter. Truth in (/truth/state), measurements out.

Per step k, every sample the suite takes is one element of /sensors/frame(k) (SensorFrame.msg), the
one message acs_node needs for the step. A unit's samples also go out on its standard topic
(/sensors/imu, ...) while a reader (a tool) is matched there.
"""

from __future__ import annotations

from typing import Any

from membrane_sil import rosnode
from membrane_sil.sensor_channels import BY_SENSOR, CHANNELS
from membrane_sil.topics import GRAPH_NODES, SENSOR_FRAME_TOPIC, SENSOR_TOPICS, SENSORS
from sensors_node.frame_cdr import FrameWriter
from sensors_node.models import SensorSuite
from sensors_node.truth_cdr import decode_truth


class SensorsNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        self.node, self.stop = node, stop
        self.suite = SensorSuite(cfg, int(cfg["seed"]))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(node, [SENSOR_FRAME_TOPIC, *SENSOR_TOPICS, "/diagnostics"])
        self.diagnostics = rosnode.DiagnosticsPublisher(self.endpoints.pubs["/diagnostics"])
        self.counts = dict.fromkeys(BY_SENSOR, 0)  # samples published per unit
        rosnode.subscribe(node, "/truth/state", self._on_truth, raw=True)  # read by truth_cdr
        self.ready_pub = rosnode.ready_publisher(node)
        # the frame written as CDR bytes (frame_cdr.py): rclpy's message objects cost more than the bytes
        self.frame_writer = FrameWriter({c.sensor: rosnode.msg_class(c.msgtype)() for c in CHANNELS})
        self.tool_pubs = {c.sensor: self.endpoints.pubs[c.topic] for c in CHANNELS}

    def _on_truth(self, raw: bytes) -> None:
        truth, step = decode_truth(raw)
        frame, samples = self.frame_writer.frame(truth.time_ns, step, self.suite.sample(truth))
        self.endpoints.pubs[SENSOR_FRAME_TOPIC].publish(frame)
        for sensor, items in samples.items():
            self.counts[sensor] += len(items)
            if items and self.tool_pubs[sensor].get_subscription_count():  # the tool copies, while read
                for msg in items:
                    self.tool_pubs[sensor].publish(self.frame_writer.element_bytes(sensor, msg))
        faults = tuple(self.suite.active_fault(name) for name in self.suite.models)
        levels = tuple(rosnode.OK if f is None else rosnode.WARN for f in faults)
        self.diagnostics.maybe_publish(truth.time_ns, levels, lambda: self._statuses(faults))

    def _statuses(self, faults: tuple[Any, ...]) -> list[tuple[str, int, str, dict[str, Any]]]:
        """One status per emulated unit: WARN while an injected fault acts on it (the scenario's
        sensors.faults or a manual one), with the published sample counts."""
        out = []
        for (name, model), fault in zip(self.suite.models.items(), faults, strict=True):
            message = "nominal" if fault is None else f"injected fault: {fault.kind}"
            level = rosnode.OK if fault is None else rosnode.WARN
            out.append((f"{SENSORS}/{name}", level, message, {"rate_hz": model.rate_hz}))
        out.append((SENSORS, rosnode.OK, "sampling", dict(self.counts)))
        return out

    def run(self) -> int:
        ok = rosnode.wait_until(
            self.executor, self.stop, lambda: not self.endpoints.matched(self.active_nodes), 120.0
        )
        if ok:
            rosnode.announce_ready(self.node, self.ready_pub)
        elif not self.stop.stop:
            self.node.get_logger().error(f"unmatched publishers: {self.endpoints.matched(self.active_nodes)}")
            return 2
        rosnode.spin_until_stopped(self.executor, self.stop)
        return 0


def main(argv: list[str] | None = None) -> int:
    stop, _ = rosnode.init(argv)
    node = rosnode.make_node(SENSORS, use_sim_time=False)  # stamps come from the truth (topics.py)
    rc = 1
    try:
        with stop.exit_on_signal():  # nothing produced yet: a signal ends the process at once
            core = SensorsNode(node, rosnode.node_parameters(node), stop)
        rc = core.run()
    finally:
        rosnode.shutdown(node, rc)
    return rc
