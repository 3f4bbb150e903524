"""Force kernels are the negative gradient of the elastic energy (incl. the restoring bending sign)."""

from __future__ import annotations

import numpy as np
import pytest

from sim_node.plant.forces import elastic_energy, structural_forces, with_elements
from sim_node.plant.membrane_plant import MembranePlant


@pytest.fixture(scope="module")
def plant() -> MembranePlant:
    return MembranePlant.from_yaml(initial_tilt_deg=0.0)


def _perturbed(plant: MembranePlant) -> np.ndarray:
    pos = plant.equilibrium.positions_body.copy()
    k = np.arange(pos.shape[0], dtype=float)
    pos[:, 2] += 2e-3 * np.sin(0.7 * k)  # deterministic out-of-plane ripple
    pos[:, :2] += 3e-4 * np.cos(1.3 * k)[:, None] * np.array([1.0, -0.5])
    return pos


def _check_gradient(model, pos: np.ndarray, nodes: list[int], step: float, rtol: float) -> None:
    frc = np.zeros_like(pos)
    structural_forces(pos, np.zeros_like(pos), model, frc, False)
    for node in nodes:
        for c in range(3):
            plus, minus = pos.copy(), pos.copy()
            plus[node, c] += step
            minus[node, c] -= step
            grad = (elastic_energy(plus, model) - elastic_energy(minus, model)) / (2 * step)
            assert frc[node, c] == pytest.approx(-grad, rel=rtol, abs=1e-9 * np.abs(frc).max())


def test_bending_force_is_restoring_gradient(plant: MembranePlant) -> None:
    m = plant.kernel_model
    bending_only = with_elements(m, element_stiffness=np.zeros_like(m.element_stiffness))._replace(
        wire_stiffness=np.zeros_like(m.wire_stiffness)
    )
    corner = int(plant.geometry.joint_nodes[np.argmax(plant.geometry.joint_rest_angle_rad), 1])
    straight = int(plant.geometry.joint_nodes[1, 1])
    _check_gradient(bending_only, _perturbed(plant), [corner, straight], 1e-7, 1e-5)


def test_spring_forces_are_energy_gradient(plant: MembranePlant) -> None:
    """Linear branch everywhere (l_cr made huge) so that finite differences never straddle the 3 nm kink."""
    m = plant.kernel_model
    no_kink = with_elements(m, element_buckling_length=np.ones_like(m.element_buckling_length))._replace(
        bending_on=False
    )
    free_nodes = [int(n) for n in plant.geometry.free[[0, 50, 120, 200]]]
    _check_gradient(no_kink, _perturbed(plant), free_nodes, 1e-7, 1e-6)


def test_buckling_plateau_force(plant: MembranePlant) -> None:
    """Compressed beyond l_cr: constant -k l_cr along d (3-8); the energy is linear in l there."""
    m = plant.kernel_model._replace(bending_on=False)
    pos = plant.geometry.rest_positions_body.copy()
    wire_nodes = set(m.wire_nodes.ravel().tolist())
    e = next(k for k, (a, b) in enumerate(m.element_nodes) if a not in wire_nodes and b not in wire_nodes)
    i, j = (int(v) for v in m.element_nodes[e])
    shift = 1e-4 * (pos[j] - pos[i]) / np.linalg.norm(pos[j] - pos[i])
    pos[j] -= shift  # shorten element e by 0.1 mm >> l_cr
    frc = np.zeros_like(pos)
    structural_forces(pos, np.zeros_like(pos), m, frc, False)
    d = (pos[j] - pos[i]) / np.linalg.norm(pos[j] - pos[i])
    expected = -m.element_stiffness[e] * m.element_buckling_length[e] * d
    # node i's other elements are at their rest length: they add no force
    np.testing.assert_allclose(frc[i], expected, rtol=1e-9, atol=1e-15)
