"""From sensor and command messages to flight-software inputs (ROS-free: works on rclpy messages
and on messages read back from a bag by rosbags, which have the same fields).

`StepAssembler` implements the consumer side of the lockstep barrier: a step is complete once, for
every sensor topic, the number of messages received reaches the cumulative count in the step's
/sensors/sync; the step's messages are exactly those beyond the previous step's counts.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from typing import Any

import numpy as np

from acs_node.flight_software import SensorFrame
from membrane_sil.commands import ModeRequest, request_from_message
from membrane_sil.star_tracker_status import StarTrackerStatus, is_explained

GPS_FIX = 1  # GpsSolution.FIX


def stamp_ns(header: Any) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _v(m: Any) -> np.ndarray:
    return np.array([m.x, m.y, m.z], dtype=float)


def mode_request(msg: Any) -> ModeRequest:
    return request_from_message(msg)


def _append(frame: SensorFrame, topic: str, m: Any) -> None:
    t = stamp_ns(m.header)
    if topic == "/sensors/imu":
        frame.gyro.append((t, _v(m.angular_velocity)))
    elif topic == "/sensors/star_tracker":
        o = m.orientation
        frame.star_tracker.append(
            (t, np.array([o.x, o.y, o.z, o.w], dtype=float), bool(m.valid), _v(m.sigma))
        )
        # bags recorded before the status word: an invalid sample counts as no output
        status = int(getattr(m, "status", StarTrackerStatus.NO_OUTPUT))
        if not m.valid and is_explained(status):
            frame.star_tracker_explained.append(t)
    elif topic == "/sensors/magnetometer":
        frame.magnetometer.append((t, _v(m.magnetic_field)))
    elif topic == "/sensors/gps":
        frame.gps.append((t, _v(m.position), _v(m.velocity), int(m.fix_status) == GPS_FIX))
    elif topic == "/sensors/membrane_camera":
        d = np.asarray(m.edge_displacement_body, dtype=float).reshape(-1, 3)
        frame.membrane_camera.append((t, np.asarray(m.particle_indices, dtype=int), d, bool(m.valid)))
    elif topic == "/sensors/mtq_telemetry":
        frame.mtq_telemetry.append((t, _v(m.vector)))
    elif topic == "/sensors/sun":
        frame.sun_sensor.append((t, _v(m.sun_direction_body), bool(m.valid)))


class StepAssembler:
    def __init__(self, topics: tuple[str, ...] | list[str]) -> None:
        self.buffers: dict[str, deque[Any]] = {t: deque() for t in topics}
        self.received = dict.fromkeys(topics, 0)
        self.syncs: deque[Any] = deque()

    def add_sensor(self, topic: str, msg: Any) -> None:
        self.buffers[topic].append(msg)
        self.received[topic] += 1

    def add_sync(self, msg: Any) -> None:
        self.syncs.append(msg)

    def _complete(self, sync: Any) -> bool:
        return all(
            self.received.get(t, 0) >= n for t, n in zip(sync.topics, sync.published_counts, strict=True)
        )

    def frames(self) -> Iterator[SensorFrame]:
        """Every step that is complete now, oldest first."""
        while self.syncs and self._complete(self.syncs[0]):
            sync = self.syncs.popleft()
            frame = SensorFrame(time_ns=stamp_ns(sync.header), step=int(sync.step))
            counts = dict(zip(sync.topics, sync.published_counts, strict=True))
            for topic, buf in self.buffers.items():
                already = self.received[topic] - len(buf)
                for _ in range(int(counts.get(topic, already)) - already):
                    _append(frame, topic, buf.popleft())
            yield frame
