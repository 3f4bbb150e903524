"""The flight software's own linear membrane + hub model (thesis §3.4–3.5, §6.9), from the
flight configuration (acs_node/params/vehicle.yaml, docs/flight_configuration.md): a thin
composition of the four concerns, each in its own module.

Built once at start-up from the configuration's model blocks (membrane, wire, hub, initial, field:
plain YAML in the plant file's form; no plant code is imported and no plant file is read):

* `membrane_geometry`: 221 particles, Okuizumi springs (3-10)–(3-14), wire loops, mass lumping, the
  13 hub nodes rigid on the hub — the same modelling decisions as the plant's docs/plant.md §3;
* `membrane_equilibrium`: spinning equilibrium (3-56)–(3-64), in-plane linear solve with a
  tension-only active set;
* `membrane_linearisation`: M q̈ + G q̇ + K q = Q in the orbit-plane variant (n_o = 0, §6.10),
  q = [θ (3), t (3), u (3 per free particle)] in the frame spinning at ω_s; the generalised forces of
  the inputs and of the precession load, the harmonic response and the camera's measurement map;
* `membrane_modes`: unconstrained mass-normalised modes (§6.9) with the 4 analytic rigid modes
  first (thesis Fig. 4-2), modal matrices, the state matrix (4-9) and the input maps ((5-13), (A-92)–(A-95)).

`MembraneModel` keeps the attribute and method names of the former single class (design, masses,
equilibrium, M, G, K, J_nodes, Phi, ..., input_force_maps, measurement_matrix, ...).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acs_node.control import membrane_linearisation as lin_
from acs_node.control import membrane_modes as modes_
from acs_node.control.config import DEFAULT_VEHICLE_YAML, load_yaml, model_params
from acs_node.control.membrane_equilibrium import SpinningEquilibrium, solve_equilibrium
from acs_node.control.membrane_geometry import (
    Element,
    MembraneGeometry,
    build_geometry,
    okuizumi_constants,
    skew,
)
from acs_node.control.membrane_linearisation import LinearModel, assemble_linear_model
from acs_node.control.membrane_modes import GROUP_NAMES, ModalModel, modal_analysis

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

__all__ = ["GROUP_NAMES", "Element", "MembraneModel", "okuizumi_constants", "skew"]


@dataclass(frozen=True)
class MembraneModel:
    """Flight-software linear model. Build with `MembraneModel.from_yaml(path)`."""

    params: dict[str, Any]
    geometry: MembraneGeometry
    static: SpinningEquilibrium
    linear: LinearModel
    modal: ModalModel

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path: str | Path = DEFAULT_VEHICLE_YAML) -> MembraneModel:
        """The model of the flight configuration at `path` (its `MODEL_BLOCKS`)."""
        return cls.from_params(model_params(load_yaml(path)))

    @classmethod
    def from_params(cls, p: dict[str, Any]) -> MembraneModel:
        """`compute(p)`, or the same model bit for bit from the start-up cache (model_cache.py)."""
        from acs_node.control import model_cache

        return model_cache.membrane_model(p)

    @classmethod
    def compute(cls, p: dict[str, Any]) -> MembraneModel:
        geo = build_geometry(p)
        eq = solve_equilibrium(
            geo.design, geo.masses, geo.free_nodes, geo.hub_mass, geo.elements, geo.spin_rate
        )
        lin = assemble_linear_model(geo, eq)
        return cls(p, geo, eq, lin, modal_analysis(geo, eq.positions, lin))

    # ------------------------------------------------------------------ geometry
    @property
    def design(self) -> FloatArray:
        """(221, 3) flat design positions."""
        return self.geometry.design

    @property
    def masses(self) -> FloatArray:
        """(221,) particle masses (membrane + wire)."""
        return self.geometry.masses

    @property
    def hub_nodes(self) -> IntArray:
        return self.geometry.hub_nodes

    @property
    def free_nodes(self) -> IntArray:
        return self.geometry.free_nodes

    @property
    def elements(self) -> list[Element]:
        return self.geometry.elements

    @property
    def loops(self) -> list[IntArray]:
        """Node sequence of each wire loop (closed, counter-clockwise from +z)."""
        return self.geometry.loops

    @property
    def loop_areas_m2(self) -> FloatArray:
        return self.geometry.loop_areas_m2

    @property
    def spin_rate(self) -> float:
        return self.geometry.spin_rate

    @property
    def hub_mass(self) -> float:
        """Incl. the lumped attached nodes."""
        return self.geometry.hub_mass

    @property
    def hub_inertia(self) -> FloatArray:
        """(3,) about the hub CM, incl. the lumped nodes."""
        return self.geometry.hub_inertia

    @property
    def hub_inertia_raw(self) -> FloatArray:
        """(3,) YAML value."""
        return self.geometry.hub_inertia_raw

    # ------------------------------------------------------------------ equilibrium
    @property
    def equilibrium(self) -> FloatArray:
        """(221, 3) spinning equilibrium positions from the system CM."""
        return self.static.positions

    @property
    def tensions(self) -> FloatArray:
        return self.static.tensions

    @property
    def slack(self) -> NDArray[np.bool_]:
        return self.static.slack

    # ------------------------------------------------------------------ linear model
    @property
    def M(self) -> FloatArray:  # noqa: N802 (the thesis symbol)
        return self.linear.M

    @property
    def G(self) -> FloatArray:  # noqa: N802 (the thesis symbol)
        return self.linear.G

    @property
    def K(self) -> FloatArray:  # noqa: N802 (the thesis symbol)
        return self.linear.K

    @property
    def J_nodes(self) -> FloatArray:  # noqa: N802 (the thesis symbol)
        """Node displacements = J q."""
        return self.linear.J_nodes

    @property
    def hub_preload(self) -> FloatArray:
        return self.linear.hub_preload

    # ------------------------------------------------------------------ modes
    @property
    def eigenvalues(self) -> FloatArray:
        return self.modal.eigenvalues

    @property
    def Phi(self) -> FloatArray:  # noqa: N802 (the thesis symbol)
        """(n_q, n_modes) mass-normalised mode shapes."""
        return self.modal.Phi

    @property
    def groups(self) -> list[str]:
        return self.modal.groups

    # ------------------------------------------------------------------ derived quantities
    @property
    def n_q(self) -> int:
        return lin_.n_q(self.geometry)

    @property
    def total_loop_area_m2(self) -> float:
        """A_w of (5-5)/(5-10): total enclosed area of all loops."""
        return float(self.loop_areas_m2.sum())

    @property
    def sum_m_x2(self) -> float:
        """Σ m x_e² over all 221 particles (membrane + wire), the thesis's (5-9)/(5-10) sum."""
        return float(np.sum(self.masses * self.equilibrium[:, 0] ** 2))

    @property
    def sum_m_y2(self) -> float:
        return float(np.sum(self.masses * self.equilibrium[:, 1] ** 2))

    @property
    def inertia_spin(self) -> float:
        """I_S (3-81): hub (YAML value) + Σ m (x² + y²) of all particles."""
        return float(self.hub_inertia_raw[2] + self.sum_m_x2 + self.sum_m_y2)

    @property
    def inertia_transverse(self) -> float:
        """I_T (3-81): hub (YAML value) + Σ m (y² + z²)."""
        return float(
            self.hub_inertia_raw[0] + self.sum_m_y2 + np.sum(self.masses * self.equilibrium[:, 2] ** 2)
        )

    # ------------------------------------------------------------------ linear-model operators
    def hub_virtual_points(self) -> tuple[FloatArray, FloatArray]:
        """6 point masses (±a_k e_k about the hub CM) with the hub's mass and inertia."""
        return lin_.hub_virtual_points(self.hub_inertia, self.hub_mass)

    def rigid_modes(self) -> FloatArray:
        """Analytic rigid modes: translations x, y, z and rotation about z (columns, not normalised)."""
        return modes_.rigid_modes(self.geometry, self.equilibrium)

    def modal_matrices(self, n_modes: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(M_u, C_u0, K_u0) of the first `n_modes` modes: M_u = I, C_u0 skew, K_u0 = diag(λ)."""
        return modes_.modal_matrices(self.linear, self.Phi, n_modes)

    def state_matrix(self, modes: list[int]) -> FloatArray:
        """(4-9) corrected: [[0, I], [−M⁻¹K, −M⁻¹C]] of the selected (0-based) modes."""
        return modes_.state_matrix(self.linear, self.Phi, modes)

    def group_indices(self, group: str, n_modes: int = 10) -> list[int]:
        return [k for k in range(n_modes) if self.groups[k] == group]

    def input_force_maps(self, n_modes: int) -> tuple[FloatArray, FloatArray]:
        """Body field B -> modal forces of a unit MTQ dipole per axis / unit current per loop
        (thesis (5-13), (A-92)–(A-95))."""
        return modes_.input_force_maps(self.geometry, self.equilibrium, self.linear, self.Phi, n_modes)

    def loop_force_map_q(self, loop: int) -> FloatArray:
        """n_q x 3: generalised force of a unit current in `loop` is this @ B_body."""
        return lin_.loop_force_map_q(self.geometry, self.equilibrium, self.J_nodes, loop)

    def dipole_force_q(self, dipole_body: FloatArray, b_body: FloatArray) -> FloatArray:
        """Generalised force of the hub MTQ: torque m × B on the θ rows."""
        return lin_.dipole_force_q(self.n_q, dipole_body, b_body)

    def precession_load_q(self, axis_rate_body: FloatArray) -> FloatArray:
        """Generalised inertial force of turning the spinning frame at ν (body axes), (5-1)–(5-3)."""
        return lin_.precession_load_q(self.geometry, self.equilibrium, self.J_nodes, axis_rate_body)

    def rigid_rotation_map(self) -> FloatArray:
        """n_q x 3: q of a small rigid rotation of the whole craft about the system CM."""
        return lin_.rigid_rotation_map(self.geometry, self.equilibrium)

    def harmonic_response(self, load: NDArray[np.complex128], omega: float) -> NDArray[np.complex128]:
        """Steady state X of M q̈ + G q̇ + K q = Re[load e^{iωt}] (least squares, undamped)."""
        return lin_.harmonic_response(self.linear, load, omega)

    def measurement_matrix(self, indices: IntArray) -> FloatArray:
        """q -> body-axes displacements of `indices` relative to the body frame at the system CM."""
        return lin_.measurement_matrix(self.geometry, self.equilibrium, self.J_nodes, indices)
