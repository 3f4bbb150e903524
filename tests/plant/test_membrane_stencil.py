"""The vectorised membrane kernel (stencil runs) against a plain per-element loop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_node.plant.forces import membrane_forces, structural_forces
from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant.membrane_stencil import build_membrane_stencil


@pytest.fixture(scope="module")
def plant() -> MembranePlant:
    return MembranePlant.from_yaml(initial_tilt_deg=0.0)


def _state(plant: MembranePlant) -> tuple[np.ndarray, np.ndarray]:
    pos = plant.equilibrium.positions_body.copy()
    k = np.arange(pos.shape[0], dtype=float)
    pos[:, 2] += 2e-3 * np.sin(0.7 * k)
    pos[:, :2] += 1e-6 * np.cos(1.3 * k)[:, None] * np.array([1.0, -0.5])  # some elements slack
    vel = 1e-3 * np.stack([np.sin(0.3 * k), np.cos(0.5 * k), np.sin(0.9 * k)], axis=1)
    return pos, vel


def _per_element(plant: MembranePlant, pos: np.ndarray, vel: np.ndarray) -> np.ndarray:
    """(3-8), (3-9) element by element, straight from the geometry, with the kernel's own scalar
    arithmetic (the force's rounding floor is k * eps * l0 ~ 7e-12 N; only the summation order
    may differ)."""
    g = plant.geometry
    frc = np.zeros_like(pos)
    for e, (i, j) in enumerate(g.element_nodes):
        dx0, dx1, dx2 = (float(pos[j, c] - pos[i, c]) for c in range(3))
        length = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        inv = 1.0 / length
        d = (dx0 * inv, dx1 * inv, dx2 * inv)
        stretch = length - g.element_rest_length_m[e]
        lcr = g.element_buckling_length_m[e]
        f = g.element_stiffness_n_m[e] * (stretch if stretch > -lcr else -lcr)
        f += g.element_damping_n_s_m[e] * sum(d[c] * (vel[j, c] - vel[i, c]) for c in range(3))
        for c in range(3):
            frc[i, c] += f * d[c]
            frc[j, c] -= f * d[c]
    return frc


def test_every_element_has_its_own_slot_and_padding_is_inert(plant: MembranePlant) -> None:
    g = plant.geometry
    st = build_membrane_stencil(
        plant.params.membrane.cells_per_side,
        g.particle_count,
        g.element_nodes,
        g.element_stiffness_n_m,
        g.element_damping_n_s_m,
        g.element_rest_length_m,
        g.element_buckling_length_m,
    )
    assert np.unique(st.element_slot).size == g.element_nodes.shape[0] == 592
    not_elements = np.setdiff1d(np.arange(st.stiffness.size), st.element_slot)
    assert np.all(st.stiffness[not_elements] == 0.0) and np.all(st.damping[not_elements] == 0.0)
    assert st.runs[:, 2].sum() == st.stiffness.size


def test_stencil_kernel_equals_the_per_element_loop(plant: MembranePlant) -> None:
    pos, vel = _state(plant)
    expected = _per_element(plant, pos, vel)
    got = np.zeros_like(pos)
    membrane_forces(pos, vel, plant.kernel_model, got, True)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-14)  # forces ~0.1 N
    g = plant.geometry
    slack = np.linalg.norm(pos[g.element_nodes[:, 1]] - pos[g.element_nodes[:, 0]], axis=1)
    slack = slack - g.element_rest_length_m < -g.element_buckling_length_m
    assert 0 < slack.sum() < slack.size  # both branches of the tension-only law were exercised


def test_bending_series_branch_matches_atan2() -> None:
    """phi / sin(phi) by the series (sin phi < 0.03) equals atan2(sin, cos) / sin to rounding."""
    for phi in (1e-6, 1e-3, 0.01, 0.0299):
        sn2 = np.sin(phi) ** 2
        series = 1.0 + sn2 * (1 / 6 + sn2 * (3 / 40 + sn2 * (5 / 112 + sn2 * (35 / 1152))))
        assert series == pytest.approx(np.arctan2(np.sin(phi), np.cos(phi)) / np.sin(phi), rel=2e-16)


def test_structural_forces_sum_to_zero(plant: MembranePlant) -> None:
    """Internal forces: no net force on the whole membrane (momentum conservation)."""
    pos, vel = _state(plant)
    frc = np.zeros_like(pos)
    structural_forces(pos, vel, plant.kernel_model, frc, True)
    assert np.abs(frc.sum(axis=0)).max() < 1e-12 * np.abs(frc).max() * frc.shape[0]
