"""The contract between sim_node's adapter and any plant implementation.

A plant owns the physical state (orbit, hub, membrane) and advances it under the
actuator command held constant over one lockstep period (zero-order hold, as a
flight computer's actuator drivers do). Frames and units follow DESIGN.md:
quaternions are (x, y, z, w), Hamilton, `hub_attitude_eci` rotates body vectors
into `eci` (v_eci = q v_body q*).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ActuatorInput:
    """Actuator command applied by the plant over one period (zero-order hold)."""

    mtq_dipole_body: FloatArray  # (3,) A m^2, body axes
    loop_currents: FloatArray  # (n_loops,) A, positive = loop dipole along +z_body


@dataclass(frozen=True)
class PlantTruth:
    """True state at one instant; what /truth/state publishes."""

    time_s: float  # sim time since scenario start
    hub_attitude_eci: FloatArray  # (4,) x, y, z, w: body -> eci
    hub_angular_velocity_body: FloatArray  # (3,) rad/s, body rate w.r.t. eci, body axes
    position_eci: FloatArray  # (3,) m, system CM from Earth centre
    velocity_eci: FloatArray  # (3,) m/s
    magnetic_field_eci: FloatArray  # (3,) T, at the CM
    spin_axis_eci: FloatArray  # (3,) unit vector of body +z in eci
    membrane_positions_body: FloatArray  # (n_particles, 3) m, from the CM, body axes
    energy_j: float  # total mechanical energy in the CM frame (for physics checks)

    @property
    def magnetic_field_body(self) -> FloatArray:
        from membrane_sil.quaternion import rotate_inverse

        return rotate_inverse(self.hub_attitude_eci, self.magnetic_field_eci)


class Plant(Protocol):
    """What sim_node needs from a plant."""

    @property
    def time_s(self) -> float: ...

    @property
    def loop_count(self) -> int: ...

    @property
    def particle_count(self) -> int: ...

    def truth(self) -> PlantTruth: ...

    def advance(self, duration_s: float, command: ActuatorInput) -> None:
        """Integrate from time_s to time_s + duration_s with `command` held.

        Raises `PlantStateError` if the state becomes non-finite.
        """
        ...


class PlantStateError(RuntimeError):
    """The integrated state became non-finite or left the model's validity."""
