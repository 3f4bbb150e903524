"""`MembranePlant`: the thesis's nonlinear multi-particle + rigid-hub plant (implements `Plant`).

Deterministic and RNG-free: the same parameters, initial options and command sequence give
bit-identical states. See docs/plant.md for equations, frames and errata decisions.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from membrane_sil import quaternion as quat
from sim_node.environment.constants import GM_EARTH_M3PS2, WGS84_EQUATORIAL_RADIUS_M
from sim_node.environment.truth_environment import EnvironmentSpec, TruthEnvironment
from sim_node.plant.equilibrium import SpinningEquilibrium, solve_spinning_equilibrium
from sim_node.plant.forces import (
    FIELD_DIPOLE,
    FIELD_OFF,
    FIELD_TABLE,
    FIELD_UNIFORM,
    ORBIT_CIRCULAR,
    ORBIT_TABLE,
    KernelModel,
    energy_and_momentum,
    reference_orbit,
    snapshot,
    state_size,
)
from sim_node.plant.formulation import apply_formulation
from sim_node.plant.formulation import time_step_s as formulation_time_step_s
from sim_node.plant.geometry import PlantGeometry, build_geometry
from sim_node.plant.integrators import STATUS_OK, evaluate_rhs, leapfrog_advance, rk4_advance
from sim_node.plant.membrane_stencil import build_membrane_stencil, work_planes
from sim_node.plant.parameters import (
    DEFAULT_PARAMS_PATH,
    PlantParameters,
    load_parameters,
    parameters_from_dict,
)
from sim_node.plant_interface import ActuatorInput, PlantStateError, PlantTruth

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_FIELD_MODELS = {"off": FIELD_OFF, "dipole": FIELD_DIPOLE, "uniform": FIELD_UNIFORM}


def orbit_plane_axes_eci(inclination_rad: float, raan_rad: float) -> FloatArray:
    """Columns x_o, y_o, z_o of the orbit-plane frame in eci: the transpose of C_io (3-1)."""
    ci, si = math.cos(inclination_rad), math.sin(inclination_rad)
    co, so = math.cos(raan_rad), math.sin(raan_rad)
    c_io = np.array([[co, so, 0.0], [-so * ci, co * ci, si], [so * si, -co * si, ci]])
    return c_io.T


def lvlh_axes_eci(inclination_rad: float, raan_rad: float, argument_of_latitude_rad: float) -> FloatArray:
    """Columns x_h (orbit normal), y_h (along-track), z_h (nadir) in eci: (C_oh C_io)^T (3-2)."""
    u = argument_of_latitude_rad
    c_oh = np.array([[0.0, 0.0, 1.0], [-math.sin(u), math.cos(u), 0.0], [-math.cos(u), -math.sin(u), 0.0]])
    axes: FloatArray = orbit_plane_axes_eci(inclination_rad, raan_rad) @ c_oh.T
    return axes


def _rotation_about(axis: ArrayLike, angle_rad: float) -> FloatArray:
    a = np.asarray(axis, dtype=float)
    if angle_rad == 0.0:
        return np.eye(3)
    return quat.to_matrix(quat.from_axis_angle(a, angle_rad))


def joint_wire_elements(joint_nodes: IntArray, wire_nodes: IntArray) -> IntArray:
    """For each bending joint (a, b, c) the wire elements a -> b and b -> c (n_j, 2)."""
    index = {(int(i), int(j)): e for e, (i, j) in enumerate(wire_nodes)}
    out = np.empty((joint_nodes.shape[0], 2), dtype=np.int64)
    for k, (a, b, c) in enumerate(joint_nodes):
        try:
            out[k] = index[(int(a), int(b))], index[(int(b), int(c))]
        except KeyError as e:
            raise ValueError(f"bending joint {k} ({a}, {b}, {c}) is not two consecutive wire elements") from e
    return out


def build_kernel_model(
    params: PlantParameters, geometry: PlantGeometry, environment: EnvironmentSpec | None = None
) -> KernelModel:
    """Flatten geometry + environment into the numba `KernelModel` (`environment`: the tabulated
    orbit / field models, None = the plant file's own analytic ones)."""
    orbit, field = params.orbit, params.field
    orbit_table = environment is not None and environment.orbit_model == "j2"
    field_table = environment is not None and environment.field_model == "igrf" and field.model == "dipole"
    axes = orbit_plane_axes_eci(math.radians(orbit.inclination_deg), math.radians(orbit.raan_deg))
    sign = 1.0 if field.dipole_sign == "thesis" else -1.0
    inertia = np.ascontiguousarray(geometry.hub_inertia_kg_m2, dtype=np.float64)
    stencil = build_membrane_stencil(
        params.membrane.cells_per_side,
        geometry.particle_count,
        geometry.element_nodes,
        geometry.element_stiffness_n_m,
        geometry.element_damping_n_s_m,
        geometry.element_rest_length_m,
        geometry.element_buckling_length_m,
    )
    return KernelModel(
        n_particles=geometry.particle_count,
        element_nodes=np.ascontiguousarray(geometry.element_nodes),
        element_stiffness=geometry.element_stiffness_n_m.copy(),
        element_damping=geometry.element_damping_n_s_m.copy(),
        element_rest_length=geometry.element_rest_length_m.copy(),
        element_buckling_length=geometry.element_buckling_length_m.copy(),
        wire_nodes=np.ascontiguousarray(geometry.wire_nodes),
        wire_loop=geometry.wire_loop.copy(),
        wire_stiffness=np.ascontiguousarray(geometry.wire_stiffness_n_m, dtype=np.float64),
        wire_rest_length=geometry.wire_rest_length_m.copy(),
        joint_nodes=np.ascontiguousarray(geometry.joint_nodes),
        joint_wires=joint_wire_elements(geometry.joint_nodes, geometry.wire_nodes),
        joint_stiffness=np.ascontiguousarray(geometry.joint_stiffness_n_m_rad, dtype=np.float64),
        joint_rest_angle=geometry.joint_rest_angle_rad.copy(),
        free=geometry.free.copy(),
        attached=geometry.attached.copy(),
        stencil_plane_of=stencil.plane_of,
        stencil_runs=stencil.runs,
        stencil_stiffness=stencil.stiffness,
        stencil_damping=stencil.damping,
        stencil_rest_length=stencil.rest_length,
        stencil_buckling_length=stencil.buckling_length,
        stencil_element_slot=stencil.element_slot,
        free_plane=stencil.plane_of[geometry.free],
        attached_plane=stencil.plane_of[geometry.attached],
        wire_plane_nodes=np.ascontiguousarray(stencil.plane_of[geometry.wire_nodes]),
        joint_plane_nodes=np.ascontiguousarray(stencil.plane_of[geometry.joint_nodes]),
        work_planes=work_planes(stencil),
        work_slots=np.zeros((3, stencil.stiffness.size)),
        work_segments=np.zeros((geometry.wire_nodes.shape[0], 4)),
        free_mass=np.ascontiguousarray(geometry.free_mass_kg),
        free_inverse_mass=np.ascontiguousarray(1.0 / geometry.free_mass_kg),
        attached_offset=np.ascontiguousarray(geometry.attached_offset_body),
        hub_mass=float(geometry.hub_mass_kg),
        hub_inertia=inertia,
        hub_inertia_inv=np.ascontiguousarray(np.linalg.inv(inertia)),
        mu=orbit.mu_m3_s2,
        orbit_radius=orbit.radius_m,
        mean_motion=orbit.mean_motion_rad_s,
        orbit_phase=math.radians(orbit.phase_deg),
        orbit_p=np.ascontiguousarray(axes[:, 0]),
        orbit_q=np.ascontiguousarray(axes[:, 1]),
        orbit_model=ORBIT_TABLE if orbit_table else ORBIT_CIRCULAR,
        orbit_segment=np.zeros(14),
        field_model=FIELD_TABLE if field_table else _FIELD_MODELS[field.model],
        field_dipole_z=sign * field.vacuum_permeability / (4.0 * math.pi) * field.dipole_moment_a_m2,
        uniform_field=np.asarray(field.uniform_field_eci_t, dtype=np.float64),
        field_segment=np.zeros(8),
        gravity_on=bool(params.physics.gravity),
        damping_on=bool(params.physics.structural_damping),
        bending_on=bool(params.physics.wire_bending),
    )


class MembranePlant:
    """Nonlinear plant: 221 particles + rigid hub + reference circular orbit + dipole field.

    Parameters
    ----------
    params:
        Validated `PlantParameters` (see `from_yaml`).
    initial_tilt_deg, initial_tilt_axis:
        Spin-axis tilt applied as a rigid rotation of hub + membrane about an axis fixed in the
        base frame (`initial.base_attitude`); default from `params.initial`.
    initial_angular_velocity_offset_body:
        rad/s added to the body rate of the spinning equilibrium; the particles get the consistent
        rigid-body velocity (used to excite nutation in tests).
    initial_cm_offset_eci, initial_cm_velocity_offset_eci:
        CM offset from the reference orbit point (m, m/s). Zero: the CM starts on the orbit.
    """

    def __init__(
        self,
        params: PlantParameters,
        *,
        initial_tilt_deg: float | None = None,
        initial_tilt_axis: Sequence[float] | None = None,
        initial_angular_velocity_offset_body: Sequence[float] | None = None,
        initial_cm_offset_eci: Sequence[float] | None = None,
        initial_cm_velocity_offset_eci: Sequence[float] | None = None,
        environment: EnvironmentSpec | None = None,
        duration_s: float | None = None,
    ) -> None:
        self.params = params
        # the thesis geometry, then the selected formulation's version of it (formulation.py)
        self.thesis_geometry: PlantGeometry = build_geometry(params)
        self.geometry: PlantGeometry = apply_formulation(self.thesis_geometry, params)
        self.formulation: str = params.integrator.formulation
        self._model = build_kernel_model(params, self.geometry, environment)
        # IGRF / J2: tabulated on the environment grid, handed to the kernel one interval at a time
        self.environment: TruthEnvironment | None = None
        if environment is not None and environment.tabulated:
            r0, v0 = self._circular_orbit(0.0)
            self.environment = TruthEnvironment(environment, duration_s, self._circular_orbit, r0, v0)
            self._load_environment_segment(0)
        self._dt = formulation_time_step_s(params)
        self._advance = leapfrog_advance if self.formulation == "leapfrog" else rk4_advance
        self._check = params.integrator.finite_check_interval_steps
        init = params.initial
        self.equilibrium: SpinningEquilibrium = solve_spinning_equilibrium(
            self.geometry,
            self._model,
            init.spin_rate_radps,
            params.equilibrium.tolerance_m,
            params.equilibrium.max_iterations,
        )
        tilt = init.tilt_deg if initial_tilt_deg is None else float(initial_tilt_deg)
        axis = init.tilt_axis_base if initial_tilt_axis is None else tuple(initial_tilt_axis)
        self._time_s = 0.0
        self._state = self._initial_state(
            tilt,
            axis,
            _vec3(initial_angular_velocity_offset_body),
            _vec3(initial_cm_offset_eci),
            _vec3(initial_cm_velocity_offset_eci),
        )
        self._n_loops = self.geometry.loop_count
        # Reference shape for displacement metrics: the spinning equilibrium in body axes from the
        # CM (the initial tilt is a rigid rotation, so it leaves body-frame positions unchanged).
        self.membrane_reference_body: FloatArray = self.truth().membrane_positions_body

    def _circular_orbit(self, t: float) -> tuple[FloatArray, FloatArray]:
        """The analytic circular orbit of the plant's orbit constants (3-1)-(3-2), eci."""
        m = self._model
        u = m.mean_motion * t + m.orbit_phase
        r = m.orbit_radius * (math.cos(u) * m.orbit_p + math.sin(u) * m.orbit_q)
        v = m.orbit_radius * m.mean_motion * (-math.sin(u) * m.orbit_p + math.cos(u) * m.orbit_q)
        return r, v

    def _load_environment_segment(self, k: int) -> None:
        env = self.environment
        assert env is not None
        if self._model.orbit_model == ORBIT_TABLE:
            env.orbit_segment(k, self._model.orbit_segment)
        if self._model.field_model == FIELD_TABLE:
            env.field_segment(k, self._model.field_segment)

    @property
    def membrane_size_m(self) -> float:
        return float(self.params.membrane.side_m)

    # ------------------------------------------------------------------ construction helpers
    @classmethod
    def from_yaml(
        cls,
        path: str | Path = DEFAULT_PARAMS_PATH,
        overrides: dict[str, Any] | None = None,
        *,
        initial_tilt_deg: float | None = None,
        initial_tilt_axis: Sequence[float] | None = None,
        initial_angular_velocity_offset_body: Sequence[float] | None = None,
        initial_cm_offset_eci: Sequence[float] | None = None,
        initial_cm_velocity_offset_eci: Sequence[float] | None = None,
    ) -> MembranePlant:
        """Load `membrane.yaml` (dotted-key `overrides`, e.g. {"orbit.inclination_deg": 0.0})."""
        return cls(
            load_parameters(path, overrides),
            initial_tilt_deg=initial_tilt_deg,
            initial_tilt_axis=initial_tilt_axis,
            initial_angular_velocity_offset_body=initial_angular_velocity_offset_body,
            initial_cm_offset_eci=initial_cm_offset_eci,
            initial_cm_velocity_offset_eci=initial_cm_velocity_offset_eci,
        )

    def base_axes_eci(self, time_s: float = 0.0) -> FloatArray:
        """Columns of the base frame (orbit-plane or LVLH at `time_s`) in eci."""
        orbit = self.params.orbit
        inc, raan = math.radians(orbit.inclination_deg), math.radians(orbit.raan_deg)
        if self.params.initial.base_attitude == "lvlh":
            u = orbit.mean_motion_rad_s * time_s + math.radians(orbit.phase_deg)
            return lvlh_axes_eci(inc, raan, u)
        return orbit_plane_axes_eci(inc, raan)

    def _initial_state(
        self,
        tilt_deg: float,
        tilt_axis: Sequence[float],
        rate_offset_body: FloatArray,
        cm_offset: FloatArray,
        cm_velocity_offset: FloatArray,
    ) -> FloatArray:
        geo, init = self.geometry, self.params.initial
        # body -> eci: base frame, then spin phase about z_b, then the tilt about a base-frame axis
        # (for tilt axis x_base and zero spin phase this is the 3-1-2 set alpha = [tilt, 0, 0]).
        r_base = self.base_axes_eci(0.0)
        r_tilt = _rotation_about(tilt_axis, math.radians(tilt_deg))
        r_spin = _rotation_about((0.0, 0.0, 1.0), math.radians(init.spin_phase_deg))
        rot = r_base @ r_tilt @ r_spin
        q = quat.from_matrix(rot)
        rot = quat.to_matrix(q)
        omega_body = np.array([0.0, 0.0, init.spin_rate_radps]) + rate_offset_body
        if init.base_attitude == "lvlh":
            # LVLH-consistent rate omega_s z_b + n_o C_hb x_h (3-44, corrected)
            omega_body += self.params.orbit.mean_motion_rad_s * (rot.T @ r_base[:, 0])
        omega_eci = rot @ omega_body

        # equilibrium shape in body axes, origin moved to the system CM
        shape = self.equilibrium.positions_body
        masses = geo.particle_mass_kg
        hub_box_mass = self.params.hub.mass_kg
        cm_body = ((masses[:, None] * shape).sum(axis=0)) / (masses.sum() + hub_box_mass)
        hub_cm_body = geo.hub_centre_of_mass_body
        nf = geo.free.size
        y = np.zeros(state_size(nf))
        rel = (shape[geo.free] - cm_body) @ rot.T
        y[: 3 * nf] = (rel + cm_offset).reshape(-1)
        y[3 * nf : 6 * nf] = (np.cross(omega_eci, rel) + cm_velocity_offset).reshape(-1)
        ob = 6 * nf
        hub_rel = rot @ (hub_cm_body - cm_body)
        y[ob : ob + 3] = hub_rel + cm_offset
        y[ob + 3 : ob + 6] = np.cross(omega_eci, hub_rel) + cm_velocity_offset
        y[ob + 6 : ob + 10] = q
        y[ob + 10 : ob + 13] = omega_body
        return y

    # ------------------------------------------------------------------ Plant protocol
    @property
    def time_s(self) -> float:
        return self._time_s

    @property
    def loop_count(self) -> int:
        return self._n_loops

    @property
    def particle_count(self) -> int:
        return self.geometry.particle_count

    @property
    def time_step_s(self) -> float:
        return self._dt

    def advance(self, duration_s: float, command: ActuatorInput) -> None:
        """RK4 from time_s to time_s + duration_s with `command` held (zero-order hold).

        On a non-finite state the plant is restored to its state at the call and
        `PlantStateError` is raised. Non-finite commands are the caller's job to reject; they
        surface here as a non-finite state.
        """
        if not (math.isfinite(duration_s) and duration_s >= 0.0):
            raise ValueError(f"duration_s must be finite and >= 0, got {duration_s!r}")
        mtq = np.ascontiguousarray(command.mtq_dipole_body, dtype=np.float64).reshape(-1)
        currents = np.ascontiguousarray(command.loop_currents, dtype=np.float64).reshape(-1)
        if mtq.shape != (3,):
            raise ValueError(f"mtq_dipole_body must have 3 entries, got {mtq.shape}")
        if currents.shape != (self._n_loops,):
            raise ValueError(f"loop_currents must have {self._n_loops} entries, got {currents.shape}")
        if duration_s == 0.0:
            return
        y = self._state.copy()
        if self.environment is None:
            status = self._advance_span(y, self._time_s, duration_s, mtq, currents)
        else:  # one environment grid interval at a time, each with its orbit / field segment
            env, t, t_end = self.environment, self._time_s, self._time_s + duration_s
            status = STATUS_OK
            while status == STATUS_OK and t < t_end - 1e-9 * self._dt:
                k = env.grid_index(t)
                t_next = min((k + 1) * env.step_s, t_end)
                self._load_environment_segment(k)
                status = self._advance_span(y, t, t_next - t, mtq, currents)
                t = t_next
            self._load_environment_segment(env.grid_index(t_end - 1e-9 * self._dt))
        if status != STATUS_OK:
            raise PlantStateError(
                f"plant state became non-finite while advancing from t = {self._time_s:.6f} s "
                f"by {duration_s} s (state restored to the start of the call)"
            )
        self._state = y
        self._time_s = self._time_s + duration_s

    def _advance_span(
        self, y: FloatArray, t: float, span_s: float, mtq: FloatArray, currents: FloatArray
    ) -> int:
        n_steps = math.floor(span_s / self._dt + 1e-9)
        h_last = span_s - n_steps * self._dt
        if h_last < 1e-9 * self._dt:
            h_last = 0.0
        status: int = self._advance(y, t, self._dt, n_steps, h_last, self._model, mtq, currents, self._check)
        return status

    def warm_up(self) -> None:
        """Compile the integrator now (~1.7 s once per process) instead of inside the first step."""
        y = self._state.copy()
        self._advance(y, self._time_s, self._dt, 0, 0.0, self._model, np.zeros(3), np.zeros(self._n_loops), 1)

    def truth(self) -> PlantTruth:
        y = self._state
        ob = 6 * self.geometry.free.size
        membrane_body = np.empty((self.particle_count, 3))
        q, r_cm, v_cm, b_eci, spin_axis, energy = snapshot(y, self._time_s, self._model, membrane_body)
        return PlantTruth(
            time_s=self._time_s,
            hub_attitude_eci=q,
            hub_angular_velocity_body=y[ob + 10 : ob + 13].copy(),
            position_eci=r_cm,
            velocity_eci=v_cm,
            magnetic_field_eci=b_eci,
            spin_axis_eci=spin_axis,
            membrane_positions_body=membrane_body,
            energy_j=float(energy),
        )

    # ------------------------------------------------------------------ diagnostics
    @property
    def kernel_model(self) -> KernelModel:
        """The flat numba model the kernels run on (read-only use: tests, linearisation)."""
        return self._model

    def reference_orbit_eci(self, time_s: float | None = None) -> tuple[FloatArray, FloatArray]:
        """Reference orbit point (position m, velocity m/s, eci) at `time_s`: the analytic circular
        orbit, or the propagated one (environment.orbit_model j2)."""
        t = self._time_s if time_s is None else float(time_s)
        if self.environment is not None:
            return self.environment.reference_orbit(t)
        r, v = reference_orbit(t, self._model)
        return np.asarray(r), np.asarray(v)

    def angular_momentum_eci(self) -> FloatArray:
        """Total angular momentum about the system CM (eci, N m s)."""
        _, _, h = energy_and_momentum(self._state, self._model)
        out: FloatArray = np.asarray(h)
        return out

    def energy_terms_j(self) -> tuple[float, float]:
        """(kinetic energy in the CM frame incl. hub rotation, elastic energy), J."""
        kinetic, elastic, _ = energy_and_momentum(self._state, self._model)
        return float(kinetic), float(elastic)

    def state_vector(self) -> FloatArray:
        """Copy of the internal state (layout in sim_node/plant/forces.py)."""
        return self._state.copy()

    def set_state_vector(self, y: ArrayLike) -> None:
        """Replace the internal state (same layout); for tests and checkpoints."""
        arr = np.array(y, dtype=np.float64)
        if arr.shape != self._state.shape:
            raise ValueError(f"state must have shape {self._state.shape}, got {arr.shape}")
        self._state = arr

    def state_derivative(self, command: ActuatorInput, repeat: int = 1) -> FloatArray:
        """dy/dt at the current state (compiled, evaluated `repeat` times; for tests / benchmarks)."""
        mtq = np.ascontiguousarray(command.mtq_dipole_body, dtype=np.float64)
        cur = np.ascontiguousarray(command.loop_currents, dtype=np.float64)
        out: FloatArray = evaluate_rhs(self._time_s, self._state, self._model, mtq, cur, repeat)
        return out

    def zero_command(self) -> ActuatorInput:
        return ActuatorInput(mtq_dipole_body=np.zeros(3), loop_currents=np.zeros(self._n_loops))


def _vec3(v: Sequence[float] | None) -> FloatArray:
    if v is None:
        return np.zeros(3)
    arr = np.asarray(v, dtype=float).reshape(-1)
    if arr.shape != (3,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"expected 3 finite numbers, got {v!r}")
    return arr


def create(
    params: dict[str, Any],
    orbit: dict[str, Any],
    initial: dict[str, Any],
    environment: dict[str, Any] | None = None,
    duration_s: float | None = None,
) -> MembranePlant:
    """Build the plant for a scenario: `params` is the merged membrane.yaml, while the scenario's
    top-level `orbit`, `initial` and `environment` sections are authoritative for the orbit, the
    initial state and the truth world (orbit and field models, environment.md)."""
    data = copy.deepcopy(params)
    spec = environment_spec(environment) if environment is not None else None
    if spec is not None:
        data["field"]["dipole_sign"] = spec.dipole_sign
        if spec.orbit_model == "j2":  # EGM2008 GM, altitude above the WGS-84 equator (constants.py)
            data["orbit"]["earth_radius_m"] = WGS84_EQUATORIAL_RADIUS_M
            data["orbit"]["earth_mass_kg"] = GM_EARTH_M3PS2 / float(data["orbit"]["gravitational_constant"])
    data["orbit"] |= {
        "altitude_km": float(orbit["altitude_km"]),
        "inclination_deg": float(orbit["inclination_deg"]),
        "raan_deg": float(orbit["raan_deg"]),
        "phase_deg": float(orbit["phase_deg"]),
    }
    data["initial"] |= {
        "spin_rate_radps": float(initial["spin_rate_radps"]),
        "tilt_deg": float(initial["tilt_deg"]),
        "base_attitude": str(initial.get("base_attitude", "orbit_plane")),
    }
    wx, wy = (float(w) for w in initial["transverse_rate_radps"])
    return MembranePlant(
        parameters_from_dict(data),
        initial_angular_velocity_offset_body=[wx, wy, 0.0],
        environment=spec,
        duration_s=duration_s,
    )


def environment_spec(environment: dict[str, Any]) -> EnvironmentSpec:
    """The scenario's `environment` section as the plant's truth-world choice."""
    return EnvironmentSpec(
        field_model=str(environment.get("field_model", "dipole_thesis")),
        orbit_model=str(environment.get("orbit_model", "kepler")),
        epoch_utc=str(environment["epoch_utc"]),
        igrf_max_degree=int(environment.get("igrf_max_degree", 13)),
    )
