"""Command timelines from scenario files, validated before anything starts (ROS-free)."""

from __future__ import annotations

from typing import Any

from membrane_sil.commands import (
    MODE_BY_NAME,
    TARGET_BY_NAME,
    TARGET_GROUND_POINT,
    TARGET_NONE,
    ModeRequest,
    validate,
)
from membrane_sil.params import is_number

ENTRY_KEYS = {"t", "mode", "target", "uplink_t"}
TARGET_KEYS = {"frame", "direction", "latitude_deg", "longitude_deg", "altitude_m"}


class TimelineError(ValueError):
    pass


def request_from_entry(entry: Any, command_id: int, where: str = "ground.timeline") -> ModeRequest:
    if not isinstance(entry, dict):
        raise TimelineError(f"{where}: each entry must be a mapping, got {entry!r}")
    unknown = set(entry) - ENTRY_KEYS
    if unknown:
        raise TimelineError(
            f"{where}: unknown key '{sorted(unknown)[0]}' (known: {', '.join(sorted(ENTRY_KEYS))})"
        )
    if "mode" not in entry:
        raise TimelineError(f"{where}: 'mode' is required")
    mode_name = str(entry["mode"]).upper()
    if mode_name not in MODE_BY_NAME:
        raise TimelineError(f"{where}.mode: unknown mode '{entry['mode']}' (SAFE, NOMINAL, MANEUVER)")
    t = entry.get("t", 0.0)
    if not isinstance(t, (int, float)) or isinstance(t, bool):
        raise TimelineError(f"{where}.t: expected a number of seconds, got {t!r}")
    target = entry.get("target", {}) or {}
    if not isinstance(target, dict):
        raise TimelineError(f"{where}.target: expected a mapping, got {target!r}")
    unknown = set(target) - TARGET_KEYS
    if unknown:
        raise TimelineError(
            f"{where}.target: unknown key '{sorted(unknown)[0]}' (known: {', '.join(sorted(TARGET_KEYS))})"
        )
    frame = TARGET_NONE
    if target:
        frame_name = str(target.get("frame", "")).lower()
        if frame_name not in TARGET_BY_NAME or frame_name == "none":
            raise TimelineError(
                f"{where}.target.frame: unknown frame '{target.get('frame')}' "
                "(eci, orbit, lvlh, ground_point)"
            )
        frame = TARGET_BY_NAME[frame_name]
    direction = target.get("direction", [0.0, 0.0, 0.0])
    if frame not in (TARGET_NONE, TARGET_GROUND_POINT):
        if not (
            isinstance(direction, list)
            and len(direction) == 3
            and all(isinstance(c, (int, float)) for c in direction)
        ):
            raise TimelineError(f"{where}.target.direction: expected 3 numbers, got {direction!r}")
    req = ModeRequest(
        command_id=command_id,
        mode=MODE_BY_NAME[mode_name],
        target_frame=frame,
        target_direction=tuple(float(c) for c in direction),  # type: ignore[arg-type]
        target_latitude_deg=float(target.get("latitude_deg", 0.0)),
        target_longitude_deg=float(target.get("longitude_deg", 0.0)),
        target_altitude_m=float(target.get("altitude_m", 0.0)),
        execute_at_s=float(t),
    )
    reason = validate(req)
    if reason:
        raise TimelineError(f"{where}: {reason}")
    return req


def parse_timeline(entries: Any) -> list[ModeRequest]:
    """Scenario `ground.timeline` -> requests with ids 1, 2, ... in file order."""
    if not isinstance(entries, list):
        raise TimelineError(f"ground.timeline: expected a list, got {entries!r}")
    requests = [request_from_entry(e, i + 1, f"ground.timeline[{i}]") for i, e in enumerate(entries)]
    uplink_times(entries)  # checked with the rest
    return requests


def uplink_times(entries: list[Any]) -> list[float | None]:
    """When ground sends each entry: None = uploaded before the first step (the default); a sim time
    `uplink_t` < t = sent when on-board time reaches it, as a pass over a ground station (so a
    recovery command can follow what happened, e.g. after an FDIR entry into SAFE)."""
    out: list[float | None] = []
    for i, e in enumerate(entries):
        u = e.get("uplink_t") if isinstance(e, dict) else None
        if u is None:
            out.append(None)
            continue
        if not is_number(u) or u < 0:
            raise TimelineError(f"ground.timeline[{i}].uplink_t: expected a sim time >= 0 s, got {u!r}")
        if not float(u) < float(e.get("t", 0.0)):
            raise TimelineError(
                f"ground.timeline[{i}].uplink_t: {u} s must be before the execution time "
                f"t = {e.get('t', 0.0)} s"
            )
        out.append(float(u))
    return out
