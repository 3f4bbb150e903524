"""Output latency: measurements wait in a queue until sim time reaches time_ns + latency.

A measurement keeps its measurement time `time_ns` (the header stamp); it is *published* at the first
sample step whose sim time t satisfies t >= time_ns + latency_ns. Release order: by release time, then by
insertion order (so sensors sampled at the same step come out in a fixed order: deterministic runs).
"""

from __future__ import annotations

import heapq
import itertools

from sensors_node.types import Measurement


class LatencyQueue:
    def __init__(self) -> None:
        self._heap: list[tuple[int, int, Measurement]] = []
        self._seq = itertools.count()

    def push(self, m: Measurement, latency_ns: int) -> None:
        heapq.heappush(self._heap, (m.time_ns + latency_ns, next(self._seq), m))

    def pop_due(self, t_ns: int) -> list[Measurement]:
        """Everything whose release time is <= t_ns, in release order."""
        out = []
        while self._heap and self._heap[0][0] <= t_ns:
            out.append(heapq.heappop(self._heap)[2])
        return out

    def __len__(self) -> int:
        return len(self._heap)
