"""The control-law interface (acs_node/control/law.py): the mode -> law map, the command's shapes, and the
façade giving the same numbers as the law called directly."""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.controller import Controllers
from acs_node.control.law import ControlCommand, ControlInput, ControlLaw
from membrane_sil.commands import MANEUVER, MODE_NAMES, NOMINAL, SAFE
from tests.acs_control.orbits import circular_orbit

# one worker computes the module fixture once (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("law_interface_model")


@pytest.fixture(scope="module")
def pair() -> tuple[Controllers, Controllers]:
    """Two independent façades (each law is stateful): one driven through `command`, one directly."""
    return Controllers(), Controllers()


def _inputs(steps: int = 5) -> list[ControlInput]:
    r, v = circular_orbit(30.0)
    half = np.radians(4.0)
    q = np.array([np.sin(half), 0.0, 0.0, np.cos(half)])  # body -> eci: 8 deg about x
    out = []
    for k in range(steps):
        w = np.array([1e-3 * np.cos(0.3 * k), -2e-3, 0.1 + 1e-3 * k])
        b = np.array([2.0e-5, -1.0e-5 + 1e-6 * k, -1.9e-5])
        target = np.array([0.0, 0.17, 0.98]) / np.linalg.norm([0.0, 0.17, 0.98])
        out.append(ControlInput(q, w, b, r, v, 0.1 * k, target_spin_axis_eci=target))
    return out


def test_every_mode_has_a_law(pair: tuple[Controllers, Controllers]) -> None:
    ctl, _ = pair
    assert set(ctl.laws) == set(MODE_NAMES)
    for mode in MODE_NAMES:
        law: ControlLaw = ctl.law(mode)
        assert callable(law.command) and callable(law.reset)
    with pytest.raises(ValueError, match="no control law"):
        ctl.law(max(MODE_NAMES) + 1)


@pytest.mark.parametrize("mode", sorted(MODE_NAMES))
def test_each_law_returns_a_finite_command(pair: tuple[Controllers, Controllers], mode: int) -> None:
    ctl, _ = pair
    for inp in _inputs(3):
        cmd = ctl.command(mode, inp)
        assert isinstance(cmd, ControlCommand)
        assert cmd.mtq_dipole_body_am2.shape == (3,) and cmd.loop_currents_a.shape == (ctl.n_loops,)
        assert np.all(np.isfinite(cmd.mtq_dipole_body_am2)) and np.all(np.isfinite(cmd.loop_currents_a))
        assert isinstance(cmd.saturated, bool)
        assert cmd.diagnostics["mode"] == MODE_NAMES[mode].lower()
        assert np.all(np.abs(cmd.mtq_dipole_body_am2) <= 1000.0 + 1e-9)
        assert np.all(np.abs(cmd.loop_currents_a) <= 5.0 + 1e-12)
    if mode == SAFE:
        assert np.all(cmd.loop_currents_a == 0.0)


def test_facade_equals_the_law_called_directly() -> None:
    """Same sequence of modes and inputs: `command(mode, inp)` and `laws[mode].command(inp)` (with the
    resets on mode changes done by hand) give exactly the same numbers."""
    facade, direct = Controllers(), Controllers()
    last = None
    for mode in (SAFE, MANEUVER, MANEUVER, NOMINAL, MANEUVER):
        for inp in _inputs(3):
            a = facade.command(mode, inp)
            if mode != last:
                for law in direct.laws.values():
                    law.reset()
                last = mode
            b = direct.laws[mode].command(inp)
            assert np.array_equal(a.mtq_dipole_body_am2, b.mtq_dipole_body_am2)
            assert np.array_equal(a.loop_currents_a, b.loop_currents_a)
            assert a.saturated == b.saturated
            assert a.diagnostics.keys() == b.diagnostics.keys()
            for key, value in a.diagnostics.items():
                assert np.array_equal(value, b.diagnostics[key]), key


def test_mode_change_resets_the_integrals() -> None:
    ctl = Controllers()
    for inp in _inputs(4):
        ctl.command(MANEUVER, inp)
    assert np.any(ctl.pid["maneuver"].integral != 0.0)
    ctl.command(SAFE, _inputs(1)[0])
    assert np.all(ctl.pid["maneuver"].integral == 0.0) and ctl.pid["maneuver"]._t_prev is None


def test_control_input_checks_shapes() -> None:
    r, v = circular_orbit(0.0)
    q, w, b = np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.ones(3)
    inp = ControlInput(q, w, b, r, v, 1)
    assert inp.time_s == 1.0 and isinstance(inp.time_s, float) and inp.target_spin_axis_eci is None
    with pytest.raises(ValueError, match="attitude_body_to_eci"):
        ControlInput(np.zeros(3), w, b, r, v, 0.0)
    with pytest.raises(ValueError, match="target_spin_axis_eci"):
        ControlInput(q, w, b, r, v, 0.0, target_spin_axis_eci=np.zeros(2))
