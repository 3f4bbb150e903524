import math

import numpy as np
import pytest

from sil.scenario import load_scenario
from sim_node.plant_factory import make_plant
from sim_node.stepper import Stepper
from tests.conftest import ROOT


@pytest.fixture
def stepper() -> Stepper:
    scn = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml", ["plant_model=standin"])
    plant = make_plant("standin", scn.plant_params, scn.data["orbit"], scn.data["initial"])
    return Stepper(plant, 0.1, 1.0)


def test_step_bookkeeping(stepper: Stepper) -> None:
    assert stepper.step_count == 10
    while not stepper.finished:
        stepper.advance()
    assert stepper.step == 10
    assert stepper.truth().time_s == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("dipole", "currents", "fragment"),
    [
        ([math.nan, 0, 0], [0, 0, 0, 0], "non-finite"),
        ([0, 0, 0], [0, math.inf, 0, 0], "non-finite"),
        ([0, 0, 0], [0, 0, 0], "expected 4"),
        ([1e9, 0, 0], [0, 0, 0, 0], "beyond"),
        ([0, 0, 0], [0, 0, 0, 1e6], "beyond"),
    ],
)
def test_bad_commands_rejected_and_last_valid_held(stepper: Stepper, dipole, currents, fragment) -> None:
    assert stepper.accept_command([10.0, 0.0, 0.0], [1.0, 1.0, 1.0, 1.0]) == ""
    reason = stepper.accept_command(dipole, currents)
    assert fragment in reason
    assert stepper.counters.rejected_commands == 1
    np.testing.assert_array_equal(stepper.applied.mtq_dipole_body, [10.0, 0.0, 0.0])
    np.testing.assert_array_equal(stepper.applied.loop_currents, [1.0, 1.0, 1.0, 1.0])


def test_misses_are_counted(stepper: Stepper) -> None:
    stepper.miss()
    stepper.advance()
    stepper.miss()
    assert stepper.counters.lockstep_misses == 2
    assert stepper.counters.missed_steps == [0, 1]
