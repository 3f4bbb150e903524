import numpy as np
import pytest

from membrane_sil import quaternion as Q

rng = np.random.default_rng(7)


def random_q() -> np.ndarray:
    return Q.normalize(rng.normal(size=4))


def test_rotation_about_z_maps_x_to_y() -> None:
    q = Q.from_axis_angle([0, 0, 1], np.pi / 2)
    np.testing.assert_allclose(Q.rotate(q, [1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_product_composes_rotations_hamilton_order() -> None:
    p, q = random_q(), random_q()
    v = rng.normal(size=3)
    np.testing.assert_allclose(Q.rotate(Q.multiply(p, q), v), Q.rotate(p, Q.rotate(q, v)), atol=1e-12)


def test_matrix_roundtrip_and_inverse() -> None:
    for _ in range(50):
        q = random_q()
        q = q if q[3] >= 0 else -q
        np.testing.assert_allclose(Q.from_matrix(Q.to_matrix(q)), q, atol=1e-12)
        v = rng.normal(size=3)
        np.testing.assert_allclose(Q.rotate_inverse(q, Q.rotate(q, v)), v, atol=1e-12)


def test_rotation_vector_roundtrip() -> None:
    for phi in (np.array([1e-10, 0, 0]), rng.normal(size=3), np.array([0, 0, 3.0])):
        np.testing.assert_allclose(Q.to_rotation_vector(Q.from_rotation_vector(phi)), phi, atol=1e-12)


def test_angle_between_ignores_sign() -> None:
    q = random_q()
    dq = Q.from_axis_angle([1, 2, 3], 0.3)
    assert Q.angle_between(q, -Q.multiply(q, dq)) == pytest.approx(0.3, abs=1e-12)


def test_shuster_boundary_is_conjugate() -> None:
    # Shuster's q(A->B) is passive: v_B = A(q) v_A. Ours rotates B vectors into A.
    q_ours = Q.from_axis_angle([0, 0, 1], 0.4)
    q_shuster = Q.conjugate(q_ours)
    np.testing.assert_allclose(Q.from_shuster(q_shuster), q_ours)


def test_normalize_rejects_zero() -> None:
    with pytest.raises(ValueError):
        Q.normalize([0, 0, 0, 0])


def test_membrane_layout() -> None:
    from membrane_sil import membrane_layout as L

    p = L.design_positions()
    assert p.shape == (221, 3) == (L.particle_count(), 3)
    np.testing.assert_allclose(
        p[L.corner_indices()], [[-7.5, -7.5, 0], [7.5, -7.5, 0], [-7.5, 7.5, 0], [7.5, 7.5, 0]]
    )
    np.testing.assert_allclose(p[1], [-6.0, -7.5, 0.0])  # j runs along x
    np.testing.assert_allclose(p[121], [-6.75, -6.75, 0.0])  # first cell centre
    assert len(L.edge_indices()) == 40
