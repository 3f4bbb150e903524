"""Closed loop with the nonlinear plant and TRUTH feedback (test-only; acs_node uses no truth).

Fast: 100 s of MANEUVER from a 10° tilt (i = 99.5°, orbit-plane start) — the error decreases and the
limits hold. Slow (MEMBRANE_SIL_SLOW=1): the 3600 s MANEUVER toward < 0.1° and NOMINAL Earth pointing at
i = 0 within 0.5° of nadir with the corner below 0.20 m (one orbit: test_nominal_vibration.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.controller import Controllers
from acs_node.control.law import ControlInput
from membrane_sil.commands import MANEUVER, NOMINAL, SAFE
from tests.acs_control.closed_loop_check import run


def test_facade_api_shapes_and_limits() -> None:
    ctl = Controllers()
    q = np.array([0.0, 0.0, 0.0, 1.0])
    r, v = np.array([7.371e6, 0.0, 0.0]), np.array([0.0, 7350.0, 0.0])
    b = np.array([2e-5, -1e-5, -1.9e-5])
    w = np.array([0.0, 0.0, 0.1])
    inp = ControlInput(q, w, b, r, v, 0.0, target_spin_axis_eci=np.array([0.0, 0.17, 0.98]))
    for mode in (SAFE, NOMINAL, MANEUVER):
        cmd = ctl.command(mode, inp)
        m, cur = cmd.mtq_dipole_body_am2, cmd.loop_currents_a
        assert m.shape == (3,) and cur.shape == (4,) and isinstance(cmd.saturated, bool)
        assert "mode" in cmd.diagnostics
        assert np.all(np.abs(m) <= 1000.0 + 1e-9) and np.all(np.abs(cur) <= 5.0 + 1e-12)
    assert np.all(ctl.command(SAFE, ControlInput(q, w, b, r, v, 0.0)).loop_currents_a == 0.0)


def test_maneuver_error_decreases_100s() -> None:
    res = run("maneuver", 100.0, log_every_s=20.0, verbose=False)
    assert res.error_deg[0] == pytest.approx(10.0, abs=1e-6)
    assert res.error_deg[-1] < 9.3
    assert res.mtq_max <= 1000.0 + 1e-9 and res.current_max <= 5.0 + 1e-12


@pytest.mark.slow
def test_maneuver_converges_slow() -> None:
    res = run("maneuver", 3600.0, log_every_s=100.0, verbose=False)
    assert res.error_deg[-1] < 0.5  # thesis: < 0.1° at 3300 s without actuator limits
    assert min(res.error_deg) < 0.5


@pytest.mark.slow
def test_nominal_earth_pointing_slow() -> None:
    res = run("nominal", 900.0, log_every_s=25.0, verbose=False)  # reference plant formulation
    assert res.error_max_deg < 0.5  # thesis V26: 0.371°
    assert res.corner_max_m < 0.20  # vibration-free split (thesis split: 0.26-0.28 m)
