"""Failure detection (isolation and recovery are the mode manager's: SAFE with the reason, held while a
fault is active). Thresholds, latencies and their derivation: docs/faults.md.

Every monitor is level-triggered with hysteresis: its condition is evaluated at every control step;
the fault becomes active at the first step its condition holds (one event, the reason kept; the
persistence is in the conditions themselves: sample counts, timeouts, windows), stays active while it
holds, and clears only after the condition has been false for `clear_time_s`. While any fault is
active the mode manager holds SAFE: FDIR enters SAFE again if anything left it, and ground commands
that would leave SAFE are refused with the fault named (acs_node/mode_manager.py). A fault that
clears and comes back is a new event.

- rate:             |omega| above `max_rate_radps`
- gyro_silent:      no gyro sample for `sensor_timeout_s`
- gyro_stuck:       an axis of the gyro repeats the same value for `gyro_stuck_samples` samples (the
                    output noise is ~0.9 LSB: a live axis repeats a value with probability ~0.3)
- star_tracker:     after the first solution, no valid solution and no reported exclusion (Sun/Earth
                    cone, capture rate, re-acquisition: StarTrackerAttitude.status) for
                    `star_tracker_timeout_s`, or no valid solution whatever the status for
                    `star_tracker_no_attitude_timeout_s` (longer than the longest predicted exclusion)
- mtq:              MTQ telemetry differs from the command in force by more than `mtq_residual_am2` +
                    `mtq_residual_fraction` |command| on an axis for `mtq_residual_samples` samples
- estimator:        the attitude filter reports divergence
- loop:             a membrane loop's current telemetry differs from the command in force by more
                    than `loop_residual_a` + `loop_residual_fraction` |command| for `loop_residual_samples`
- attitude_check:   the estimate disagrees with an independent measurement: the mean, over
                    `attitude_check_window_s`, of the angle between the magnetometer's field (own fields
                    removed, not the filter's calibration) and the on-board field model rotated into the
                    body by the estimate exceeds `attitude_check_threshold_deg` (0: off)

Warnings (FDIR level 1: the unit's bad data are isolated, the mode is kept; docs/faults.md):

- gps:              no accepted GPS fix for `gps_timeout_s` after the first one (the orbit is propagated
                    on board meanwhile)
- gps_fix:          a fix was rejected by the orbit-consistency gate (estimation/orbit.py)
- magnetometer:     a sample was rejected by the field-magnitude check (estimation/estimator.py)
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
AXIS = "xyz"
WARNINGS = ("gps", "gps_fix", "magnetometer")  # level 1: reported, the mode is kept


@dataclass
class Monitor:
    """One level-triggered check: active from the first step its condition holds, cleared after the
    condition has been false for `clear_ns`."""

    name: str
    clear_ns: int
    active: bool = False
    reason: str = ""
    false_since_ns: int | None = None

    def update(self, now_ns: int, condition: bool, reason: str) -> bool:
        """Evaluate; True when the fault became active at this step."""
        if condition:
            self.false_since_ns = None
            if not self.active:
                self.active, self.reason = True, reason
                return True
            return False
        if self.active:
            if self.false_since_ns is None:
                self.false_since_ns = now_ns
            if now_ns - self.false_since_ns >= self.clear_ns:
                self.active, self.reason, self.false_since_ns = False, "", None
        return False


@dataclass
class AttitudeCheckInput:
    """What the independent attitude check needs at one step (None entries: not evaluated)."""

    field_body_measured_t: FloatArray | None  # magnetometer, own MTQ and loop fields removed
    field_body_predicted_t: FloatArray | None  # on-board model at the estimated position, by the estimate


@dataclass
class UnitChecks:
    """What the flight software's own measurement checks found at one step (the level-1 monitors)."""

    gps_fix_age_s: float | None = None  # age of the newest accepted fix (None: no fix yet)
    gps_rejection: str = ""  # "" or why this step's fix was rejected
    magnetometer_rejection: str = ""  # "" or why this step's sample was rejected


