"""STAND-IN plant: a rigid hub with a rigid flat membrane on a circular Kepler orbit.

Clearly marked stand-in for the foundation (issue 2): Euler's equations of a rigid body under
MTQ torque m x B, the loop-dipole torque (sum I_k A_k) z_b x B and the gravity-gradient torque,
with a centred dipole field. It has NO membrane dynamics; the thesis's 221-particle plant
(issue 7) replaces it behind the same `Plant` protocol.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane_sil import membrane_layout
from membrane_sil import quaternion as Q
from membrane_sil.vec3 import cross as cross3
from sim_node.environment.constants import GM_EARTH_M3PS2, WGS84_EQUATORIAL_RADIUS_M
from sim_node.environment.truth_environment import EnvironmentSpec, TruthEnvironment
from sim_node.plant_interface import ActuatorInput, FloatArray, PlantStateError, PlantTruth

MU0_OVER_4PI = 1e-7


def dipole_field_eci(r_eci: FloatArray, dipole_am2: float, sign: float) -> FloatArray:
    """Centred aligned dipole, thesis eq. (3-28), m_E = sign |m_E| z_in."""
    m = np.array([0.0, 0.0, sign * dipole_am2])
    r2 = float(r_eci @ r_eci)
    r = math.sqrt(r2)
    return -MU0_OVER_4PI / r**5 * (r2 * m - 3.0 * float(m @ r_eci) * r_eci)


def orbit_to_eci(inclination_rad: float, raan_rad: float) -> FloatArray:
    """Columns: orbit-plane axes (x to the ascending node, z orbit normal) in eci; C_io^T of (3-1)."""
    ci, si, co, so = (
        math.cos(inclination_rad),
        math.sin(inclination_rad),
        math.cos(raan_rad),
        math.sin(raan_rad),
    )
    c_io = np.array([[co, so, 0.0], [-so * ci, co * ci, si], [so * si, -co * si, ci]])
    return c_io.T


class StandinPlant:
    def __init__(
        self,
        params: dict[str, Any],
        orbit: dict[str, Any],
        initial: dict[str, Any],
        environment: EnvironmentSpec | None = None,
    ) -> None:
        self._p = params
        self._inertia = np.asarray(params["hub_inertia_kgm2"], dtype=float)
        self._loop_area = np.asarray(params["loop_area_m2"], dtype=float)
        self._mu = float(params["mu_earth_m3ps2"])
        self._sign = 1.0 if params["dipole_sign"] == "thesis" else -1.0
        self._radius = float(params["earth_radius_m"]) + 1e3 * float(orbit["altitude_km"])
        self._mean_motion = math.sqrt(self._mu / self._radius**3)
        self._phase0 = math.radians(float(orbit["phase_deg"]))
        self._orbit_axes = orbit_to_eci(
            math.radians(orbit["inclination_deg"]), math.radians(orbit["raan_deg"])
        )
        self._env: TruthEnvironment | None = None
        if environment is not None and environment.tabulated:
            r0, v0 = self._circular_orbit(0.0)
            self._env = TruthEnvironment(environment, None, self._circular_orbit, r0, v0)
        # Base attitude (orbit plane: z on the orbit normal; LVLH in the thesis's order: x on the orbit
        # normal, z to nadir, turning at orbit rate), then a rigid tilt about the base x axis.
        tilt = Q.from_axis_angle([1.0, 0.0, 0.0], math.radians(initial["tilt_deg"]))
        transverse = list(initial["transverse_rate_radps"])
        self._w = np.array([transverse[0], transverse[1], float(initial["spin_rate_radps"])])
        base = self._orbit_axes
        if initial.get("base_attitude", "orbit_plane") == "lvlh":
            r, _ = self._orbit(0.0)
            normal = self._orbit_axes[:, 2]
            nadir = -r / np.linalg.norm(r)
            base = np.column_stack([normal, np.cross(nadir, normal), nadir])
        self._q = Q.multiply(Q.from_matrix(base), tilt)
        if initial.get("base_attitude", "orbit_plane") == "lvlh":  # + n_o about the orbit normal
            self._w = self._w + self._mean_motion * Q.rotate_inverse(self._q, self._orbit_axes[:, 2])
        self._t = 0.0
        self._rest = self._membrane_rest_positions()
        self._last = ActuatorInput(np.zeros(3), np.zeros(len(self._loop_area)))

    def _membrane_rest_positions(self) -> FloatArray:
        return membrane_layout.design_positions(
            int(self._p["grid_points"]) - 1, float(self._p["membrane_size_m"])
        )

    @property
    def membrane_reference_body(self) -> FloatArray:
        return self._rest

    @property
    def membrane_size_m(self) -> float:
        return float(self._p["membrane_size_m"])

    @property
    def time_s(self) -> float:
        return self._t

    @property
    def loop_count(self) -> int:
        return len(self._loop_area)

    @property
    def particle_count(self) -> int:
        return len(self._rest)

    def _orbit(self, t: float) -> tuple[FloatArray, FloatArray]:
        if self._env is not None and self._env.j2 is not None:
            return self._env.reference_orbit(t)
        return self._circular_orbit(t)

    def _field_eci(self, t: float, r: FloatArray) -> FloatArray:
        """The truth field at the CM: the dipole, or IGRF linear in time over its grid interval."""
        if self._env is None or self._env.igrf is None:
            return dipole_field_eci(r, float(self._p["earth_dipole_am2"]), self._sign)
        env = self._env
        k = env.grid_index(t)
        s = (t - k * env.step_s) / env.step_s
        out: FloatArray = (1.0 - s) * env.field_at_grid(k) + s * env.field_at_grid(k + 1)
        return out

    def _circular_orbit(self, t: float) -> tuple[FloatArray, FloatArray]:
        u = self._mean_motion * t + self._phase0
        r_o = self._radius * np.array([math.cos(u), math.sin(u), 0.0])
        v_o = self._radius * self._mean_motion * np.array([-math.sin(u), math.cos(u), 0.0])
        return self._orbit_axes @ r_o, self._orbit_axes @ v_o

    def _torque(self, t: float, q: FloatArray, cmd: ActuatorInput) -> FloatArray:
        r, _ = self._orbit(t)
        b_body = Q.rotate_inverse(q, self._field_eci(t, r))
        m_total = cmd.mtq_dipole_body + np.array([0.0, 0.0, float(cmd.loop_currents @ self._loop_area)])
        r_body = Q.rotate_inverse(q, r)
        rn = float(np.linalg.norm(r_body))
        gg = 3.0 * self._mu / rn**5 * cross3(r_body, self._inertia * r_body)  # thesis (3-39) erratum sign
        return cross3(m_total, b_body) + gg

    def _deriv(
        self, t: float, q: FloatArray, w: FloatArray, cmd: ActuatorInput
    ) -> tuple[FloatArray, FloatArray]:
        wq = np.array([w[0], w[1], w[2], 0.0])
        q_dot = 0.5 * Q.multiply(q, wq)
        w_dot = (self._torque(t, q, cmd) - cross3(w, self._inertia * w)) / self._inertia
        return q_dot, w_dot

    def advance(self, duration_s: float, command: ActuatorInput) -> None:
        self._last = command
        n = max(1, round(duration_s / float(self._p["substep_s"])))
        h = duration_s / n
        q, w, t = self._q, self._w, self._t
        for _ in range(n):
            k1q, k1w = self._deriv(t, q, w, command)
            k2q, k2w = self._deriv(t + h / 2, q + h / 2 * k1q, w + h / 2 * k1w, command)
            k3q, k3w = self._deriv(t + h / 2, q + h / 2 * k2q, w + h / 2 * k2w, command)
            k4q, k4w = self._deriv(t + h, q + h * k3q, w + h * k3w, command)
            q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            w = w + h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
            t += h
            if not (np.all(np.isfinite(q)) and np.all(np.isfinite(w))):
                raise PlantStateError(f"non-finite state at t={t:.3f} s")
            q = Q.normalize(q)
        self._q, self._w, self._t = q, w, self._t + duration_s

    def truth(self) -> PlantTruth:
        r, v = self._orbit(self._t)
        b = self._field_eci(self._t, r)
        energy = 0.5 * float(self._w @ (self._inertia * self._w))
        return PlantTruth(
            time_s=self._t,
            hub_attitude_eci=self._q.copy(),
            hub_angular_velocity_body=self._w.copy(),
            position_eci=r,
            velocity_eci=v,
            magnetic_field_eci=b,
            spin_axis_eci=Q.rotate(self._q, [0.0, 0.0, 1.0]),
            membrane_positions_body=self._rest.copy(),
            energy_j=energy,
        )


def create(
    params: dict[str, Any],
    orbit: dict[str, Any],
    initial: dict[str, Any],
    environment: dict[str, Any] | None = None,
) -> StandinPlant:
    """`environment`: the scenario's truth world (docs/environment.md), as the membrane plant's."""
    spec = None
    if environment is not None:
        from sim_node.plant.membrane_plant import environment_spec

        spec = environment_spec(environment)
        params = dict(params) | {"dipole_sign": spec.dipole_sign}
        if spec.orbit_model == "j2":  # EGM2008 GM, altitude above the WGS-84 equator (constants.py)
            params |= {"mu_earth_m3ps2": GM_EARTH_M3PS2, "earth_radius_m": WGS84_EQUATORIAL_RADIUS_M}
    return StandinPlant(params, orbit, initial, spec)
