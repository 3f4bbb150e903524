import numpy as np

from membrane_sil.vec3 import cross


def test_cross_is_numpys_bit_for_bit() -> None:
    rng = np.random.default_rng(7)
    for _ in range(20000):
        a = rng.normal(size=3) * 10.0 ** rng.uniform(-9, 9)
        b = rng.normal(size=3) * 10.0 ** rng.uniform(-9, 9)
        assert cross(a, b).tobytes() == np.cross(a, b).tobytes()
    z = [0.0, 0.0, 1.0]
    b = np.array([-0.0, 2.5, -1e-300])
    assert cross(z, b).tobytes() == np.cross(z, b).tobytes()  # lists, signed zeros, tiny values
    assert cross(b, b).tobytes() == np.cross(b, b).tobytes()
