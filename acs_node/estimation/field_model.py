"""On-board geomagnetic model: the thesis's centred aligned dipole, eq. (3-28).

    B(r) = -mu0 / (4 pi |r|^5) (|r|^2 m_E - 3 (m_E . r) r),    m_E = s |m_E| z_in  (eci)

s = +1 for sign `thesis` (+z_in, the default: matches the thesis eqs. 5-6, 5-9/5-10 and the plant),
s = -1 for `physical` (-z_in, the real Earth's dipole points south). |m_E| = 7.72e22 A m^2 and
mu0 = 4 pi 1e-7 H/m (thesis Table 4-1). Evaluated at the GPS-derived position (`orbit.OrbitKnowledge`).
Independent of the plant's implementation (flight software must not import sim_node).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
SIGNS = {"thesis": 1.0, "physical": -1.0}


class DipoleFieldModel:
    def __init__(
        self, dipole_moment_a_m2: float = 7.72e22, sign: str = "thesis", mu0: float = 4.0e-7 * math.pi
    ) -> None:
        if sign not in SIGNS:
            raise ValueError(f"field sign must be one of {', '.join(SIGNS)}, got {sign!r}")
        self.sign = sign
        self.k = mu0 / (4.0 * math.pi) * SIGNS[sign] * float(dipole_moment_a_m2)  # T m^3 (signed m_z)

    def field_eci(self, r_eci: ArrayLike) -> FloatArray:
        """B (T, eci) at position r (m, eci, from the Earth centre)."""
        x, y, z = (float(c) for c in np.asarray(r_eci, dtype=float))
        r2 = x * x + y * y + z * z
        if not r2 > 0.0:
            raise ValueError("field model evaluated at the Earth centre")
        r5 = r2 * r2 * math.sqrt(r2)
        c = self.k / r5
        # m = (0, 0, k): r^2 m - 3 (m . r) r = (-3 k z x, -3 k z y, k r^2 - 3 k z^2)
        return np.array([3.0 * c * z * x, 3.0 * c * z * y, -c * (r2 - 3.0 * z * z)])
