"""Grid, element, wire and mass bookkeeping; spring constants vs thesis §3.2.1 (3-10)-(3-13) and Table 4-1."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_node.plant.geometry import PlantGeometry, build_geometry, okuizumi_spring_constants
from sim_node.plant.parameters import load_parameters


@pytest.fixture(scope="module")
def geo() -> PlantGeometry:
    return build_geometry(load_parameters())


def test_counts(geo: PlantGeometry) -> None:
    assert geo.particle_count == 221
    assert geo.triangles.shape == (400, 3)
    # 220 grid edges + 400 half-diagonals
    assert geo.element_nodes.shape[0] + geo.dropped_element_count == 620
    assert geo.dropped_element_count == 28  # both ends on the hub
    assert geo.element_nodes.shape[0] == 592
    assert geo.attached.size == 13 and geo.free.size == 208
    assert geo.wire_nodes.shape == (80, 2) and geo.joint_nodes.shape == (80, 3)
    assert np.count_nonzero(geo.joint_rest_angle_rad) == 16  # 4 corners x 4 loops
    assert geo.loop_count == 4
    assert float(geo.loop_area_m2.sum()) == pytest.approx(225.0)


def test_masses(geo: PlantGeometry) -> None:
    assert geo.membrane_mass_kg.sum() == pytest.approx(2.39625, rel=1e-9)  # 15^2 x 1420 x 7.5e-6
    wire_mass = 120.0 * 8960.0 * 5e-3 * 18e-6  # layout A: 120 m of ribbon
    assert geo.wire_mass_kg.sum() == pytest.approx(wire_mass, rel=1e-9)
    assert wire_mass == pytest.approx(0.0968, rel=1e-3)
    assert geo.membrane_mass_kg.max() == pytest.approx(0.01598, rel=1e-3)  # interior grid node
    assert geo.membrane_mass_kg.min() == pytest.approx(0.00399, rel=1e-3)  # membrane corner


def test_hub_lumping(geo: PlantGeometry) -> None:
    m_att = geo.particle_mass_kg[geo.attached].sum()
    assert geo.hub_mass_kg == pytest.approx(295.0 + m_att)
    assert geo.hub_mass_kg == pytest.approx(295.19, abs=0.01)
    np.testing.assert_allclose(np.diag(geo.hub_inertia_kg_m2), [63.14, 63.14, 94.89], atol=0.01)
    np.testing.assert_allclose(geo.hub_centre_of_mass_body, 0.0, atol=1e-12)  # symmetric layout A
    pos = geo.rest_positions_body
    i_s = 94.4 + float((geo.particle_mass_kg * (pos[:, 0] ** 2 + pos[:, 1] ** 2)).sum())
    assert i_s == pytest.approx(190.0, abs=1.0)  # thesis (3-81): I_S ~ 190 kg m^2


def test_okuizumi_triangle_constants() -> None:
    # the cell triangle: legs 1.0607 m, hypotenuse 1.5 m (notes: 9.79e3 / 4.93e3 N/m)
    tri = np.array([[0.0, 0.0, 0.0], [1.5, 0.0, 0.0], [0.75, 0.75, 0.0]])
    k = okuizumi_spring_constants(tri, 3.2e9, 7.5e-6, 0.34)
    assert k[2] == pytest.approx(4933.5, abs=0.5)  # hypotenuse (opposite vertex 3)
    assert k[0] == pytest.approx(9793.4, abs=0.5) and k[1] == pytest.approx(k[0])
    # equilateral, nu = 1/3: k = sqrt(3)/4 E h (classical triangular lattice)
    eq = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, math.sqrt(3) / 2, 0.0]])
    np.testing.assert_allclose(
        okuizumi_spring_constants(eq, 1.0, 1.0, 1.0 / 3.0), math.sqrt(3) / 4, rtol=1e-12
    )


def test_assembled_springs_dampers_buckling(geo: PlantGeometry) -> None:
    k, l0 = geo.element_stiffness_n_m, geo.element_rest_length_m
    grid_edge = np.isclose(l0, 1.5)
    boundary = np.isclose(k, 4933.5, atol=1.0)
    assert set(np.round(k[grid_edge])) == {4934.0, 9867.0}  # boundary / interior grid edge
    np.testing.assert_allclose(k[~grid_edge], 19586.7, atol=0.5)  # half-diagonal, 2 triangles
    assert np.count_nonzero(boundary & grid_edge) == 40
    c = geo.element_damping_n_s_m
    assert 0.2 < c.min() < c.max() < 1.0  # c = 2 zeta sqrt(k m_bar): 0.24 .. 0.91 N s/m
    np.testing.assert_allclose(geo.element_buckling_length_m[grid_edge], 100 * math.pi**2 * 7.5e-6**2 / 18.0)
    np.testing.assert_allclose(geo.wire_stiffness_n_m, 1.3e11 * 9e-8 / 1.5)  # 7.8e3 N/m
    assert set(np.round(geo.joint_stiffness_n_m_rad, 12)) == {
        round(1.3e11 * 5e-3 * 18e-6**3 / 12 / 1.5, 12),
        round(1.3e11 * 18e-6 * 5e-3**3 / 12 / 1.5, 12),
    }


def test_wire_loops_counter_clockwise(geo: PlantGeometry) -> None:
    pos = geo.rest_positions_body
    for loop in range(4):
        seg = geo.wire_nodes[geo.wire_loop == loop]
        a, b = pos[seg[:, 0]], pos[seg[:, 1]]
        signed_area = 0.5 * float(np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]))
        assert signed_area == pytest.approx(56.25)  # positive: CCW, loop dipole along +z_b


def test_wire_mass_can_be_scaled_to_table_value() -> None:
    geo = build_geometry(load_parameters(overrides={"wire.total_mass_kg": 0.090}))
    assert geo.wire_mass_kg.sum() == pytest.approx(0.090, rel=1e-12)


def test_loop_corner_off_grid_is_rejected() -> None:
    with pytest.raises(ValueError, match="not a grid node"):
        build_geometry(load_parameters(overrides={"wire.loops_m": [[0.0, 0.0, 7.0, 7.5]]}))
