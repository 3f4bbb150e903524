"""Lockstep stepping of a plant: step bookkeeping, command validation, miss accounting.

ROS-free. The adapter publishes `truth()` for step k, hands the command stamped k to
`accept_command` (or calls `miss` when it did not come in time) and then `advance()`s to k+1.
A bad command (non-finite, wrong length, absurd magnitude) is rejected: the last valid
command is held and the rejection counted, never silently applied.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim_node.actuator_faults import ActuatorFaults
from sim_node.plant_interface import ActuatorInput, FloatArray, Plant, PlantTruth

# Beyond any real actuator: the physical limits are the ACS's business, these only catch garbage.
ABSURD_DIPOLE_AM2 = 1.0e5
ABSURD_CURRENT_A = 1.0e3


@dataclass
class StepCounters:
    lockstep_misses: int = 0
    rejected_commands: int = 0
    last_rejection: str = ""
    missed_steps: list[int] = field(default_factory=list)


class Stepper:
    def __init__(
        self, plant: Plant, period_s: float, duration_s: float, faults: ActuatorFaults | None = None
    ) -> None:
        if period_s <= 0 or duration_s <= 0:
            raise ValueError("period_s and duration_s must be > 0")
        self.plant = plant
        self.period_s = period_s
        self.step_count = round(duration_s / period_s)  # steps to integrate; states 0..step_count
        self.step = 0
        self.counters = StepCounters()
        self.applied = ActuatorInput(np.zeros(3), np.zeros(plant.loop_count))  # last valid command
        self.faults = faults or ActuatorFaults([])
        self.produced = self.applied  # what the actuators really produced over the last step

    @property
    def finished(self) -> bool:
        return self.step >= self.step_count

    def time_of(self, step: int) -> float:
        return step * self.period_s

    def truth(self) -> PlantTruth:
        return self.plant.truth()

    def validate(self, mtq_dipole: FloatArray, loop_currents: FloatArray) -> str:
        """'' if the command is usable, otherwise why not."""
        m = np.asarray(mtq_dipole, dtype=float)
        i = np.asarray(loop_currents, dtype=float)
        if m.shape != (3,):
            return f"mtq_dipole has shape {m.shape}, expected (3,)"
        if i.shape != (self.plant.loop_count,):
            return f"loop_currents has {i.size} values, expected {self.plant.loop_count}"
        if not (np.all(np.isfinite(m)) and np.all(np.isfinite(i))):
            return "non-finite actuator value"
        if np.max(np.abs(m)) > ABSURD_DIPOLE_AM2:
            return f"MTQ dipole {np.max(np.abs(m)):.3g} A m^2 beyond {ABSURD_DIPOLE_AM2:g}"
        if i.size and np.max(np.abs(i)) > ABSURD_CURRENT_A:
            return f"loop current {np.max(np.abs(i)):.3g} A beyond {ABSURD_CURRENT_A:g}"
        return ""

    def accept_command(self, mtq_dipole: FloatArray, loop_currents: FloatArray) -> str:
        reason = self.validate(mtq_dipole, loop_currents)
        if reason:
            self.counters.rejected_commands += 1
            self.counters.last_rejection = f"step {self.step}: {reason}"
        else:
            self.applied = ActuatorInput(
                np.array(mtq_dipole, dtype=float), np.array(loop_currents, dtype=float)
            )
        return reason

    def miss(self) -> None:
        """No command for this step arrived in time: hold the last one and count it."""
        self.counters.lockstep_misses += 1
        if len(self.counters.missed_steps) < 1000:
            self.counters.missed_steps.append(self.step)

    def advance(self) -> None:
        t = self.time_of(self.step)
        dipole = self.faults.apply(t, self.applied.mtq_dipole_body)
        self.produced = ActuatorInput(dipole, self.faults.apply_loops(t, self.applied.loop_currents))
        self.plant.advance(self.period_s, self.produced)
        self.step += 1
