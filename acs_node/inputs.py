"""From sensor and command messages to flight-software inputs (ROS-free: works on rclpy messages
and on messages read back from a bag by rosbags, which have the same fields). Each sensor message is
read by its row of the channel table (membrane_sil/sensor_channels.py).

`StepAssembler` implements the consumer side of the lockstep barrier: a step is complete once, for
every sensor topic, the number of messages received reaches the cumulative count in the step's
/sensors/sync; the step's messages are exactly those beyond the previous step's counts.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from typing import Any

from acs_node.flight_software import SensorFrame
from membrane_sil.commands import ModeRequest, request_from_message
from membrane_sil.sensor_channels import BY_TOPIC


def stamp_ns(header: Any) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def mode_request(msg: Any) -> ModeRequest:
    return request_from_message(msg)


def _append(frame: SensorFrame, topic: str, m: Any) -> None:
    """One sensor message into the frame, by its row of the channel table."""
    channel = BY_TOPIC[topic]
    frame.add(channel.sensor, stamp_ns(m.header), channel.from_message(m))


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
