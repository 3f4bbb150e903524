"""The flight software's linear model: geometry, inertias, V1–V2 eigenvalues, modal structure."""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.config import DEFAULT_VEHICLE_YAML, load_yaml
from acs_node.control.membrane_model import MembraneModel, okuizumi_constants


@pytest.fixture(scope="module")
def model() -> MembraneModel:
    return MembraneModel.from_yaml()


def test_okuizumi_triangle_constants() -> None:
    p = np.array([[0.0, 0.0, 0.0], [1.5, 0.0, 0.0], [0.75, 0.75, 0.0]])
    k = okuizumi_constants(p, 3.2e9 * 7.5e-6, 0.34)
    assert k[2] == pytest.approx(4933.5, rel=1e-3)  # hypotenuse (opposite vertex 3)
    assert k[0] == pytest.approx(9793.4, rel=1e-3) and k[1] == pytest.approx(9793.4, rel=1e-3)


def test_geometry_and_inertias(model: MembraneModel) -> None:
    assert len(model.design) == 221 and len(model.hub_nodes) == 13
    assert model.total_loop_area_m2 == pytest.approx(225.0)
    assert model.hub_mass == pytest.approx(295.19, abs=0.01)
    assert model.hub_inertia == pytest.approx([63.14, 63.14, 94.89], abs=0.01)
    assert model.sum_m_x2 == pytest.approx(47.7, abs=0.05)
    assert model.inertia_spin == pytest.approx(189.7, abs=0.1)
    assert model.inertia_transverse == pytest.approx(110.6, abs=0.1)
    assert int(model.slack.sum()) == 28  # as the plant's Newton-Raphson (docs/plant.md §5)
    assert model.tensions.max() > 0


def test_mode_order_matches_thesis_fig_4_2(model: MembraneModel) -> None:
    assert model.groups[:10] == ["uh", "uh", "ur", "ur", "ua", "ua", "um", "ua", "ua", "um"]
    assert model.eigenvalues[:2] == pytest.approx([-0.01, -0.01], abs=1e-9)
    assert model.eigenvalues[2:4] == pytest.approx([0.0, 0.0], abs=1e-8)


def test_v1_out_of_plane_vibration_eigenvalues(model: MembraneModel) -> None:
    lam = model.eigenvalues[model.group_indices("um")]
    assert lam == pytest.approx([0.00790, 0.0200], rel=0.07)  # V1 (ours: 0.00840, 0.0189)


def test_v2_rotational_vibration_frequencies(model: MembraneModel) -> None:
    ev = np.linalg.eigvals(model.state_matrix(model.group_indices("ua")))
    freqs = np.sort(np.abs(ev.imag))[::2]
    assert freqs == pytest.approx([0.0567, 0.1, 0.108, 0.114], rel=0.04)  # V2
    assert freqs[1] == pytest.approx(model.spin_rate, rel=1e-3)  # inertially fixed tilt
    assert np.max(np.abs(ev.real)) < 1e-9


def test_modal_matrix_structure_v4(model: MembraneModel) -> None:
    m, c, k = model.modal_matrices(10)
    assert m == pytest.approx(np.eye(10), abs=1e-6)
    assert np.max(np.abs(k - np.diag(np.diag(k)))) < 1e-8
    assert np.max(np.abs(c + c.T)) < 1e-9


def test_ur_modes_have_no_stiffness(model: MembraneModel) -> None:
    """Modes 3-4 (out-of-plane translation, spin rotation): zero stiffness (V4)."""
    _, _, k = model.modal_matrices(4)
    assert np.abs(np.diag(k)[2:4]).max() < 1e-8


def test_model_is_the_composition_of_its_modules(model: MembraneModel) -> None:
    """The concern modules, called on the model's own pieces, give the model's arrays exactly."""
    from acs_node.control.membrane_equilibrium import solve_equilibrium
    from acs_node.control.membrane_geometry import build_geometry
    from acs_node.control.membrane_linearisation import measurement_matrix, n_q

    geo = build_geometry(load_yaml(DEFAULT_VEHICLE_YAML))
    assert np.array_equal(geo.masses, model.masses) and geo.elements == model.elements
    eq = solve_equilibrium(geo.design, geo.masses, geo.free_nodes, geo.hub_mass, geo.elements, geo.spin_rate)
    assert np.array_equal(eq.positions, model.equilibrium) and np.array_equal(eq.slack, model.slack)
    assert n_q(geo) == model.n_q == model.M.shape[0] == model.Phi.shape[0]
    idx = np.array([0, 20, 220], dtype=np.int64)
    assert np.array_equal(
        measurement_matrix(geo, model.equilibrium, model.J_nodes, idx), model.measurement_matrix(idx)
    )
