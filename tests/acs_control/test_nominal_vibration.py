"""NOMINAL membrane-vibration suppression: the vibration-free feed-forward torque split (docs/control.md).

Fast: the linear-model analysis (torque balance of the precession load, the forced corner amplitude of
the thesis split vs the vibration-free split), the façade default, and 150 s of NOMINAL on the fast
plant (`scaled_inplane`) with truth feedback. Slow (MEMBRANE_SIL_SLOW=1): one orbit (6300 s).
"""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.config import load_control_params
from acs_node.control.controller import Controllers
from acs_node.control.feedforward import EarthPointingFeedForward, vibration_free_loop_share
from acs_node.control.law import ControlInput
from acs_node.control.membrane_model import MembraneModel
from membrane_sil import membrane_layout
from membrane_sil.commands import NOMINAL
from tests.acs_control.closed_loop_check import run
from tests.acs_control.orbits import circular_orbit


def test_precession_load_torque_is_minus_hdot(model: MembraneModel) -> None:
    """The generalised inertial load of the turning reference carries the torque I_S ω_s ẑ × ν (5-2)+(5-3)."""
    nu = np.array([1.0e-3, 0.0, 0.0])
    torque = model.rigid_rotation_map().T @ model.precession_load_q(nu)
    expect = model.inertia_spin * model.spin_rate * np.cross([0.0, 0.0, 1.0], nu)
    assert torque == pytest.approx(expect, rel=1e-9, abs=1e-12)


def test_vibration_free_split_from_linear_model(model: MembraneModel) -> None:
    cam = membrane_layout.edge_indices()
    split = vibration_free_loop_share(model, cam)
    # thesis split (κ = 1): 0.22 m forced corner amplitude (plant through the graph: 0.30 m max)
    assert split.amplitude_thesis_m == pytest.approx(0.217, abs=0.01)
    assert 0.8 < split.loop_share < 0.95
    assert split.amplitude_split_m < 0.3 * split.amplitude_thesis_m
    corners = vibration_free_loop_share(model, membrane_layout.corner_indices())
    assert corners.amplitude_split_m < 1e-3 and abs(corners.loop_share - split.loop_share) < 0.05


@pytest.mark.parametrize("inc_deg", [0.0, 10.0])
def test_split_keeps_the_feedforward_torque(model: MembraneModel, inc_deg: float) -> None:
    """Any κ keeps m_bz + A_w I (the total torque of (5-9)+(5-10)); κ < 1 moves torque to the MTQ."""
    r, v = circular_orbit(inc_deg)
    th = EarthPointingFeedForward(model).compute(r, v)
    vf = EarthPointingFeedForward(model, loop_share=0.875).compute(r, v)
    a_w = model.total_loop_area_m2
    assert vf.mtq_z_am2 + a_w * vf.current_a == pytest.approx(th.mtq_z_am2 + a_w * th.current_a, rel=1e-12)
    assert vf.current_a == pytest.approx(0.875 * th.current_a, rel=1e-12)
    assert vf.mtq_z_am2 > th.mtq_z_am2


def test_nominal_default_is_vibration_free() -> None:
    ctl = Controllers(load_control_params())
    assert ctl.split is not None and ctl.ff.loop_share == pytest.approx(ctl.split.loop_share)
    r, v = circular_orbit(0.0)
    b = np.array([0.0, 0.0, 0.0])
    q = np.array([0.0, 0.0, 0.0, 1.0])
    cmd = ctl.command(NOMINAL, ControlInput(q, np.array([0.0, 0.0, 0.1]), b, r, v, 0.0))
    m, cur, sat, diag = cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated, cmd.diagnostics
    assert diag["ff_loop_share"] < 0.95 and not sat
    assert 530.0 < diag["ff_mtq_z_am2"] < 580.0 and 1.8 < diag["ff_current_a"] < 2.0
    assert m[2] == pytest.approx(diag["ff_mtq_z_am2"]) and cur == pytest.approx(diag["ff_current_a"])
    thesis = Controllers({"nominal": {"feedforward_split": "thesis"}})
    assert thesis.ff.loop_share == 1.0 and thesis.split is None
    fixed = Controllers({"nominal": {"loop_share": 0.9}})
    assert fixed.ff.loop_share == 0.9
    with pytest.raises(ValueError):
        Controllers({"nominal": {"feedforward_split": "bogus"}})


def test_nominal_corner_150s_fast_plant() -> None:
    """150 s on the fast plant: the thesis split reaches 0.277 m here (at 149 s), the split < 0.17 m."""
    res = run("nominal", 150.0, log_every_s=50.0, verbose=False, formulation="scaled_inplane", acs_yaml=True)
    assert res.corner_max_m < 0.17
    assert res.error_max_deg < 0.3
    assert res.mtq_max <= 1000.0 + 1e-9 and res.current_max <= 5.0 + 1e-12


@pytest.mark.slow
def test_nominal_one_orbit_fast_plant_slow() -> None:
    res = run(
        "nominal", 6300.0, log_every_s=100.0, verbose=False, formulation="scaled_inplane", acs_yaml=True
    )
    assert res.error_max_deg < 0.5
    assert res.corner_max_m < 0.20  # issue 4: < 1.5 % of 15 m = 0.225 m
