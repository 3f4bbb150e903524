"""The control-law interface: what every mode's law takes and returns (docs/control.md, "Law interface").

    inp = ControlInput(attitude_body_to_eci=q, rate_body_radps=w, field_body_t=b,
                       position_eci_m=r, velocity_eci_mps=v, time_s=t,
                       modal_estimate=est, target_spin_axis_eci=target)
    cmd = law.command(inp)          # a ControlLaw: -> ControlCommand
    cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated, cmd.diagnostics

A law is stateful (integrals, filters); `reset()` clears that state, the façade (`Controllers`) calls it
on every law when the mode changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control.modal_estimate import ModalEstimate

FloatArray = NDArray[np.float64]


def _vector(name: str, value: ArrayLike, size: int) -> FloatArray:
    out = np.asarray(value, dtype=np.float64)
    if out.shape != (size,):
        raise ValueError(f"ControlInput.{name}: expected shape ({size},), got {out.shape}")
    return out


@dataclass(frozen=True)
class ControlInput:
    """What the flight software knows at one control step (estimates and measurements, never truth)."""

    attitude_body_to_eci: FloatArray  # quaternion body -> eci (x, y, z, w), membrane_sil/quaternion.py
    rate_body_radps: FloatArray  # (3,) body angular rate, body axes
    field_body_t: FloatArray  # (3,) measured geomagnetic field (own field removed), body axes
    position_eci_m: FloatArray  # (3,) orbit knowledge
    velocity_eci_mps: FloatArray  # (3,)
    time_s: float
    modal_estimate: ModalEstimate | None = None  # None: the law estimates from the attitude only
    target_spin_axis_eci: FloatArray | None = None  # unit spin-axis target; None: the law's default

    def __post_init__(self) -> None:
        for name, size in (
            ("attitude_body_to_eci", 4),
            ("rate_body_radps", 3),
            ("field_body_t", 3),
            ("position_eci_m", 3),
            ("velocity_eci_mps", 3),
        ):
            object.__setattr__(self, name, _vector(name, getattr(self, name), size))
        if self.target_spin_axis_eci is not None:
            object.__setattr__(
                self, "target_spin_axis_eci", _vector("target_spin_axis_eci", self.target_spin_axis_eci, 3)
            )
        object.__setattr__(self, "time_s", float(self.time_s))


@dataclass(frozen=True)
class ControlCommand:
    """A law's actuator demand (before the flight software's last-line limiter)."""

    mtq_dipole_body_am2: FloatArray  # (3,) hub magnetorquer dipole, body axes
    loop_currents_a: FloatArray  # (n_loops,) wire-loop currents, + = loop dipole along +z_b
    saturated: bool  # an actuator limit was active in the allocation
    diagnostics: dict[str, Any] = field(default_factory=dict)  # "mode", "error_deg", ...


class ControlLaw(Protocol):
    """One mode's control law."""

    def command(self, inp: ControlInput) -> ControlCommand:
        """The actuator demand for this step (advances the law's internal state)."""
        ...

    def reset(self) -> None:
        """Forget the internal state (integrals, previous samples): called on a mode change."""
        ...
