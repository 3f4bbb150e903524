"""Validation of mode commands: the message contract both ground_node and acs_node enforce.

(Each side checks independently: ground before sending, the flight software on receipt.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

SAFE, NOMINAL, MANEUVER = 0, 1, 2
MODE_NAMES = {SAFE: "SAFE", NOMINAL: "NOMINAL", MANEUVER: "MANEUVER"}
MODE_BY_NAME = {v: k for k, v in MODE_NAMES.items()}

TARGET_NONE, TARGET_ECI, TARGET_ORBIT, TARGET_LVLH, TARGET_GROUND_POINT = 0, 1, 2, 3, 4
TARGET_NAMES = {
    TARGET_NONE: "none",
    TARGET_ECI: "eci",
    TARGET_ORBIT: "orbit",
    TARGET_LVLH: "lvlh",
    TARGET_GROUND_POINT: "ground_point",
}
TARGET_BY_NAME = {v: k for k, v in TARGET_NAMES.items()}
UNIT_TOLERANCE = 1e-6


@dataclass(frozen=True)
class ModeRequest:
    command_id: int
    mode: int
    target_frame: int = TARGET_NONE
    target_direction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    target_latitude_deg: float = 0.0
    target_longitude_deg: float = 0.0
    target_altitude_m: float = 0.0
    execute_at_s: float = 0.0


def validate(req: ModeRequest) -> str:
    """'' if the request is well formed, else the reason it must be rejected."""
    if req.mode not in MODE_NAMES:
        return f"unknown mode {req.mode} (SAFE=0, NOMINAL=1, MANEUVER=2)"
    numbers = (
        *req.target_direction,
        req.target_latitude_deg,
        req.target_longitude_deg,
        req.target_altitude_m,
    )
    if not all(math.isfinite(x) for x in (*numbers, req.execute_at_s)):
        return "non-finite value in command"
    if req.execute_at_s < 0:
        return f"execute_at_s {req.execute_at_s} is negative"
    if req.mode != MANEUVER:
        if req.target_frame != TARGET_NONE:
            return f"{MODE_NAMES[req.mode]} takes no target (target_frame {req.target_frame})"
        return ""
    if req.target_frame in (TARGET_ECI, TARGET_ORBIT, TARGET_LVLH):
        norm = math.sqrt(sum(c * c for c in req.target_direction))
        if abs(norm - 1.0) > UNIT_TOLERANCE:
            return f"target_direction is not a unit vector (norm {norm:.9g})"
        return ""
    if req.target_frame == TARGET_GROUND_POINT:
        if not -90.0 <= req.target_latitude_deg <= 90.0:
            return f"target latitude {req.target_latitude_deg} outside [-90, 90] deg"
        if not -180.0 <= req.target_longitude_deg <= 360.0:
            return f"target longitude {req.target_longitude_deg} outside [-180, 360] deg"
        if not -500.0 <= req.target_altitude_m <= 9000.0:
            return f"target altitude {req.target_altitude_m} m outside [-500, 9000] m"
        return ""
    return f"MANEUVER needs a target frame (eci, orbit, lvlh, ground_point); got {req.target_frame}"


def request_from_message(msg: Any, command_id: int | None = None) -> ModeRequest:
    """A ModeRequest from anything with ModeCommand's fields (the message, the SendModeCommand
    request, or a message read back from a bag); `command_id` overrides the message's."""
    d = msg.target_direction
    return ModeRequest(
        command_id=int(msg.command_id if command_id is None else command_id),
        mode=int(msg.mode),
        target_frame=int(msg.target_frame),
        target_direction=(float(d.x), float(d.y), float(d.z)),
        target_latitude_deg=float(msg.target_latitude_deg),
        target_longitude_deg=float(msg.target_longitude_deg),
        target_altitude_m=float(msg.target_altitude_m),
        execute_at_s=float(msg.execute_at_s),
    )
