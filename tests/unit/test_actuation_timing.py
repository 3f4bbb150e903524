"""The flight software's command in force follows the lockstep's actuation delay (FDIR's MTQ check and the
magnetometer compensation compare with it): with d = 1 the newest command has not acted yet."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from acs_node.flight_software import FlightSoftware
from acs_node.inputs import SensorFrame
from membrane_sil import params as P
from tests.conftest import ROOT

ACS = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")


@pytest.mark.parametrize("delay", [0, 1])
def test_command_in_force_is_the_one_issued_delay_cycles_before_the_newest(delay: int) -> None:
    params = copy.deepcopy(ACS) | {"actuation_delay_steps": delay}
    params["open_loop"] = {"enabled": True, "mtq_dipole_am2": [1.0, 2.0, 3.0], "loop_current_a": 0.5}
    fs = FlightSoftware(params, 0.1)
    assert np.array_equal(fs.mtq_in_force, np.zeros(3))  # before any command: nothing acts
    issued = []
    for k, dipole in enumerate(([1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0])):
        params["open_loop"]["mtq_dipole_am2"] = dipole
        issued.append(fs.step(SensorFrame(time_ns=k * 100_000_000, step=k)).mtq_dipole)
        assert np.array_equal(fs.mtq_in_force, issued[-1 - delay] if len(issued) > delay else np.zeros(3))
    assert not fs.modes.fdir_events
