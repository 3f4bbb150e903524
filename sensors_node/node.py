"""sensors_node: thin rclpy adapter. Truth in (/truth/state), measurements out (/sensors/*).

After publishing everything due at step k it sends /sensors/sync(k) with the cumulative
count per topic, so acs_node knows when it has all of step k whatever the delivery order.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from membrane_sil import rosnode
from membrane_sil.topics import GRAPH_NODES, SENSOR_TOPICS, SENSORS
from sensors_node.models import SensorSuite
from sensors_node.types import Measurement, TruthSample

TOPIC_OF = {
    "gyro": "/sensors/imu",
    "star_tracker": "/sensors/star_tracker",
    "magnetometer": "/sensors/magnetometer",
    "gps": "/sensors/gps",
    "membrane_camera": "/sensors/membrane_camera",
    "sun_sensor": "/sensors/sun",
    "mtq_telemetry": "/sensors/mtq_telemetry",
}


def _vec(v: Any, a: Any) -> None:
    v.x, v.y, v.z = float(a[0]), float(a[1]), float(a[2])


def _quat(q_msg: Any, q: Any) -> None:
    q_msg.x, q_msg.y, q_msg.z, q_msg.w = (float(c) for c in q)


def _v(m: Any) -> np.ndarray:
    return np.array([m.x, m.y, m.z])


def truth_sample(msg: Any) -> TruthSample:
    q = msg.hub_attitude_eci
    w, r, v, b = msg.hub_angular_velocity_body, msg.position_eci, msg.velocity_eci, msg.magnetic_field_body
    return TruthSample(
        time_ns=rosnode.stamp_ns(msg.header),
        hub_attitude_eci=np.array([q.x, q.y, q.z, q.w]),
        hub_angular_velocity_body=np.array([w.x, w.y, w.z]),
        position_eci=np.array([r.x, r.y, r.z]),
        velocity_eci=np.array([v.x, v.y, v.z]),
        magnetic_field_body=np.array([b.x, b.y, b.z]),
        membrane_positions_body=np.asarray(msg.membrane_positions_body, dtype=float).reshape(-1, 3),
        sun_direction_eci=np.array(
            [msg.sun_direction_eci.x, msg.sun_direction_eci.y, msg.sun_direction_eci.z]
        ),
        in_eclipse=bool(msg.in_eclipse),
        mtq_dipole_applied=np.array(
            [msg.mtq_dipole_applied.x, msg.mtq_dipole_applied.y, msg.mtq_dipole_applied.z]
        ),
        loop_currents_applied=np.asarray(msg.loop_currents_applied, dtype=float),
    )


class SensorsNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        self.node, self.stop = node, stop
        self.suite = SensorSuite(cfg, int(cfg["seed"]))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(node, [*SENSOR_TOPICS, "/sensors/sync"])
        self.counts = dict.fromkeys(SENSOR_TOPICS, 0)
        rosnode.subscribe(node, "/truth/state", self._on_truth)
        self.ready_pub = rosnode.ready_publisher(node)
        self.classes = {t: type(rosnode.msg_class(rosnode.BY_NAME[t].msgtype)()) for t in SENSOR_TOPICS}

    def _to_msg(self, m: Measurement) -> tuple[str, Any]:
        topic = TOPIC_OF[m.sensor]
        msg = self.classes[topic]()
        rosnode.stamp(msg.header, m.time_ns)
        v = m.value
        if m.sensor == "gyro":
            msg.header.frame_id = "body"
            _vec(msg.angular_velocity, v["angular_velocity"])
            msg.angular_velocity_covariance = [
                v["variance"],
                0.0,
                0.0,
                0.0,
                v["variance"],
                0.0,
                0.0,
                0.0,
                v["variance"],
            ]
            msg.orientation_covariance[0] = -1.0  # no orientation (REP 145)
            msg.linear_acceleration_covariance[0] = -1.0
        elif m.sensor == "star_tracker":
            msg.header.frame_id = "eci"
            _quat(msg.orientation, v["orientation"])
            msg.valid = bool(v["valid"])
            msg.status = int(v["status"])
            _vec(msg.sigma, v["sigma"])
        elif m.sensor == "magnetometer":
            msg.header.frame_id = "body"
            _vec(msg.magnetic_field, v["field"])
            msg.magnetic_field_covariance = [
                v["variance"],
                0.0,
                0.0,
                0.0,
                v["variance"],
                0.0,
                0.0,
                0.0,
                v["variance"],
            ]
        elif m.sensor == "gps":
            msg.header.frame_id = "eci"
            msg.fix_status = msg.FIX if v["fix"] else msg.NO_FIX
            _vec(msg.position, v["position"])
            _vec(msg.velocity, v["velocity"])
            msg.position_sigma_m = float(v["position_sigma_m"])
            msg.velocity_sigma_mps = float(v["velocity_sigma_mps"])
        elif m.sensor == "mtq_telemetry":
            msg.header.frame_id = "body"
            _vec(msg.vector, v["dipole"])
        elif m.sensor == "sun_sensor":
            msg.header.frame_id = "body"
            _vec(msg.sun_direction_body, v["direction"])
            msg.valid = bool(v["valid"])
        elif m.sensor == "membrane_camera":
            msg.header.frame_id = "body"
            msg.valid = bool(v["valid"])
            msg.particle_indices = [int(i) for i in v["indices"]]
            msg.edge_displacement_body = [float(x) for x in np.ravel(v["displacement"])]
        return topic, msg

    def _on_truth(self, truth_msg: Any) -> None:
        from membrane_sil_interfaces.msg import StepSync

        for m in self.suite.sample(truth_sample(truth_msg)):
            topic, msg = self._to_msg(m)
            self.endpoints.pubs[topic].publish(msg)
            self.counts[topic] += 1
        sync = StepSync()
        sync.header.stamp = truth_msg.header.stamp
        sync.step = truth_msg.step
        sync.topics = list(self.counts)
        sync.published_counts = list(self.counts.values())
        self.endpoints.pubs["/sensors/sync"].publish(sync)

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
