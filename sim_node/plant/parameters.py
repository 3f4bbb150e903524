"""Plant parameters: frozen dataclasses and strict YAML loading.

Every value of thesis Table 4-1 lives in ONE file, `sim_node/params/membrane.yaml`; the errata
decisions are commented beside each entry there and summarised in docs/plant.md.

Loading is strict: an unknown key, a missing key or a value of the wrong type raises
`ParameterError` naming the offending key path (e.g. ``orbit.inclination_deg``).
Overrides are a flat dict of dotted key paths, ``{"orbit.inclination_deg": 0.0}``, or a
nested dict of the same shape as the file.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

DEFAULT_PARAMS_PATH = Path(__file__).resolve().parent.parent / "params" / "membrane.yaml"


class ParameterError(ValueError):
    """A parameter file or override is malformed; the message names the key path."""


@dataclass(frozen=True)
class MembraneParams:
    side_m: float  # square membrane side (Table 4-1: 2.25e2 m^2 -> 15 m)
    cells_per_side: int  # 10 -> 11 x 11 grid nodes + 10 x 10 cell centres = 221 particles
    thickness_m: float
    density_kg_m3: float
    youngs_modulus_pa: float
    poisson_ratio: float
    damping_ratio: float  # zeta of c = 2 zeta sqrt(k m_bar), (3-12)
    buckling_coefficient_g: float  # g of l_cr = g pi^2 h^2 / (12 l0), (3-7) corrected


@dataclass(frozen=True)
class WireParams:
    youngs_modulus_pa: float
    thickness_m: float
    width_m: float
    density_kg_m3: float
    corner_rest_angle_rad: float  # phi_0 at loop corners (Table 4-1: 1.57)
    bending_inertia_mode: str  # "by_joint" | "out_of_plane" | "in_plane"
    total_mass_kg: float | None  # None: mass from density x length; else scaled to this total
    loops_m: tuple[tuple[float, float, float, float], ...]  # (x_min, y_min, x_max, y_max) body


@dataclass(frozen=True)
class HubParams:
    mass_kg: float
    inertia_diag_kg_m2: tuple[float, float, float]
    size_m: tuple[float, float, float]
    attach_half_width_m: float  # nodes with |x|,|y| <= this are rigidly on the hub


@dataclass(frozen=True)
class OrbitParams:
    altitude_km: float  # the scenario's orbit.altitude_km
    inclination_deg: float
    raan_deg: float
    phase_deg: float  # argument of latitude at t = 0
    earth_radius_m: float
    gravitational_constant: float
    earth_mass_kg: float

    @property
    def mu_m3_s2(self) -> float:
        return self.gravitational_constant * self.earth_mass_kg

    @property
    def radius_m(self) -> float:
        return self.earth_radius_m + 1e3 * self.altitude_km

    @property
    def mean_motion_rad_s(self) -> float:
        return math.sqrt(self.mu_m3_s2 / self.radius_m**3)


@dataclass(frozen=True)
class FieldParams:
    model: str  # "dipole" | "uniform" | "off"
    dipole_moment_a_m2: float
    vacuum_permeability: float
    dipole_sign: str  # "thesis" (+z_in) | "physical" (-z_in)
    uniform_field_eci_t: tuple[float, float, float]


@dataclass(frozen=True)
class PhysicsSwitches:
    gravity: bool  # differential (tidal) gravity on particles + gravity-gradient torque
    structural_damping: bool
    wire_bending: bool


@dataclass(frozen=True)
class InitialStateParams:
    spin_rate_radps: float  # the scenario's initial.spin_rate_radps
    base_attitude: str  # "orbit_plane" | "lvlh"
    tilt_deg: float
    tilt_axis_base: tuple[float, float, float]  # axis in the base frame
    spin_phase_deg: float  # initial rotation about the (untilted) spin axis


@dataclass(frozen=True)
class IntegratorParams:
    method: str  # "rk4"
    formulation: str  # "reference" (thesis RK4) | "leapfrog" (default) | "scaled_inplane" (formulation.py)
    time_step_s: float  # reference step (Table 4-1)
    finite_check_interval_steps: int
    scaled_inplane_stiffness_divisor: float  # s: in-plane axial stiffnesses k / s (scaled_inplane only)
    scaled_inplane_time_step_s: float  # RK4 step used by the scaled_inplane formulation
    leapfrog_time_step_s: float  # kick-drift-kick step of the leapfrog formulation (thesis model)


@dataclass(frozen=True)
class EquilibriumParams:
    tolerance_m: float
    max_iterations: int


@dataclass(frozen=True)
class PlantParameters:
    membrane: MembraneParams
    wire: WireParams
    hub: HubParams
    orbit: OrbitParams
    field: FieldParams
    physics: PhysicsSwitches
    initial: InitialStateParams
    integrator: IntegratorParams
    equilibrium: EquilibriumParams

    def __post_init__(self) -> None:
        _validate(self)


_CHOICES = {
    "wire.bending_inertia_mode": ("by_joint", "out_of_plane", "in_plane"),
    "field.model": ("dipole", "uniform", "off"),
    "field.dipole_sign": ("thesis", "physical"),
    "initial.base_attitude": ("orbit_plane", "lvlh"),
    "integrator.method": ("rk4",),
    "integrator.formulation": ("reference", "leapfrog", "scaled_inplane"),
}

# leapfrog (formulation.py) is validated only with the structural dampers on: undamped, the tension-only
# kink lets a symplectic step pump energy into the stiff in-plane modes (docs/plant.md sec. 10).
LEAPFROG_MIN_DAMPING_RATIO = 0.005

_POSITIVE = (
    "membrane.side_m",
    "membrane.cells_per_side",
    "membrane.thickness_m",
    "membrane.density_kg_m3",
    "membrane.youngs_modulus_pa",
    "wire.youngs_modulus_pa",
    "wire.thickness_m",
    "wire.width_m",
    "wire.density_kg_m3",
    "hub.mass_kg",
    "hub.attach_half_width_m",
    "orbit.altitude_km",
    "orbit.earth_radius_m",
    "orbit.gravitational_constant",
    "orbit.earth_mass_kg",
    "field.dipole_moment_a_m2",
    "field.vacuum_permeability",
    "integrator.time_step_s",
    "integrator.finite_check_interval_steps",
    "integrator.scaled_inplane_time_step_s",
    "integrator.leapfrog_time_step_s",
    "equilibrium.tolerance_m",
    "equilibrium.max_iterations",
)


def _get(params: PlantParameters, path: str) -> Any:
    obj: Any = params
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


def _validate(params: PlantParameters) -> None:
    for path, choices in _CHOICES.items():
        value = _get(params, path)
        if value not in choices:
            raise ParameterError(f"{path}: {value!r} is not one of {choices}")
    for path in _POSITIVE:
        value = _get(params, path)
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(f"{path}: must be finite and > 0, got {value!r}")
    if not 0.0 <= params.membrane.poisson_ratio < 0.5:
        raise ParameterError(
            f"membrane.poisson_ratio: must be in [0, 0.5), got {params.membrane.poisson_ratio}"
        )
    if params.integrator.scaled_inplane_stiffness_divisor < 1.0:
        raise ParameterError("integrator.scaled_inplane_stiffness_divisor: must be >= 1")
    if params.membrane.damping_ratio < 0:
        raise ParameterError("membrane.damping_ratio: must be >= 0")
    damped = params.physics.structural_damping and params.membrane.damping_ratio >= LEAPFROG_MIN_DAMPING_RATIO
    if params.integrator.formulation == "leapfrog" and not damped:
        raise ParameterError(
            "integrator.formulation: 'leapfrog' needs physics.structural_damping on and "
            f"membrane.damping_ratio >= {LEAPFROG_MIN_DAMPING_RATIO} "
            f"(got {params.physics.structural_damping}, {params.membrane.damping_ratio}): without "
            "damping the tension-only kink pumps energy into the in-plane modes under a symplectic "
            "step (docs/plant.md sec. 10); use integrator.formulation: reference"
        )
    if params.membrane.buckling_coefficient_g < 0:
        raise ParameterError("membrane.buckling_coefficient_g: must be >= 0")
    if any(v <= 0 for v in params.hub.inertia_diag_kg_m2):
        raise ParameterError("hub.inertia_diag_kg_m2: all entries must be > 0")
    if params.wire.total_mass_kg is not None and params.wire.total_mass_kg <= 0:
        raise ParameterError("wire.total_mass_kg: must be > 0 or null")
    for k, loop in enumerate(params.wire.loops_m):
        if not (loop[2] > loop[0] and loop[3] > loop[1]):
            raise ParameterError(f"wire.loops_m[{k}]: need x_max > x_min and y_max > y_min, got {loop}")
    if all(v == 0 for v in params.initial.tilt_axis_base) and params.initial.tilt_deg != 0:
        raise ParameterError("initial.tilt_axis_base: must be non-zero")


# ---------------------------------------------------------------------------------------------
# dict -> dataclass conversion with key-path error messages


def _coerce(value: Any, tp: Any, path: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, path)
    if origin is typing.Union or origin is types.UnionType:
        if value is None and type(None) in args:
            return None
        non_none = [a for a in args if a is not type(None)]
        return _coerce(value, non_none[0], path)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise ParameterError(f"{path}: expected a list, got {type(value).__name__}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_coerce(v, args[0], f"{path}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise ParameterError(f"{path}: expected {len(args)} entries, got {len(value)}")
        return tuple(_coerce(v, a, f"{path}[{i}]") for i, (v, a) in enumerate(zip(value, args, strict=True)))
    if tp is bool:
        if not isinstance(value, bool):
            raise ParameterError(f"{path}: expected true/false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"{path}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{path}: expected a number, got {value!r}")
        value = float(value)
        if not math.isfinite(value):
            raise ParameterError(f"{path}: must be finite, got {value!r}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ParameterError(f"{path}: expected a string, got {value!r}")
        return value
    raise ParameterError(f"{path}: unsupported parameter type {tp!r}")  # pragma: no cover


def _build(cls: Any, data: Any, path: str) -> Any:
    if not isinstance(data, dict):
        raise ParameterError(f"{path or '<root>'}: expected a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(data) - set(names))
    if unknown:
        where = f"{path}." if path else ""
        raise ParameterError(f"unknown key(s): {', '.join(where + str(u) for u in unknown)}")
    missing = [n for n in names if n not in data]
    if missing:
        where = f"{path}." if path else ""
        raise ParameterError(f"missing key(s): {', '.join(where + m for m in missing)}")
    kwargs = {n: _coerce(data[n], hints[n], f"{path}.{n}" if path else n) for n in names}
    return cls(**kwargs)


def _apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    out = copy.deepcopy(data)
    for key, value in overrides.items():
        if isinstance(value, dict) and "." not in key and isinstance(out.get(key), dict):
            out[key] = _apply_overrides(out[key], value)
            continue
        parts = key.split(".")
        node: Any = out
        for i, part in enumerate(parts[:-1]):
            if not isinstance(node, dict) or part not in node:
                raise ParameterError(f"override {key!r}: unknown key {'.'.join(parts[: i + 1])}")
            node = node[part]
        if not isinstance(node, dict) or parts[-1] not in node:
            raise ParameterError(f"override {key!r}: unknown key {key}")
        node[parts[-1]] = value
    return out


def parameters_from_dict(data: dict[str, Any], overrides: dict[str, Any] | None = None) -> PlantParameters:
    """Build validated parameters from a plain dict (as read from membrane.yaml)."""
    if overrides:
        data = _apply_overrides(data, overrides)
    params: PlantParameters = _build(PlantParameters, data, "")
    return params


def load_parameters(
    path: str | Path = DEFAULT_PARAMS_PATH, overrides: dict[str, Any] | None = None
) -> PlantParameters:
    """Read membrane.yaml (plain YAML) and apply dotted-key overrides."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ParameterError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: top level must be a mapping")
    try:
        return parameters_from_dict(data, overrides)
    except ParameterError as exc:
        raise ParameterError(f"{path}: {exc}") from exc
