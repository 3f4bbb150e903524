"""Failure detection (the isolation and recovery are the mode manager's: SAFE, with the reason).

Each check is edge-triggered: it raises one event when its condition begins and re-arms once the
condition has cleared, so a persistent fault is one event, not one per step.

- rate:           |omega| above `max_rate_radps`
- gyro_silent:    no gyro sample for `sensor_timeout_s`
- star_tracker:   no valid star-tracker solution and no reported exclusion (Sun/Earth cone, capture rate,
                  re-acquisition: StarTrackerAttitude.status) for `star_tracker_timeout_s` (after the
                  first solution): a tracker that says why it has no solution is not lost
- mtq:            MTQ telemetry differs from the command in force by more than
                  `mtq_residual_am2` + `mtq_residual_fraction` |command| on an axis for
                  `mtq_residual_samples` consecutive samples (a stuck or dead coil)
- estimator:      the attitude filter reports divergence
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
AXIS = "xyz"


class Fdir:
    def __init__(self, params: dict[str, Any]) -> None:
        self.p = params
        self.active: set[str] = set()
        self.last_gyro_ns: int | None = None
        self.first_ns: int | None = None
        self.last_star_ns: int | None = None
        self.mtq_count = np.zeros(3, dtype=int)

    def _edge(self, name: str, condition: bool, reason: str, events: list[str]) -> None:
        if condition and name not in self.active:
            self.active.add(name)
            events.append(reason)
        elif not condition:
            self.active.discard(name)

    def check(
        self,
        now_ns: int,
        rate_body: FloatArray,
        gyro_stamps: list[int],
        star_valid_stamps: list[int],
        mtq_telemetry: list[FloatArray],
        mtq_command_in_force: FloatArray,
        estimator_diverged: bool,
    ) -> list[str]:
        """Events that began this step (each a reason string)."""
        p = self.p
        events: list[str] = []
        self.first_ns = now_ns if self.first_ns is None else self.first_ns
        if gyro_stamps:
            self.last_gyro_ns = max(gyro_stamps)
        if star_valid_stamps:
            self.last_star_ns = max(star_valid_stamps)
        rate = float(np.linalg.norm(rate_body))
        self._edge(
            "rate",
            rate > float(p["max_rate_radps"]),
            f"body rate {rate:.3f} rad/s above {p['max_rate_radps']} rad/s",
            events,
        )
        gyro_age = (now_ns - (self.last_gyro_ns if self.last_gyro_ns is not None else self.first_ns)) * 1e-9
        self._edge(
            "gyro_silent",
            gyro_age > float(p["sensor_timeout_s"]),
            f"gyro silent for {gyro_age:.1f} s",
            events,
        )
        if self.last_star_ns is not None:
            star_age = (now_ns - self.last_star_ns) * 1e-9
            self._edge(
                "star_tracker",
                star_age > float(p["star_tracker_timeout_s"]),
                f"star tracker lost: no solution and no reported exclusion for {star_age:.0f} s",
                events,
            )
        if mtq_telemetry:
            m = mtq_telemetry[-1]
            tol = float(p["mtq_residual_am2"]) + float(p["mtq_residual_fraction"]) * np.abs(
                mtq_command_in_force
            )
            bad = np.abs(m - mtq_command_in_force) > tol
            self.mtq_count = np.where(bad, self.mtq_count + 1, 0)
            tripped = self.mtq_count >= int(p["mtq_residual_samples"])
            if tripped.any():
                k = int(np.argmax(tripped))
                reason = (
                    f"actuator fault: MTQ {AXIS[k]} axis commanded {mtq_command_in_force[k]:.1f} A m^2, "
                    f"measured {m[k]:.1f} A m^2"
                )
            else:
                reason = ""
            self._edge("mtq", bool(tripped.any()), reason, events)
        self._edge("estimator", estimator_diverged, "attitude estimator diverged (NIS)", events)
        return events