@dataclass
class Fdir:
    p: dict[str, Any]
    monitors: dict[str, Monitor] = field(default_factory=dict)
    last_gyro_ns: int | None = None
    first_ns: int | None = None
    last_star_ns: int | None = None  # last valid or explained sample
    last_star_valid_ns: int | None = None
    residual_count: dict[str, FloatArray] = field(default_factory=dict)  # mtq, loop: samples off in a row
    warnings: list[str] = field(default_factory=list)  # level-1 events of the last check
    warning_count: int = 0  # level-1 events so far
    last_warning: str = ""
    gyro_last: FloatArray | None = None
    gyro_repeats: FloatArray = field(default_factory=lambda: np.zeros(3, dtype=int))
    residuals_deg: deque[tuple[int, float]] = field(default_factory=deque)
    residual_sum_deg: float = 0.0  # sum over residuals_deg, kept as samples enter and leave the window

    def __post_init__(self) -> None:
        clear_ns = round(float(self.p["clear_time_s"]) * 1e9)
        names = (
            "rate",
            "gyro_silent",
            "gyro_stuck",
            "star_tracker",
            "mtq",
            "loop",
            "estimator",
            "attitude_check",
            *WARNINGS,
        )
        self.monitors = {n: Monitor(n, clear_ns) for n in names}

    @property
    def active(self) -> dict[str, str]:
        """The active faults that hold SAFE: monitor name -> reason (of the step it became active)."""
        return {n: m.reason for n, m in self.monitors.items() if m.active and n not in WARNINGS}

    @property
    def active_warnings(self) -> dict[str, str]:
        """The active level-1 warnings: monitor name -> reason."""
        return {n: m.reason for n, m in self.monitors.items() if m.active and n in WARNINGS}

    def _update(self, now_ns: int, name: str, condition: bool, reason: str, events: list[str]) -> None:
        if not self.monitors[name].update(now_ns, condition, reason):
            return
        if name in WARNINGS:
            self.warnings.append(reason)
            self.warning_count += 1
            self.last_warning = reason
        else:
            events.append(reason)

    def check(
        self,
        now_ns: int,
        rate_body: FloatArray,
        gyro: list[tuple[int, FloatArray]],
        star_alive_stamps: list[int],
        star_solution_stamps: list[int],
        mtq_telemetry: list[FloatArray],
        mtq_command_in_force: FloatArray,
        estimator_diverged: bool,
        attitude: AttitudeCheckInput | None = None,
        units: UnitChecks | None = None,
        loop_telemetry: list[FloatArray] | None = None,
        loop_command_in_force: FloatArray | None = None,
    ) -> list[str]:
        """Faults that became active this step (each a reason string; level-1 warnings go to
        `warnings`). `gyro`: this step's samples (stamp, rate); `star_alive_stamps`: tracker samples
        with a solution or a reported exclusion; `star_solution_stamps`: those with a valid solution."""
        p = self.p
        events: list[str] = []
        self.warnings = []
        self.first_ns = now_ns if self.first_ns is None else self.first_ns
        if gyro:
            self.last_gyro_ns = max(t for t, _ in gyro)
        if star_alive_stamps:
            self.last_star_ns = max(star_alive_stamps)
        if star_solution_stamps:
            self.last_star_valid_ns = max(star_solution_stamps)

        rate = float(np.linalg.norm(rate_body))
        limit = float(p["max_rate_radps"])
        self._update(now_ns, "rate", rate > limit, f"body rate {rate:.3f} rad/s above {limit} rad/s", events)

        gyro_age = (now_ns - (self.last_gyro_ns if self.last_gyro_ns is not None else self.first_ns)) * 1e-9
        self._update(
            now_ns,
            "gyro_silent",
            gyro_age > float(p["sensor_timeout_s"]),
            f"gyro silent for {gyro_age:.1f} s",
            events,
        )
        self._check_gyro_stuck(now_ns, [np.asarray(w, dtype=float) for _, w in gyro], events)
        self._check_star_tracker(now_ns, events)
        self._check_telemetry(
            now_ns,
            "mtq",
            "am2",
            mtq_telemetry,
            mtq_command_in_force,
            events,
            lambda k, c, m: f"MTQ {AXIS[k]} axis commanded {c:.1f} A m^2, measured {m:.1f} A m^2",
        )
        if loop_command_in_force is not None:
            self._check_telemetry(
                now_ns,
                "loop",
                "a",
                loop_telemetry or [],
                loop_command_in_force,
                events,
                lambda k, c, m: f"loop {k} commanded {c:.2f} A, measured {m:.2f} A",
            )
        self._update(now_ns, "estimator", estimator_diverged, "attitude estimator diverged (NIS)", events)
        self._check_attitude(now_ns, attitude, events)
        self._check_units(now_ns, units or UnitChecks(), events)
        return events

    def _check_units(self, now_ns: int, u: UnitChecks, events: list[str]) -> None:
        age, timeout = u.gps_fix_age_s, float(self.p["gps_timeout_s"])
        self._update(
            now_ns,
            "gps",
            age is not None and age > timeout,
            f"GPS: no accepted fix for {age or 0.0:.0f} s, orbit propagated on board",
            events,
        )
        self._update(now_ns, "gps_fix", bool(u.gps_rejection), f"GPS: {u.gps_rejection}", events)
        self._update(
            now_ns,
            "magnetometer",
            bool(u.magnetometer_rejection),
            f"magnetometer: {u.magnetometer_rejection}",
            events,
        )

    def _check_gyro_stuck(self, now_ns: int, rates: list[FloatArray], events: list[str]) -> None:
        n = int(self.p["gyro_stuck_samples"])
        for w in rates:
            if w.shape != (3,) or not np.all(np.isfinite(w)):
                continue
            if self.gyro_last is not None:
                self.gyro_repeats = np.where(w == self.gyro_last, self.gyro_repeats + 1, 0)
            self.gyro_last = w
        stuck = self.gyro_repeats >= n - 1
        k = int(np.argmax(stuck))
        reason = (
            f"gyro {AXIS[k]} axis stuck at {self.gyro_last[k]:.6g} rad/s for {n} samples"
            if stuck.any() and self.gyro_last is not None
            else ""
        )
        self._update(now_ns, "gyro_stuck", bool(stuck.any()), reason, events)

    def _check_star_tracker(self, now_ns: int, events: list[str]) -> None:
        if self.last_star_valid_ns is None:  # before the first solution: acquisition, not a loss
            return
        p = self.p
        silent_s = (now_ns - (self.last_star_ns or self.last_star_valid_ns)) * 1e-9
        no_attitude_s = (now_ns - self.last_star_valid_ns) * 1e-9
        if silent_s > float(p["star_tracker_timeout_s"]):
            lost, reason = (
                True,
                f"star tracker lost: no solution and no reported exclusion for {silent_s:.0f} s",
            )
        elif no_attitude_s > float(p["star_tracker_no_attitude_timeout_s"]):
            lost, reason = (
                True,
                f"star tracker lost: no valid attitude for {no_attitude_s:.0f} s whatever its status",
            )
        else:
            lost, reason = False, ""
        self._update(now_ns, "star_tracker", lost, reason, events)

    def _check_telemetry(
        self,
        now_ns: int,
        name: str,
        unit: str,
        telemetry: list[FloatArray],
        command: FloatArray,
        events: list[str],
        describe: Callable[[int, float, float], str],
    ) -> None:
        """An actuator's telemetry against the command in force (MTQ axes, loop currents): an element
        off by more than `<name>_residual_<unit>` + `<name>_residual_fraction` |command| for
        `<name>_residual_samples` samples in a row is a fault."""
        if not telemetry:
            return
        measured, command = np.asarray(telemetry[-1], dtype=float), np.asarray(command, dtype=float)
        if measured.shape != command.shape:
            return
        p = self.p
        tol_abs, tol_fraction = float(p[f"{name}_residual_{unit}"]), float(p[f"{name}_residual_fraction"])
        samples = int(p[f"{name}_residual_samples"])
        count = self.residual_count.get(name)
        if count is None or count.shape != command.shape:
            count = np.zeros(command.shape, dtype=int)
        bad = np.abs(measured - command) > tol_abs + tol_fraction * np.abs(command)
        count = self.residual_count[name] = np.where(bad, count + 1, 0)
        tripped = count >= samples
        k = int(np.argmax(tripped))
        reason = f"actuator fault: {describe(k, command[k], measured[k])}" if tripped.any() else ""
        self._update(now_ns, name, bool(tripped.any()), reason, events)

    def _check_attitude(self, now_ns: int, check: AttitudeCheckInput | None, events: list[str]) -> None:
        threshold = float(self.p["attitude_check_threshold_deg"])
        if threshold <= 0.0:
            return
        window_ns = round(float(self.p["attitude_check_window_s"]) * 1e9)
        if (
            check is not None
            and check.field_body_measured_t is not None
            and check.field_body_predicted_t is not None
        ):
            a, b = check.field_body_measured_t, check.field_body_predicted_t
            na, nb = float(np.linalg.norm(a)), float(np.linalg.norm(b))
            if na > 0.0 and nb > 0.0 and math.isfinite(na) and math.isfinite(nb):
                cos = max(-1.0, min(1.0, float(a @ b) / (na * nb)))
                residual = math.degrees(math.acos(cos))
                self.residuals_deg.append((now_ns, residual))
                self.residual_sum_deg += residual
        # no estimate or no sample this step: nothing added (a filter that keeps re-initialising is
        # still judged on the samples it does give)
        while self.residuals_deg and self.residuals_deg[0][0] <= now_ns - window_ns:
            self.residual_sum_deg -= self.residuals_deg.popleft()[1]
        if not self.residuals_deg:
            self.residual_sum_deg = 0.0  # no rounding left over from the samples that left
        full = len(self.residuals_deg) >= 10 and now_ns - self.residuals_deg[0][0] >= 0.9 * window_ns
        mean = self.residual_sum_deg / len(self.residuals_deg) if self.residuals_deg else 0.0
        self._update(
            now_ns,
            "attitude_check",
            full and mean > threshold,
            f"attitude check: the estimate is {mean:.1f} deg off the magnetometer (mean over "
            f"{self.p['attitude_check_window_s']:g} s, threshold {threshold:g} deg)",
            events,
        )
