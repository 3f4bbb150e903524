"""On-board geomagnetic models (flight software; independent of the plant's implementation).

`estimator.field_model`:
  dipole_thesis  the thesis's centred aligned dipole, eq. (3-28), m_E = +|m_E| z_in
  dipole         the same with the physical sign, m_E = -|m_E| z_in
  igrf           IGRF-14 to degree `field_igrf_max_degree`, from the coefficient table the
                 maintained `ppigrf` package ships, interpolated to the on-board epoch at start-up
                 and summed by the flight software's own spherical-harmonic synthesis (igrf_onboard.py)

    dipole: B(r) = -mu0 / (4 pi |r|^5) (|r|^2 m_E - 3 (m_E . r) r),   |m_E| = 7.72e22 A m^2 [TH]

Evaluated at the GPS-derived position (`orbit.OrbitKnowledge`) and the on-board time.
`axial_dipole_a_m2` is the model's signed axial dipole moment m_z (eci): what the thesis's
feed-forward laws (5-9)/(5-10), which assume an aligned dipole, take as B0 and its sign.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
SIGNS = {"thesis": 1.0, "physical": -1.0}
FIELD_MODELS = ("dipole_thesis", "dipole", "igrf")
MU0 = 4.0e-7 * math.pi


class OnboardFieldModel(Protocol):
    axial_dipole_a_m2: float
    aligned_dipole: bool  # the field is the axial dipole of axial_dipole_a_m2 exactly

    def field_eci(self, r_eci: ArrayLike, t_s: float = 0.0) -> FloatArray: ...


class DipoleFieldModel:
    aligned_dipole = True

    def __init__(self, dipole_moment_a_m2: float = 7.72e22, sign: str = "thesis", mu0: float = MU0) -> None:
        if sign not in SIGNS:
            raise ValueError(f"field sign must be one of {', '.join(SIGNS)}, got {sign!r}")
        self.sign = sign
        self.axial_dipole_a_m2 = SIGNS[sign] * float(dipole_moment_a_m2)
        self.k = mu0 / (4.0 * math.pi) * self.axial_dipole_a_m2  # T m^3 (signed m_z)

    def field_eci(self, r_eci: ArrayLike, t_s: float = 0.0) -> FloatArray:
        """B (T, eci) at position r (m, eci, from the Earth centre); inertially fixed (t unused)."""
        x, y, z = (float(c) for c in np.asarray(r_eci, dtype=float))
        r2 = x * x + y * y + z * z
        if not r2 > 0.0:
            raise ValueError("field model evaluated at the Earth centre")
        r5 = r2 * r2 * math.sqrt(r2)
        c = self.k / r5
        # m = (0, 0, k): r^2 m - 3 (m . r) r = (-3 k z x, -3 k z y, k r^2 - 3 k z^2)
        return np.array([3.0 * c * z * x, 3.0 * c * z * y, -c * (r2 - 3.0 * z * z)])


def onboard_field_model(
    model: str, dipole_moment_a_m2: float, epoch_utc: str, igrf_max_degree: int
) -> OnboardFieldModel:
    """The flight software's field model named by `estimator.field_model`."""
    if model == "dipole_thesis":
        return DipoleFieldModel(dipole_moment_a_m2, "thesis")
    if model == "dipole":
        return DipoleFieldModel(dipole_moment_a_m2, "physical")
    if model == "igrf":
        from acs_node.estimation.igrf_onboard import IgrfOnboard

        return IgrfOnboard(epoch_utc, igrf_max_degree)
    raise ValueError(f"estimator.field_model must be one of {', '.join(FIELD_MODELS)}, got {model!r}")
