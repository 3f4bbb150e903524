"""Typed schema of ground_node's parameters (`ground_node/params/ground.yaml` holds the values)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import AfterValidator, Field, model_validator

from membrane_sil.commands import MODE_NAMES, TARGET_BY_NAME
from membrane_sil.schema import Section, Vector3, key

MODES = tuple(MODE_NAMES.values())  # membrane_sil.commands: the one definition
TARGET_FRAMES = tuple(n for n in TARGET_BY_NAME if n != "none")


def _one_of(what: str, choices: tuple[str, ...], fold: Callable[[str], str]) -> Any:
    def check(v: str) -> str:
        if fold(v) not in choices:
            raise ValueError(f"unknown {what} '{v}' ({', '.join(choices)})")
        return v

    return AfterValidator(check)


Mode = Annotated[str, _one_of("mode", MODES, str.upper)]
Frame = Annotated[str, _one_of("frame", TARGET_FRAMES, str.lower)]


class Target(Section):
    """Where MANEUVER / NOMINAL point the spin axis (docs/frames.md)."""

    frame: Frame = key("frame of the target direction (case-insensitive)", "")
    direction: Vector3 | None = Field(None, description="target direction in `frame` (non-zero)")
    latitude_deg: float | None = Field(None, ge=-90, le=90, description="ground point latitude, deg")
    longitude_deg: float | None = Field(None, ge=-360, le=360, description="ground point longitude, deg")
    altitude_m: float | None = Field(None, ge=-1e4, le=1e5, description="ground point altitude, m")

    @model_validator(mode="after")
    def _complete(self) -> Target:
        if self.frame.lower() == "ground_point":
            if self.latitude_deg is None or self.longitude_deg is None:
                raise ValueError("a ground_point target needs latitude_deg and longitude_deg")
        elif self.direction is None or not any(self.direction):
            raise ValueError(f"a '{self.frame}' target needs a non-zero direction")
        return self


class TimelineEntry(Section):
    """A time-tagged mode command, executed by the ACS at `t`."""

    t: float = Field(0.0, ge=0, description="execution time, sim s")
    mode: Mode = key("mode to enter (case-insensitive)", "")
    target: Target | None = Field(None, description="pointing target (MANEUVER, NOMINAL)")
    uplink_t: float | None = Field(
        None, ge=0, description="sim s at which ground sends it (default: uploaded before the first step)"
    )


class GroundParams(Section):
    ack_timeout_s: float = key(
        "wall time to wait for the acknowledgement of each uploaded command", "s", gt=0
    )
    telemetry_period_s: float = key("sim time between ground telemetry records", "s", gt=0)
    timeline: list[TimelineEntry] = key("time-tagged command timeline, uploaded before the first step", "")
