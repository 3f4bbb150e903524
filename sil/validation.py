"""Validation of the plant against the thesis targets (§4.2, §4.4.3, §4.5.5, §5.2.2; docs/plant.md §11).

    sil validate [--cases V1,V2,...] [--json FILE] [--quick] [--formulation F] [--seconds S]
    .venv/bin/python -m sil.validation --quick

Prints a table (id, quantity, thesis value, ours, tolerance, pass, note) and writes JSON as a list
of objects with keys id, quantity, thesis, ours, tolerance, pass, note.

* V1, V2: eigenvalues of the numerical linearisation of OUR right-hand side at the spinning
  equilibrium, in coordinates co-rotating with the nominal spin (gravity, field and damping off,
  as in the thesis's modal analysis, §3.4.1 / §4.2).
* V5: feed-forward constants (5-9)/(5-10) from OUR geometry.
* V9-V11: gravity only, i = 99.5 deg, 10 deg tilt.
* V15/16, V19/20, V23/24: Table 4-5 Cases 1-3.
* V26-V29: Earth-pointing feed-forward, LVLH start, constant m_bz and I from (5-9)/(5-10), open loop.

Run lengths are not given by the thesis; the full set uses 3 300 s (the one run
length the thesis states, §5.3), `--quick` uses 300-600 s. Long cases use the formulation given by
`--formulation` (default: leapfrog, the plant's default, which `tests/plant/test_plant_formulation.py` checks
against the reference); the row's note says which. No parameter is tuned to any thesis number.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from membrane_sil import quaternion as quat
from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant.parameters import load_parameters
from sim_node.plant_interface import ActuatorInput

FloatArray = NDArray[np.float64]
CORNER = 0  # particle index of P_{1,1} (grid corner at (-7.5, -7.5))
FAST = "leapfrog"  # the default formulation (formulation.py)


@dataclass
class Row:
    id: str
    quantity: str
    thesis: Any
    ours: Any
    tolerance: str
    passed: bool | None
    note: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "quantity": self.quantity,
            "thesis": self.thesis,
            "ours": self.ours,
            "tolerance": self.tolerance,
            "pass": self.passed,
            "note": self.note,
        }


# ------------------------------------------------------------------------------ time histories
def euler_312_deg(r_rel: FloatArray) -> FloatArray:
    """(alpha1, alpha2, alpha3) in deg of R_body->base = R3(a3) R1(a1) R2(a2) (C_ob^T, thesis (4-1))."""
    a1 = math.asin(max(-1.0, min(1.0, r_rel[2, 1])))
    a2 = math.atan2(-r_rel[2, 0], r_rel[2, 2])
    a3 = math.atan2(-r_rel[0, 1], r_rel[1, 1])
    return np.degrees([a1, a2, a3])


def simulate(
    formulation: str,
    duration_s: float,
    *,
    inclination_deg: float = 99.5,
    tilt_deg: float = 10.0,
    base_attitude: str = "orbit_plane",
    mtq: Sequence[float] = (0.0, 0.0, 0.0),
    current_a: float = 0.0,
    sample_s: float = 0.5,
    extra_overrides: dict[str, Any] | None = None,
) -> dict[str, FloatArray]:
    """Run one open-loop case; return t, alpha (n, 3) deg w.r.t. the base frame, dalpha3, tilt, corner z."""
    overrides: dict[str, Any] = {
        "integrator.formulation": formulation,
        "orbit.inclination_deg": inclination_deg,
        "initial.base_attitude": base_attitude,
    }
    overrides |= extra_overrides or {}
    plant = MembranePlant.from_yaml(overrides=overrides, initial_tilt_deg=tilt_deg)
    cmd = ActuatorInput(
        mtq_dipole_body=np.asarray(mtq, dtype=float), loop_currents=np.full(plant.loop_count, current_a)
    )
    ref_z = plant.membrane_reference_body[CORNER, 2]
    ws = plant.params.initial.spin_rate_radps
    n = round(duration_s / sample_s)
    t = np.zeros(n + 1)
    alpha = np.zeros((n + 1, 3))
    tilt = np.zeros(n + 1)
    corner = np.zeros(n + 1)

    def record(k: int) -> None:
        tr = plant.truth()
        base = plant.base_axes_eci(tr.time_s)
        rot = quat.to_matrix(tr.hub_attitude_eci)
        t[k] = tr.time_s
        alpha[k] = euler_312_deg(base.T @ rot)
        tilt[k] = math.degrees(math.acos(max(-1.0, min(1.0, float(tr.spin_axis_eci @ base[:, 2])))))
        corner[k] = tr.membrane_positions_body[CORNER, 2] - ref_z

    record(0)
    for k in range(1, n + 1):
        plant.advance(sample_s, cmd)
        record(k)
    a3 = np.degrees(np.unwrap(np.radians(alpha[:, 2])))
    dalpha3 = a3 - np.degrees(ws * t)
    return {"t": t, "alpha": alpha, "dalpha3": dalpha3, "tilt": tilt, "corner": corner}


def dominant_frequencies_hz(t: FloatArray, x: FloatArray, count: int = 3, fmin: float = 0.002) -> list[float]:
    """Largest peaks of the Hann-windowed, detrended amplitude spectrum above fmin."""
    x = x - np.polyval(np.polyfit(t, x, 1), t)
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size)))
    f = np.fft.rfftfreq(x.size, t[1] - t[0])
    peaks = [
        i
        for i in range(1, spec.size - 1)
        if spec[i] >= spec[i - 1] and spec[i] >= spec[i + 1] and f[i] > fmin
    ]
    peaks.sort(key=lambda i: -spec[i])
    return [round(float(f[i]), 4) for i in peaks[:count]]


# ------------------------------------------------------------------------------ linearisation
def linear_modes(formulation: str = "reference") -> list[dict[str, Any]]:
    """Eigenvalues of the linearised plant about the spinning equilibrium (co-rotating coordinates).

    z = (xi_i, eta_i for the free particles, xi_b, eta_b, theta, omega_body): positions and
    velocities relative to the frame spinning at omega_s about the nominal spin axis, the hub's
    small rotation theta from that frame and the hub body rate. dz/dt is obtained from OUR rhs via
    the exact frame change, and the Jacobian by central differences. Returns the modes with
    0.005 < Im(lambda) < 0.6 rad/s, each with a group label (um / ua / ur / uh, thesis §4.2).
    """
    plant = MembranePlant.from_yaml(
        overrides={
            "integrator.formulation": formulation,
            "physics.gravity": False,
            "physics.structural_damping": False,
            "field.model": "off",
            "initial.base_attitude": "orbit_plane",
        },
        initial_tilt_deg=0.0,
    )
    geo = plant.geometry
    nf = geo.free.size
    ob = 6 * nf
    y0 = plant.state_vector()
    q0 = y0[ob + 6 : ob + 10].copy()
    r0 = quat.to_matrix(q0)
    ws = plant.params.initial.spin_rate_radps
    om = np.array([0.0, 0.0, ws])
    cmd = plant.zero_command()

    def to_y(z: FloatArray) -> FloatArray:
        y = np.empty_like(y0)
        xi = z[: 3 * (nf + 1)].reshape(-1, 3)
        eta = z[3 * (nf + 1) : 6 * (nf + 1)].reshape(-1, 3)
        x = xi @ r0.T
        v = (eta + np.cross(om, xi)) @ r0.T
        y[: 3 * nf] = x[:nf].reshape(-1)
        y[3 * nf : 6 * nf] = v[:nf].reshape(-1)
        y[ob : ob + 3] = x[nf]
        y[ob + 3 : ob + 6] = v[nf]
        y[ob + 6 : ob + 10] = quat.multiply(q0, quat.from_rotation_vector(z[6 * (nf + 1) : 6 * (nf + 1) + 3]))
        y[ob + 10 : ob + 13] = z[6 * (nf + 1) + 3 :]
        return y

    def zdot(z: FloatArray) -> FloatArray:
        y = to_y(z)
        plant.set_state_vector(y)
        yd = plant.state_derivative(cmd)
        xi = z[: 3 * (nf + 1)].reshape(-1, 3)
        eta = z[3 * (nf + 1) : 6 * (nf + 1)].reshape(-1, 3)
        xd = np.vstack([yd[: 3 * nf].reshape(-1, 3), yd[ob : ob + 3]])
        ad = np.vstack([yd[3 * nf : 6 * nf].reshape(-1, 3), yd[ob + 3 : ob + 6]])
        xi_d = xd @ r0 - np.cross(om, xi)
        eta_d = ad @ r0 - 2.0 * np.cross(om, eta) - np.cross(om, np.cross(om, xi))
        q = y[ob + 6 : ob + 10]
        qd = yd[ob + 6 : ob + 10]
        q0d = 0.5 * quat.multiply(q0, np.array([*om, 0.0]))
        qrel_d = quat.multiply(quat.conjugate(q0d), q) + quat.multiply(quat.conjugate(q0), qd)
        return np.concatenate([xi_d.reshape(-1), eta_d.reshape(-1), 2.0 * qrel_d[:3], yd[ob + 10 : ob + 13]])

    nz = 6 * (nf + 1) + 6
    z0 = np.zeros(nz)
    x_all = np.vstack([y0[: 3 * nf].reshape(-1, 3), y0[ob : ob + 3]])
    z0[: 3 * (nf + 1)] = (x_all @ r0).reshape(-1)
    z0[6 * (nf + 1) + 3 :] = y0[ob + 10 : ob + 13]
    steps = np.empty(nz)
    pos_step = np.tile([1e-8, 1e-8, 1e-6], nf + 1)  # in-plane steps stay far below the slack margin
    steps[: 3 * (nf + 1)] = pos_step
    steps[3 * (nf + 1) : 6 * (nf + 1)] = 1e-7
    steps[6 * (nf + 1) :] = 1e-8
    jac = np.empty((nz, nz))
    for j in range(nz):
        zp = z0.copy()
        zm = z0.copy()
        zp[j] += steps[j]
        zm[j] -= steps[j]
        jac[:, j] = (zdot(zp) - zdot(zm)) / (2.0 * steps[j])
    plant.set_state_vector(y0)
    lam, vec = np.linalg.eig(jac)

    # classification helpers
    rest = geo.rest_positions_body[geo.free]
    mirror = np.array([int(np.argmin(np.sum((rest[:, :2] + p[:2]) ** 2, axis=1))) for p in rest])  # (-x, -y)
    m_free = geo.free_mass_kg
    inertia = geo.hub_inertia_kg_m2
    modes = []
    for k in np.flatnonzero((lam.imag > 0.005) & (lam.imag < 0.6)):
        v = vec[:, k]
        xi = v[: 3 * (nf + 1)].reshape(-1, 3)
        th = v[6 * (nf + 1) : 6 * (nf + 1) + 3]
        w_tilt = inertia[0, 0] * abs(th[0]) ** 2 + inertia[1, 1] * abs(th[1]) ** 2
        w_spin = inertia[2, 2] * abs(th[2]) ** 2
        w_out = float(np.sum(m_free * np.abs(xi[:nf, 2]) ** 2)) + geo.hub_mass_kg * abs(xi[nf, 2]) ** 2
        w_in = float(np.sum(m_free * np.sum(np.abs(xi[:nf, :2]) ** 2, axis=1))) + geo.hub_mass_kg * float(
            np.sum(np.abs(xi[nf, :2]) ** 2)
        )
        total = w_tilt + w_spin + w_out + w_in
        zc = xi[:nf, 2]
        sym = float(np.real(np.sum(zc * np.conj(zc[mirror]))) / max(np.sum(np.abs(zc) ** 2), 1e-300))
        if w_in > 0.5 * total:
            group = "uh"
        elif w_spin > 0.5 * total:
            group = "ur"
        elif w_tilt / total > 1e-3 or sym < 0.0:
            group = "ua"
        else:
            group = "um"
        modes.append(
            {
                "omega_rad_s": float(lam[k].imag),
                "real": float(lam[k].real),
                "group": group,
                "tilt_share": float(w_tilt / total),
                "point_symmetry": sym,
            }
        )
    modes.sort(key=lambda m: m["omega_rad_s"])
    return modes


# ------------------------------------------------------------------------------ feed-forward
def feed_forward(inclination_deg: float) -> dict[str, float]:
    """(5-9)/(5-10) from OUR geometry.

    m_bz = n w (I_S - 2 sum m x^2)/(B0 cos i), I = 2 n w sum m x^2/(B0 A_w cos i).
    """
    plant = MembranePlant.from_yaml(overrides={"integrator.formulation": "reference"})
    geo = plant.thesis_geometry
    p = plant.params
    m = geo.particle_mass_kg
    r = geo.rest_positions_body
    sum_mx2 = float(np.sum(m * r[:, 0] ** 2))
    i_s = p.hub.inertia_diag_kg_m2[2] + float(np.sum(m * (r[:, 0] ** 2 + r[:, 1] ** 2)))
    b0 = p.field.vacuum_permeability * p.field.dipole_moment_a_m2 / (4.0 * math.pi * p.orbit.radius_m**3)
    n_o, w_s = p.orbit.mean_motion_rad_s, p.initial.spin_rate_radps
    c = math.cos(math.radians(inclination_deg))
    a_w = float(np.sum(geo.loop_area_m2))
    return {
        "m_bz": n_o * w_s * (i_s - 2.0 * sum_mx2) / (b0 * c),
        "current": 2.0 * n_o * w_s * sum_mx2 / (b0 * a_w * c),
        "sum_mx2": sum_mx2,
        "I_S": i_s,
        "A_w": a_w,
        "B0": b0,
    }


# ------------------------------------------------------------------------------ rows
def _within(ours: float, thesis: float, rel: float) -> bool:
    return abs(ours - thesis) <= rel * abs(thesis)


def rows_linear(formulation: str) -> list[Row]:
    modes = linear_modes(formulation)
    um = [m["omega_rad_s"] for m in modes if m["group"] == "um"][:2]
    ua = [m["omega_rad_s"] for m in modes if m["group"] == "ua"][:4]
    rows = []
    th_um = [0.0889, 0.141]
    ok = len(um) == 2 and all(_within(a, b, 0.05) for a, b in zip(um, th_um, strict=True))
    rows.append(
        Row(
            "V1",
            "um (out-of-plane vibration) omega, rad/s [eig (rad/s)^2]",
            "0.0889, 0.141 [0.00790, 0.0200]",
            ", ".join(f"{w:.4f}" for w in um) + " [" + ", ".join(f"{w * w:.5f}" for w in um) + "]",
            "each within 5 %",
            ok,
            f"{formulation}; numerical Jacobian of our rhs, co-rotating coordinates, "
            "no damping/gravity/field; "
            "lowest two point-symmetric modes without hub tilt. All modes < 0.6 rad/s: "
            + ", ".join(f"{m['omega_rad_s']:.4f}{m['group']}" for m in modes[:14]),
        )
    )
    th_ua = [0.0567, 0.1, 0.108, 0.114]
    ok = len(ua) == 4 and all(_within(a, b, 0.05) for a, b in zip(ua, th_ua, strict=True))
    rows.append(
        Row(
            "V2",
            "ua (rotational vibration) omega, rad/s",
            "0.0567, 0.1, 0.108, 0.114",
            ", ".join(f"{w:.4f}" for w in ua),
            "each within 5 %",
            ok,
            f"{formulation}; lowest four modes with hub tilt / line-symmetric membrane motion",
        )
    )
    return rows


def rows_feed_forward() -> list[Row]:
    ff = feed_forward(0.0)
    return [
        Row(
            "V5",
            "feed-forward m_bz cos i, A m^2",
            488.0,
            round(ff["m_bz"], 1),
            "1 %",
            _within(ff["m_bz"], 488.0, 0.01),
            f"(5-9) from our geometry: I_S = {ff['I_S']:.1f}, "
            f"sum m x^2 = {ff['sum_mx2']:.2f} kg m^2, B0 = {ff['B0']:.4e} T",
        ),
        Row(
            "V5",
            "feed-forward I cos i, A",
            2.42,
            round(ff["current"], 3),
            "1 %",
            _within(ff["current"], 2.42, 0.01),
            f"(5-10) with layout A, A_w = {ff['A_w']:.0f} m^2. The thesis's 2.42 A implies "
            f"A_w = {ff['current'] * ff['A_w'] / 2.42:.0f} m^2 (or a larger sum m x^2): the loop layout "
            "(Fig. 3-1) is missing, so this is a geometry difference, not an error",
        ),
    ]


def kinematic_dalpha3_deg(tilt_deg: float) -> float:
    """Half peak-to-peak of delta alpha_3 = alpha_3 - psi for a RIGID spin psi about an axis tilted by
    tilt_deg from the base z axis: the 3-1-2 angle coupling alone (~ tilt^2 / 4), no dynamics."""
    tilt = math.radians(tilt_deg)
    c, s = math.cos(tilt), math.sin(tilt)
    r_tilt = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    d3 = []
    for psi in np.linspace(0.0, 2.0 * math.pi, 721):
        cp, sp = math.cos(psi), math.sin(psi)
        r = r_tilt @ np.array([[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]])
        d3.append((euler_312_deg(r)[2] - math.degrees(psi) + 180.0) % 360.0 - 180.0)
    return 0.5 * float(np.ptp(d3))


def quasi_static_corner_m(params: Any, tilt_deg: float) -> float:
    """Corner deflection the gravity gradient alone holds against centrifugal stiffening: the normal
    tidal acceleration 3 n^2 rho sin(tilt) cos(tilt) at the corner radius rho, divided by omega_s^2."""
    n2 = params.orbit.mean_motion_rad_s**2
    rho = math.sqrt(2.0) * 0.5 * params.membrane.side_m
    tilt = math.radians(tilt_deg)
    a_normal = 3.0 * n2 * rho * math.sin(tilt) * math.cos(tilt)
    return a_normal / params.initial.spin_rate_radps**2


def rows_gravity(formulation: str, duration_s: float) -> list[Row]:
    h = simulate(formulation, duration_s)
    params = load_parameters()  # only the parameters: no plant (equilibrium, compile) to build
    kin = kinematic_dalpha3_deg(10.0)
    z_qs = quasi_static_corner_m(params, 10.0)
    a1m = float(np.max(np.abs(h["alpha"][:, 0])))
    a2m = float(np.max(np.abs(h["alpha"][:, 1])))
    d3 = h["dalpha3"] - np.polyval(np.polyfit(h["t"], h["dalpha3"], 1), h["t"])
    d3amp = 0.5 * float(np.ptp(d3))
    cmax = float(np.max(np.abs(h["corner"])))
    freqs = dominant_frequencies_hz(h["t"], h["corner"])
    note = f"{formulation}, {duration_s:.0f} s, i = 99.5 deg, 10 deg tilt, gravity only"
    return [
        Row(
            "V9",
            "max |alpha_ob1|, |alpha_ob2|, deg",
            10.0,
            f"{a1m:.3f}, {a2m:.3f}",
            "0.1 deg",
            abs(a1m - 10.0) <= 0.1 and abs(a2m - 10.0) <= 0.1,
            note,
        ),
        Row(
            "V10",
            "delta alpha_ob3 oscillation amplitude, deg",
            0.0438,
            round(d3amp, 4),
            "50 %",
            _within(d3amp, 0.0438, 0.5),
            note + f"; half peak-to-peak after removing the linear drift "
            f"({np.polyfit(h['t'], h['dalpha3'], 1)[0] * 1e3:.3g} mdeg/s). A RIGID spin about an axis "
            f"tilted 10 deg already gives {kin:.4f} deg (3-1-2 angle coupling, ~tilt^2/4): ours is that "
            "kinematic term; the thesis's 0.0438 is one tenth of it, so we read it as a factor-10 slip "
            "in the thesis (or another angle definition), not as a dynamics difference",
        ),
        Row(
            "V11",
            "corner P11 max |z_b|, m",
            0.00286,
            f"{cmax:.3g}",
            "factor 2",
            0.5 <= cmax / 0.00286 <= 2.0,
            note + f"; spectrum peaks {freqs} Hz (thesis 0.0157, 0.0187, 0.0470). The tidal load "
            f"normal to the tilted membrane held by centrifugal stiffening gives {z_qs * 1e3:.2f} mm "
            "(3 n^2 rho sin cos tilt / omega_s^2), which ours matches; the thesis's 2.86 mm is ~5x "
            "that, presumably a start transient (its initial shape is not the exact spinning "
            "equilibrium we start from); unresolved",
        ),
    ]


EM_CASES = {
    "1": {
        "mtq": (0.0, 0.0, 200.0),
        "current": 0.0,
        "ids": ("V15", "V16"),
        "alpha": 39.0,
        "d3": 27.3,
        "corner": 0.323,
    },
    "2": {
        "mtq": (200.0, 0.0, 0.0),
        "current": 0.0,
        "ids": ("V19", "V20"),
        "alpha": 10.0,
        "d3": 0.74,
        "corner": 0.0315,
    },
    "3": {
        "mtq": (0.0, 0.0, 0.0),
        "current": 1.0,
        "ids": ("V23", "V24"),
        "alpha": 41.7,
        "d3": 33.4,
        "corner": 0.416,
    },
}


def rows_em(case: str, formulation: str, duration_s: float) -> list[Row]:
    c = EM_CASES[case]
    h = simulate(formulation, duration_s, mtq=c["mtq"], current_a=c["current"])
    amax = float(np.max(np.abs(h["alpha"][:, :2])))
    tilt_max = float(np.max(h["tilt"]))
    d3 = float(np.max(np.abs(h["dalpha3"])))
    cmax = float(np.max(np.abs(h["corner"])))
    freqs = dominant_frequencies_hz(h["t"], h["corner"])
    note = (
        f"{formulation}, {duration_s:.0f} s (thesis run length unknown); chaotic case: only maxima "
        f"and spectra are comparable; layout A (A_w = 225 m^2)"
    )
    return [
        Row(
            c["ids"][0],
            f"Case {case}: max |alpha1,2|; max |delta alpha3|, deg",
            f"{c['alpha']}; {c['d3']}",
            f"{amax:.1f}; {d3:.1f}",
            "factor 1.5 on each",
            1 / 1.5 <= amax / c["alpha"] <= 1.5 and 1 / 1.5 <= d3 / c["d3"] <= 1.5,
            note + f"; max spin-axis tilt {tilt_max:.1f} deg",
        ),
        Row(
            c["ids"][1],
            f"Case {case}: corner P11 max |z_b|, m",
            c["corner"],
            f"{cmax:.3f}",
            "factor 1.5",
            1 / 1.5 <= cmax / c["corner"] <= 1.5,
            note + f"; spectrum peaks {freqs} Hz",
        ),
    ]


def rows_earth_pointing(inclination_deg: float, formulation: str, duration_s: float) -> list[Row]:
    ff = feed_forward(inclination_deg)
    h = simulate(
        formulation,
        duration_s,
        inclination_deg=inclination_deg,
        tilt_deg=0.0,
        base_attitude="lvlh",
        mtq=(0.0, 0.0, ff["m_bz"]),
        current_a=ff["current"],
    )
    a1 = float(np.max(np.abs(h["alpha"][:, 0])))
    tilt = float(np.max(h["tilt"]))
    cmax = float(np.max(np.abs(h["corner"])))
    ids, ta, tc = (("V26", "V27"), 0.371, 0.261) if inclination_deg == 0.0 else (("V28", "V29"), 14.0, 0.330)
    note = (
        f"{formulation}, {duration_s:.0f} s, LVLH start, open loop m_bz = {ff['m_bz']:.1f} A m^2, "
        f"I = {ff['current']:.3f} A (from our geometry; "
        f"thesis {488 / math.cos(math.radians(inclination_deg)):.0f}, "
        f"{2.42 / math.cos(math.radians(inclination_deg)):.2f})"
    )
    return [
        Row(
            ids[0],
            f"i = {inclination_deg:g} deg: max |alpha_hb1|, deg",
            ta,
            f"{a1:.3f}",
            "factor 1.5",
            1 / 1.5 <= a1 / ta <= 1.5,
            note + f"; max spin-axis angle from nadir {tilt:.3f} deg",
        ),
        Row(
            ids[1],
            f"i = {inclination_deg:g} deg: corner P11 max |z_b|, m",
            tc,
            f"{cmax:.3f}",
            "factor 1.5",
            1 / 1.5 <= cmax / tc <= 1.5,
            note,
        ),
    ]


ALL_IDS = (
    "V1",
    "V2",
    "V5",
    "V9",
    "V10",
    "V11",
    "V15",
    "V16",
    "V19",
    "V20",
    "V23",
    "V24",
    "V26",
    "V27",
    "V28",
    "V29",
)


def run_validation(
    cases: Sequence[str] | None = None,
    quick: bool = False,
    formulation: str = FAST,
    seconds: float | None = None,
) -> list[Row]:
    want = set(cases or ALL_IDS)
    rows: list[Row] = []

    def dur(full: float, short: float) -> float:
        return seconds if seconds is not None else (short if quick else full)

    if want & {"V1", "V2"}:
        rows += rows_linear("reference")
    if "V5" in want:
        rows += rows_feed_forward()
    if want & {"V9", "V10", "V11"}:
        rows += rows_gravity(formulation, dur(3300.0, 300.0))
    for case, c in EM_CASES.items():
        if want & set(c["ids"]):
            rows += rows_em(case, formulation, dur(3300.0, 600.0))
    if want & {"V26", "V27"}:
        rows += rows_earth_pointing(0.0, formulation, dur(3300.0, 600.0))
    if want & {"V28", "V29"}:
        rows += rows_earth_pointing(10.0, formulation, dur(3300.0, 600.0))
    return [r for r in rows if r.id in want]


def format_table(rows: Sequence[Row]) -> str:
    lines = [f"{'id':<5} {'quantity':<52} {'thesis':<32} {'ours':<32} {'tolerance':<18} {'pass':<5} note"]
    for r in rows:
        p = "-" if r.passed is None else ("yes" if r.passed else "NO")
        lines.append(
            f"{r.id:<5} {r.quantity[:52]:<52} {str(r.thesis)[:32]:<32} {str(r.ours)[:32]:<32} "
            f"{r.tolerance:<18} {p:<5} {r.note}"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="sil validate", description=__doc__.splitlines()[0])
    parser.add_argument("--cases", default=None, help="comma-separated ids, e.g. V1,V2,V26 (default: all)")
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--quick", action="store_true", help="short runs (300-600 s)")
    parser.add_argument("--formulation", default=FAST, choices=("reference", FAST, "scaled_inplane"))
    parser.add_argument("--seconds", type=float, default=None, help="override every run length")
    args = parser.parse_args(argv)
    cases = [c.strip().upper() for c in args.cases.split(",")] if args.cases else None
    if cases:
        unknown = sorted(set(cases) - set(ALL_IDS))
        if unknown:
            parser.error(f"unknown case id(s) {unknown}; available: {','.join(ALL_IDS)}")
    t0 = time.perf_counter()
    rows = run_validation(cases, args.quick, args.formulation, args.seconds)
    print(format_table(rows))
    print(
        f"{sum(bool(r.passed) for r in rows)}/{len(rows)} rows within tolerance; "
        f"{time.perf_counter() - t0:.0f} s"
    )
    if args.json is not None:
        args.json.write_text(json.dumps([r.as_dict() for r in rows], indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
