"""The allocation's pseudo-inverse gives numpy.linalg.pinv's bits: full rank, rank-deficient (the cut-off
applies), row-weighted and empty matrices of the controllers' shapes."""

from __future__ import annotations

import numpy as np
import pytest

from acs_node.control.allocation import pinv


@pytest.mark.parametrize("shape", [(3, 4), (3, 7), (6, 7), (4, 3), (1, 1)])
def test_pinv_is_numpys_bit_for_bit(shape: tuple[int, int]) -> None:
    rng = np.random.default_rng(sum(shape))
    for scale in (1e-9, 1.0, 1e6):
        a = scale * rng.normal(size=shape)
        assert np.array_equal(pinv(a, 1e-6), np.linalg.pinv(a, rcond=1e-6))


def test_the_cut_off_drops_the_small_singular_values_as_numpy_does() -> None:
    rng = np.random.default_rng(1)
    a = rng.normal(size=(3, 5))
    a[2] = a[0] + 1e-9 * a[1]  # third singular value ~1e-9 of the first: below rcond 1e-6
    got = pinv(a, 1e-6)
    assert np.array_equal(got, np.linalg.pinv(a, rcond=1e-6))
    assert np.linalg.matrix_rank(got, tol=1e-6 * np.linalg.norm(got, 2)) == 2


def test_an_empty_matrix_has_an_empty_transposed_pseudo_inverse() -> None:
    assert pinv(np.zeros((3, 0)), 1e-6).shape == (0, 3)
