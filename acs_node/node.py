"""acs_node: thin rclpy adapter around `FlightSoftware`.

Buffers /sensors/* until /sensors/sync(k) says step k is complete (cumulative counts per
topic), runs one flight-software cycle, and publishes /acs/actuator_cmd(k), /acs/status and
/acs/attitude_estimate. Ground commands (/ground/mode_cmd) are acknowledged on /acs/mode_ack.
Never subscribes to /truth/* and never imports sim_node.
"""

from __future__ import annotations

import sys
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np

from acs_node.flight_software import ControlOutput, FlightSoftware, SensorFrame
from membrane_sil import rosnode
from membrane_sil.commands import ModeRequest
from membrane_sil.topics import ACS, GRAPH_NODES, SENSOR_TOPICS


def _v(m: Any) -> np.ndarray:
    return np.array([m.x, m.y, m.z])


def _vec(v: Any, a: Any) -> None:
    v.x, v.y, v.z = float(a[0]), float(a[1]), float(a[2])


class AcsNode:
    def __init__(self, node: Any, cfg: dict[str, Any], stop: rosnode.StopFlag) -> None:
        from membrane_sil_interfaces.msg import AcsStatus, ActuatorCommand, AttitudeEstimate, ModeAck

        self.node, self.stop = node, stop
        self.log = node.get_logger()
        self.fs = FlightSoftware(cfg, float(cfg["period_s"]))
        self.active_nodes = list(cfg.get("graph_nodes", GRAPH_NODES))
        self.executor = rosnode.make_executor()
        self.executor.add_node(node)
        self.endpoints = rosnode.Endpoints(
            node, ["/acs/actuator_cmd", "/acs/status", "/acs/attitude_estimate", "/acs/mode_ack"]
        )
        self.buffers: dict[str, deque[Any]] = {t: deque() for t in SENSOR_TOPICS}
        self.received = dict.fromkeys(SENSOR_TOPICS, 0)
        self.syncs: deque[Any] = deque()
        for topic in SENSOR_TOPICS:
            rosnode.subscribe(node, topic, self._sensor_callback(topic))
        rosnode.subscribe(node, "/sensors/sync", self._on_sync)
        rosnode.subscribe(node, "/ground/mode_cmd", self._on_mode_cmd)
        self.ready_pub = rosnode.ready_publisher(node)
        self.last_step_ns = 0
        self._cmd, self._status, self._est, self._ack_cls = (
            ActuatorCommand(),
            AcsStatus(),
            AttitudeEstimate(),
            ModeAck,
        )

    # -- inputs ---------------------------------------------------------------------------
    def _sensor_callback(self, topic: str) -> Callable[[Any], None]:
        return lambda msg: self._on_sensor(topic, msg)

    def _on_sensor(self, topic: str, msg: Any) -> None:
        self.buffers[topic].append(msg)
        self.received[topic] += 1
        self._process()

    def _on_sync(self, msg: Any) -> None:
        self.syncs.append(msg)
        self._process()

    def _on_mode_cmd(self, msg: Any) -> None:
        req = ModeRequest(
            command_id=int(msg.command_id),
            mode=int(msg.mode),
            target_frame=int(msg.target_frame),
            target_direction=(msg.target_direction.x, msg.target_direction.y, msg.target_direction.z),
            target_latitude_deg=float(msg.target_latitude_deg),
            target_longitude_deg=float(msg.target_longitude_deg),
            target_altitude_m=float(msg.target_altitude_m),
            execute_at_s=float(msg.execute_at_s),
        )
        self._publish_acks(self.fs.command(req, self.last_step_ns))

    # -- one step -------------------------------------------------------------------------
    def _complete(self, sync: Any) -> bool:
        return all(self.received[t] >= n for t, n in zip(sync.topics, sync.published_counts, strict=True))

    def _frame(self, sync: Any) -> SensorFrame:
        frame = SensorFrame(time_ns=rosnode.stamp_ns(sync.header), step=int(sync.step))
        consumed = {t: n for t, n in zip(sync.topics, sync.published_counts, strict=True)}
        for topic, buf in self.buffers.items():
            # messages of this step: everything received up to the sync's cumulative count
            already = self.received[topic] - len(buf)
            take = consumed.get(topic, already) - already
            for _ in range(take):
                m = buf.popleft()
                t = rosnode.stamp_ns(m.header)
                if topic == "/sensors/imu":
                    frame.gyro.append((t, _v(m.angular_velocity)))
                elif topic == "/sensors/star_tracker":
                    o = m.orientation
                    frame.star_tracker.append((t, np.array([o.x, o.y, o.z, o.w]), bool(m.valid)))
                elif topic == "/sensors/magnetometer":
                    frame.magnetometer.append((t, _v(m.magnetic_field)))
                elif topic == "/sensors/gps":
                    frame.gps.append((t, _v(m.position), _v(m.velocity), m.fix_status == m.FIX))
                elif topic == "/sensors/membrane_camera":
                    d = np.asarray(m.edge_displacement_body, dtype=float).reshape(-1, 3)
                    frame.membrane_camera.append((t, np.asarray(m.particle_indices), d, bool(m.valid)))
        return frame

    def _process(self) -> None:
        while self.syncs and self._complete(self.syncs[0]):
            out = self.fs.step(self._frame(self.syncs.popleft()))
            self.last_step_ns = out.time_ns
            self._publish(out)

    def _publish(self, out: ControlOutput) -> None:
        c = self._cmd
        rosnode.stamp(c.header, out.time_ns)
        c.header.frame_id = "body"
        c.step = out.step
        _vec(c.mtq_dipole, out.mtq_dipole)
        c.loop_currents = [float(x) for x in out.loop_currents]
        c.mode = out.mode
        self.endpoints.pubs["/acs/actuator_cmd"].publish(c)
        s = self._status
        rosnode.stamp(s.header, out.time_ns)
        s.step, s.mode, s.mode_reason, s.mode_changes = out.step, out.mode, out.mode_reason, out.mode_changes
        s.estimator_valid = out.estimator_valid
        s.pointing_error_estimated_deg = float(out.pointing_error_deg)
        _vec(s.target_spin_axis_eci, out.target_spin_axis_eci)
        s.saturation_time_s = float(out.saturation_time_s)
        s.fdir_events, s.last_fdir_event = out.fdir_events, out.last_fdir_event
        s.rejected_commands = out.rejected_commands
        self.endpoints.pubs["/acs/status"].publish(s)
        e = self._est
        rosnode.stamp(e.header, out.time_ns)
        e.header.frame_id = "eci"
        e.orientation.x, e.orientation.y, e.orientation.z, e.orientation.w = (
            float(v) for v in out.attitude_eci
        )
        _vec(e.angular_velocity, out.rate_body)
        e.valid = out.estimator_valid
        e.nis = -1.0
        self.endpoints.pubs["/acs/attitude_estimate"].publish(e)
        self._publish_acks(out.acks)

    def _publish_acks(self, acks: list[Any]) -> None:
        for a in acks:
            msg = self._ack_cls()
            rosnode.stamp(msg.header, self.last_step_ns)
            msg.command_id, msg.accepted, msg.reason = a.command_id, a.accepted, a.reason
            msg.executed, msg.mode = a.executed, a.mode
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
    node = rosnode.make_node(ACS)
    try:
        return AcsNode(node, rosnode.node_parameters(node), stop).run()
    finally:
        rosnode.shutdown(node)


if __name__ == "__main__":
    sys.exit(main())
