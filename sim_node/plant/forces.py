"""Compiled (numba) force kernels of the nonlinear plant (thesis §3.2-§3.3).

State vector layout (`y`, float64, length 6 n_f + 13), all in eci axes unless noted, positions
and velocities RELATIVE TO THE ANALYTIC REFERENCE ORBIT POINT r_ref(t) (a freely falling,
non-rotating frame; differential gravity keeps the inertial physics of (3-3), (3-35), (3-36)):

    y[0        : 3 n_f]   free particle positions x_i           (m)
    y[3 n_f    : 6 n_f]   free particle velocities v_i          (m/s)
    y[6 n_f    : +3]      hub CM position x_b                   (m)
    y[6 n_f+3  : +3]      hub CM velocity v_b                   (m/s)
    y[6 n_f+6  : +4]      hub_attitude_eci q (x, y, z, w)       body -> eci
    y[6 n_f+10 : +3]      hub angular velocity, body axes       (rad/s)

Particles rigidly on the hub are not states: r = x_b + R rho, v = v_b + R (omega x rho).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from sim_node.plant.numba_cache import CACHE  # the source-keyed cache directory (numba_cache.py)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
UIntArray = NDArray[np.uint64]

FIELD_OFF = 0
FIELD_DIPOLE = 1
FIELD_UNIFORM = 2
FIELD_TABLE = 3  # linear in time over the current environment grid interval (IGRF, environment.md)
ORBIT_CIRCULAR = 0  # the analytic circular reference orbit (3-1)-(3-2)
ORBIT_TABLE = 1  # a cubic Hermite segment of a propagated orbit (J2)
_ASIN_SERIES_MAX_SIN2 = 0.03**2  # bending joints: series for phi / sin(phi) below |sin(phi)| = 0.03


class KernelModel(NamedTuple):
    """Flat, numba-friendly copy of the geometry and environment (see membrane_plant.py)."""

    n_particles: int
    element_nodes: IntArray
    element_stiffness: FloatArray
    element_damping: FloatArray
    element_rest_length: FloatArray
    element_buckling_length: FloatArray
    wire_nodes: IntArray
    wire_loop: IntArray
    wire_stiffness: FloatArray
    wire_rest_length: FloatArray
    joint_nodes: IntArray
    joint_wires: IntArray  # (n_j, 2): wire elements joint_nodes[:, 0:2] and [:, 1:3] (same direction)
    joint_stiffness: FloatArray
    joint_rest_angle: FloatArray
    free: IntArray
    attached: IntArray
    # the membrane elements on unit-stride runs (membrane_stencil.py) and the kernel's scratch
    stencil_plane_of: IntArray  # (n_p,)
    stencil_runs: UIntArray  # (n_runs, 4): i0, j0, length, first slot
    stencil_stiffness: FloatArray  # (n_slots,)
    stencil_damping: FloatArray
    stencil_rest_length: FloatArray
    stencil_buckling_length: FloatArray
    stencil_element_slot: IntArray  # (n_e,) slot of element e (element_* arrays -> stencil_* arrays)
    free_plane: IntArray  # (n_f,) plane index of free particle k
    attached_plane: IntArray  # (n_a,) plane index of attached particle k
    wire_plane_nodes: IntArray  # (n_w, 2) wire_nodes as plane indices
    joint_plane_nodes: IntArray  # (n_j, 3) joint_nodes as plane indices
    work_planes: FloatArray  # (9, n_planes) scratch, see membrane_stencil.work_planes
    work_slots: FloatArray  # (3, n_slots) scratch: force of each slot
    work_segments: FloatArray  # (n_w, 4) scratch: unit vector and length of each wire element
    free_mass: FloatArray
    free_inverse_mass: FloatArray  # 1 / free_mass (the same float as dividing inside the loop)
    attached_offset: FloatArray  # (n_a, 3) body axes, from the hub CM
    hub_mass: float
    hub_inertia: FloatArray  # (3, 3)
    hub_inertia_inv: FloatArray  # (3, 3)
    mu: float
    orbit_radius: float
    mean_motion: float
    orbit_phase: float
    orbit_p: FloatArray  # (3,) eci unit vector of x_o (ascending node)
    orbit_q: FloatArray  # (3,) eci unit vector of y_o
    orbit_model: int  # ORBIT_CIRCULAR | ORBIT_TABLE
    orbit_segment: FloatArray  # (14,) t0, h, r0, v0, r1, v1 of the current grid interval (ORBIT_TABLE)
    field_model: int
    field_dipole_z: float  # mu0 / (4 pi) * m_E,z  (signed by dipole_sign)
    uniform_field: FloatArray  # (3,) T, eci
    field_segment: FloatArray  # (8,) t0, h, B0, B1 of the current grid interval (FIELD_TABLE)
    gravity_on: bool
    damping_on: bool
    bending_on: bool


def state_size(n_free: int) -> int:
    return 6 * n_free + 13


def with_elements(model: KernelModel, **element_arrays: FloatArray) -> KernelModel:
    """`model` with some of element_stiffness / element_damping / element_rest_length /
    element_buckling_length replaced, and the stencil copies the force kernel reads kept equal."""
    stencil_names = {
        "element_stiffness": "stencil_stiffness",
        "element_damping": "stencil_damping",
        "element_rest_length": "stencil_rest_length",
        "element_buckling_length": "stencil_buckling_length",
    }
    changes: dict[str, Any] = {}
    for name, values in element_arrays.items():
        if name not in stencil_names:
            raise ValueError(f"{name} is not a membrane element array ({sorted(stencil_names)})")
        values = np.ascontiguousarray(values, dtype=np.float64)
        on_stencil = getattr(model, stencil_names[name]).copy()
        on_stencil[model.stencil_element_slot] = values
        changes[name] = values
        changes[stencil_names[name]] = on_stencil
    return model._replace(**changes)


@njit(cache=CACHE, error_model="numpy")
def reference_orbit(t: float, model: KernelModel) -> tuple[FloatArray, FloatArray]:
    """Reference orbit point and velocity, eci: analytic circular (3-1)-(3-2), u = n t + phi_o, or
    the cubic Hermite segment of a propagated orbit (ORBIT_TABLE)."""
    if model.orbit_model == ORBIT_TABLE:
        return _hermite_orbit(t, model.orbit_segment)
    u = model.mean_motion * t + model.orbit_phase
    cu, su = math.cos(u), math.sin(u)
    r = np.empty(3)
    v = np.empty(3)
    rv = model.orbit_radius * model.mean_motion
    for c in range(3):
        r[c] = model.orbit_radius * (cu * model.orbit_p[c] + su * model.orbit_q[c])
        v[c] = rv * (-su * model.orbit_p[c] + cu * model.orbit_q[c])
    return r, v


@njit(cache=CACHE, error_model="numpy")
def _hermite_orbit(t: float, seg: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Position and velocity of the cubic Hermite through (r0, v0) at t0 and (r1, v1) at t0 + h."""
    h = seg[1]
    s = (t - seg[0]) / h
    s2 = s * s
    s3 = s2 * s
    a0, a1, a2, a3 = 2.0 * s3 - 3.0 * s2 + 1.0, (s3 - 2.0 * s2 + s) * h, -2.0 * s3 + 3.0 * s2, (s3 - s2) * h
    d0, d1 = (6.0 * s2 - 6.0 * s) / h, 3.0 * s2 - 4.0 * s + 1.0
    d2, d3 = (-6.0 * s2 + 6.0 * s) / h, 3.0 * s2 - 2.0 * s
    r = np.empty(3)
    v = np.empty(3)
    for c in range(3):
        r0, v0, r1, v1 = seg[2 + c], seg[5 + c], seg[8 + c], seg[11 + c]
        r[c] = a0 * r0 + a1 * v0 + a2 * r1 + a3 * v1
        v[c] = d0 * r0 + d1 * v0 + d2 * r1 + d3 * v1
    return r, v


@njit(cache=CACHE, error_model="numpy")
def differential_gravity(
    x0: float, x1: float, x2: float, p0: float, p1: float, p2: float, r0: float, mu: float
) -> tuple[float, float, float]:
    """g(r_ref + x) - g(r_ref) for point-mass gravity (3-35), without cancellation.

    r_ref = (p0, p1, p2) with |r_ref| = r0. Uses 1/|r|^3 - 1/r0^3 = (r0^3 - |r|^3) / (|r|^3 r0^3)
    and r0 - |r| = -(2 r_ref.x + |x|^2) / (r0 + |r|). Scalars only (no struct copies per call).
    """
    rx, ry, rz = p0 + x0, p1 + x1, p2 + x2
    rn = math.sqrt(rx * rx + ry * ry + rz * rz)
    dot2 = 2.0 * (p0 * x0 + p1 * x1 + p2 * x2) + x0 * x0 + x1 * x1 + x2 * x2
    r0_minus_r = -dot2 / (r0 + rn)
    rn3 = rn * rn * rn
    inv_diff = r0_minus_r * (r0 * r0 + r0 * rn + rn * rn) / (rn3 * r0 * r0 * r0)
    return (
        -mu * (x0 / rn3 + p0 * inv_diff),
        -mu * (x1 / rn3 + p1 * inv_diff),
        -mu * (x2 / rn3 + p2 * inv_diff),
    )


@njit(cache=CACHE, error_model="numpy")
def geomagnetic_field(t: float, r_cm: FloatArray, model: KernelModel) -> FloatArray:
    """Centred dipole (3-28) at the CM: B = -mu0/(4 pi r^5) {r^2 m_E - 3 (m_E . r) r}, eci; or the
    tabulated field (FIELD_TABLE) linear in time over the current grid interval."""
    b = np.zeros(3)
    if model.field_model == FIELD_DIPOLE:
        r2 = r_cm[0] * r_cm[0] + r_cm[1] * r_cm[1] + r_cm[2] * r_cm[2]
        rn = math.sqrt(r2)
        k = -1.0 / (r2 * r2 * rn)
        mz = model.field_dipole_z
        mdotr = mz * r_cm[2]
        b[0] = k * (-3.0 * mdotr * r_cm[0])
        b[1] = k * (-3.0 * mdotr * r_cm[1])
        b[2] = k * (r2 * mz - 3.0 * mdotr * r_cm[2])
    elif model.field_model == FIELD_UNIFORM:
        b[0] = model.uniform_field[0]
        b[1] = model.uniform_field[1]
        b[2] = model.uniform_field[2]
    elif model.field_model == FIELD_TABLE:
        seg = model.field_segment
        s = (t - seg[0]) / seg[1]
        for c in range(3):
            b[c] = (1.0 - s) * seg[2 + c] + s * seg[5 + c]
    return b


@njit(cache=CACHE, error_model="numpy")
def attitude_matrix(q0: float, q1: float, q2: float, q3: float) -> FloatArray:
    """R (body -> eci) of the normalised (x, y, z, w) quaternion."""
    n = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    x, y, z, w = q0 / n, q1 / n, q2 / n, q3 / n
    r = np.empty((3, 3))
    r[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    r[0, 1] = 2.0 * (x * y - z * w)
    r[0, 2] = 2.0 * (x * z + y * w)
    r[1, 0] = 2.0 * (x * y + z * w)
    r[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    r[1, 2] = 2.0 * (y * z - x * w)
    r[2, 0] = 2.0 * (x * z - y * w)
    r[2, 1] = 2.0 * (y * z + x * w)
    r[2, 2] = 1.0 - 2.0 * (x * x + y * y)
    return r


@njit(cache=CACHE, error_model="numpy")
def fill_particles(y: FloatArray, model: KernelModel, pos: FloatArray, vel: FloatArray) -> FloatArray:
    """Positions / velocities of all particles (relative to r_ref, eci); returns R (body -> eci)."""
    nf = model.free.size
    ob = 6 * nf
    for k in range(nf):
        p = model.free[k]
        for c in range(3):
            pos[p, c] = y[3 * k + c]
            vel[p, c] = y[3 * nf + 3 * k + c]
    rot = attitude_matrix(y[ob + 6], y[ob + 7], y[ob + 8], y[ob + 9])
    wb0, wb1, wb2 = y[ob + 10], y[ob + 11], y[ob + 12]
    w0 = rot[0, 0] * wb0 + rot[0, 1] * wb1 + rot[0, 2] * wb2
    w1 = rot[1, 0] * wb0 + rot[1, 1] * wb1 + rot[1, 2] * wb2
    w2 = rot[2, 0] * wb0 + rot[2, 1] * wb1 + rot[2, 2] * wb2
    for k in range(model.attached.size):
        p = model.attached[k]
        a0, a1, a2 = model.attached_offset[k, 0], model.attached_offset[k, 1], model.attached_offset[k, 2]
        r0 = rot[0, 0] * a0 + rot[0, 1] * a1 + rot[0, 2] * a2
        r1 = rot[1, 0] * a0 + rot[1, 1] * a1 + rot[1, 2] * a2
        r2 = rot[2, 0] * a0 + rot[2, 1] * a1 + rot[2, 2] * a2
        pos[p, 0] = y[ob] + r0
        pos[p, 1] = y[ob + 1] + r1
        pos[p, 2] = y[ob + 2] + r2
        vel[p, 0] = y[ob + 3] + w1 * r2 - w2 * r1
        vel[p, 1] = y[ob + 4] + w2 * r0 - w0 * r2
        vel[p, 2] = y[ob + 5] + w0 * r1 - w1 * r0
    return rot


@njit(cache=CACHE, error_model="numpy")
def _planes_from_particles(pos: FloatArray, vel: FloatArray, model: KernelModel) -> None:
    """Copy (n_p, 3) positions and velocities onto the work planes and zero the force planes."""
    planes = model.work_planes
    plane_of = model.stencil_plane_of
    for p in range(plane_of.size):
        q = plane_of[p]
        for c in range(3):
            planes[c, q] = pos[p, c]
            planes[3 + c, q] = vel[p, c]
    planes[6:9, :] = 0.0


@njit(cache=CACHE, error_model="numpy")
def _add_plane_forces(model: KernelModel, frc: FloatArray) -> None:
    planes = model.work_planes
    plane_of = model.stencil_plane_of
    for p in range(plane_of.size):
        q = plane_of[p]
        frc[p, 0] += planes[6, q]
        frc[p, 1] += planes[7, q]
        frc[p, 2] += planes[8, q]


@njit(cache=CACHE, error_model="numpy")
def _membrane_runs(model: KernelModel, damping: bool) -> None:
    """Membrane line elements on the filled planes, added to the force planes: tension-only spring
    with buckling plateau (3-8) and damper (3-9), F = k max(l - l0, -l_cr) + c dl/dt along d."""
    planes = model.work_planes
    px, py, pz, vx, vy, vz = planes[0], planes[1], planes[2], planes[3], planes[4], planes[5]
    fx, fy, fz = planes[6], planes[7], planes[8]
    k, c = model.stencil_stiffness, model.stencil_damping
    l0, lcr = model.stencil_rest_length, model.stencil_buckling_length
    s0, s1, s2 = model.work_slots[0], model.work_slots[1], model.work_slots[2]
    c_on = 1.0 if damping else 0.0
    runs = model.stencil_runs  # unsigned: no negative-index wrap-around, so the loops vectorise
    for r in range(runs.shape[0]):
        i0, j0, n, first = runs[r, 0], runs[r, 1], runs[r, 2], runs[r, 3]
        for t in range(n):
            i, j, e = i0 + t, j0 + t, first + t
            dx0, dx1, dx2 = px[j] - px[i], py[j] - py[i], pz[j] - pz[i]
            length = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
            inv = 1.0 / length
            d0, d1, d2 = dx0 * inv, dx1 * inv, dx2 * inv
            stretch = length - l0[e]
            plateau = -lcr[e]
            f = k[e] * (stretch if stretch > plateau else plateau)
            ldot = d0 * (vx[j] - vx[i]) + d1 * (vy[j] - vy[i]) + d2 * (vz[j] - vz[i])
            f += (c_on * c[e]) * ldot
            s0[e], s1[e], s2[e] = f * d0, f * d1, f * d2
        for t in range(n):
            i, e = i0 + t, first + t
            fx[i] += s0[e]
            fy[i] += s1[e]
            fz[i] += s2[e]
        for t in range(n):
            j, e = j0 + t, first + t
            fx[j] -= s0[e]
            fy[j] -= s1[e]
            fz[j] -= s2[e]


@njit(cache=CACHE, error_model="numpy")
def _wire_forces(model: KernelModel, b_eci: FloatArray, loop_currents: FloatArray, lorentz: bool) -> None:
    """Wire tension (3-16)-(3-17), bending (3-18)-(3-24) and, if `lorentz`, the Lorentz force
    (3-26)-(3-27) on the filled planes, added to the force planes."""
    planes = model.work_planes
    px, py, pz = planes[0], planes[1], planes[2]
    fx, fy, fz = planes[6], planes[7], planes[8]
    # wire axial springs E_w A_w (l - l0) / l0, no cut-off (3-17); each segment's unit vector and
    # length are kept for the bending joints, which are made of two consecutive segments
    nw = model.wire_plane_nodes.shape[0]
    seg = model.work_segments
    b0, b1, b2 = b_eci[0], b_eci[1], b_eci[2]
    for e in range(nw):
        i, j = model.wire_plane_nodes[e, 0], model.wire_plane_nodes[e, 1]
        dx0, dx1, dx2 = px[j] - px[i], py[j] - py[i], pz[j] - pz[i]
        length = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        inv = 1.0 / length
        seg[e, 0], seg[e, 1], seg[e, 2], seg[e, 3] = dx0 * inv, dx1 * inv, dx2 * inv, length
        f = model.wire_stiffness[e] * (length - model.wire_rest_length[e]) * inv
        fx[i] += f * dx0
        fy[i] += f * dx1
        fz[i] += f * dx2
        fx[j] -= f * dx0
        fy[j] -= f * dx1
        fz[j] -= f * dx2
        if lorentz:
            # (I/2) l d_I x B to each end node of the element (3-26)-(3-27)
            h = 0.5 * loop_currents[model.wire_loop[e]]
            l0_, l1_, l2_ = h * (dx1 * b2 - dx2 * b1), h * (dx2 * b0 - dx0 * b2), h * (dx0 * b1 - dx1 * b0)
            fx[i] += l0_
            fy[i] += l1_
            fz[i] += l2_
            fx[j] += l0_
            fy[j] += l1_
            fz[j] += l2_
    if not model.bending_on:
        return
    # wire bending: rotational spring E_w J_w / l0 at each joint, restoring sign (gradient of
    # E = k (phi - phi_0)^2 / 2; see docs/plant.md, bending-sign erratum), phi / sin(phi) guard
    for e in range(model.joint_plane_nodes.shape[0]):
        a, b, c = model.joint_plane_nodes[e, 0], model.joint_plane_nodes[e, 1], model.joint_plane_nodes[e, 2]
        w1, w2 = model.joint_wires[e, 0], model.joint_wires[e, 1]
        d10, d11, d12, l1 = seg[w1, 0], seg[w1, 1], seg[w1, 2], seg[w1, 3]
        d20, d21, d22, l2 = seg[w2, 0], seg[w2, 1], seg[w2, 2], seg[w2, 3]
        cs = d10 * d20 + d11 * d21 + d12 * d22
        x0 = d11 * d22 - d12 * d21
        x1 = d12 * d20 - d10 * d22
        x2 = d10 * d21 - d11 * d20
        sn2 = x0 * x0 + x1 * x1 + x2 * x2
        rest = model.joint_rest_angle[e]
        if rest == 0.0 and cs > 0.0 and sn2 < _ASIN_SERIES_MAX_SIN2:
            # phi / sin(phi) = asin(x) / x, x = sin(phi) < 0.03: Taylor series to x^8, truncation
            # below 2e-17 relative (the wire sides bend by ~1e-3 rad); saves atan2, sqrt, divide
            ratio = 1.0 + sn2 * (1.0 / 6.0 + sn2 * (3.0 / 40.0 + sn2 * (5.0 / 112.0 + sn2 * (35.0 / 1152.0))))
        else:
            sn = math.sqrt(sn2)
            phi = math.atan2(sn, cs)
            dphi = phi - rest
            if sn > 1e-9:
                ratio = dphi / sn
            elif cs > 0.0 and rest == 0.0:
                ratio = 1.0 + phi * phi / 6.0  # phi / sin(phi) near 0
            else:
                ratio = 0.0  # bending direction undefined (folded back or straight with phi_0 != 0)
        g = model.joint_stiffness[e] * ratio
        g2 = g / l2
        g1 = g / l1
        fc0 = g2 * (d10 - cs * d20)
        fc1 = g2 * (d11 - cs * d21)
        fc2 = g2 * (d12 - cs * d22)
        fa0 = -g1 * (d20 - cs * d10)
        fa1 = -g1 * (d21 - cs * d11)
        fa2 = -g1 * (d22 - cs * d12)
        fx[a] += fa0
        fy[a] += fa1
        fz[a] += fa2
        fx[c] += fc0
        fy[c] += fc1
        fz[c] += fc2
        fx[b] -= fa0 + fc0
        fy[b] -= fa1 + fc1
        fz[b] -= fa2 + fc2


@njit(cache=CACHE, error_model="numpy")
def membrane_forces(
    pos: FloatArray, vel: FloatArray, model: KernelModel, frc: FloatArray, damping: bool
) -> None:
    """Add the membrane line-element forces (3-8), (3-9) of particles at pos / vel to frc."""
    _planes_from_particles(pos, vel, model)
    _membrane_runs(model, damping)
    _add_plane_forces(model, frc)


@njit(cache=CACHE, error_model="numpy")
def structural_forces(
    pos: FloatArray, vel: FloatArray, model: KernelModel, frc: FloatArray, damping: bool
) -> None:
    """Add membrane (3-5)-(3-9), wire tension (3-16)-(3-17) and wire bending (3-18)-(3-24) forces."""
    _planes_from_particles(pos, vel, model)
    _membrane_runs(model, damping)
    _wire_forces(model, np.zeros(3), np.zeros(1), False)
    _add_plane_forces(model, frc)


@njit(cache=CACHE, error_model="numpy")
def centre_of_mass_offset(y: FloatArray, model: KernelModel) -> FloatArray:
    """System CM relative to r_ref (eci): free particles + hub (attached masses lumped)."""
    nf = model.free.size
    ob = 6 * nf
    acc = np.zeros(3)
    total = model.hub_mass
    for c in range(3):
        acc[c] = model.hub_mass * y[ob + c]
    for k in range(nf):
        mk = model.free_mass[k]
        total += mk
        for c in range(3):
            acc[c] += mk * y[3 * k + c]
    for c in range(3):
        acc[c] /= total
    return acc


@njit(cache=CACHE, error_model="numpy")
def rhs(
    t: float,
    y: FloatArray,
    dy: FloatArray,
    model: KernelModel,
    mtq_dipole_body: FloatArray,
    loop_currents: FloatArray,
    pos: FloatArray,
    vel: FloatArray,
    frc: FloatArray,
) -> None:
    """dy/dt of the whole plant (3-3), (3-36)-(3-40), (3-43).

    Works on the model's planes (membrane_stencil.py): particle positions and velocities are
    written there straight from y, every internal and Lorentz force is summed there. pos / vel /
    frc are not used (kept for the integrators' call signature).
    """
    nf = model.free.size
    ob = 6 * nf
    planes = model.work_planes
    px, py, pz, vx, vy, vz = planes[0], planes[1], planes[2], planes[3], planes[4], planes[5]
    fx, fy, fz = planes[6], planes[7], planes[8]
    free_plane = model.free_plane
    # free particles onto the planes; the system CM relative to r_ref in the same pass
    mass_total = model.hub_mass
    xc0, xc1, xc2 = model.hub_mass * y[ob], model.hub_mass * y[ob + 1], model.hub_mass * y[ob + 2]
    n3 = 3 * nf
    for k in range(nf):
        q = free_plane[k]
        x0, x1, x2 = y[3 * k], y[3 * k + 1], y[3 * k + 2]
        px[q], py[q], pz[q] = x0, x1, x2
        vx[q], vy[q], vz[q] = y[n3 + 3 * k], y[n3 + 3 * k + 1], y[n3 + 3 * k + 2]
        mk = model.free_mass[k]
        mass_total += mk
        xc0 += mk * x0
        xc1 += mk * x1
        xc2 += mk * x2
    # particles rigidly on the hub: r = x_b + R rho, v = v_b + omega x R rho
    rot = attitude_matrix(y[ob + 6], y[ob + 7], y[ob + 8], y[ob + 9])
    wb0, wb1, wb2 = y[ob + 10], y[ob + 11], y[ob + 12]
    w0 = rot[0, 0] * wb0 + rot[0, 1] * wb1 + rot[0, 2] * wb2
    w1 = rot[1, 0] * wb0 + rot[1, 1] * wb1 + rot[1, 2] * wb2
    w2 = rot[2, 0] * wb0 + rot[2, 1] * wb1 + rot[2, 2] * wb2
    attached_plane = model.attached_plane
    for k in range(attached_plane.size):
        q = attached_plane[k]
        a0, a1, a2 = model.attached_offset[k, 0], model.attached_offset[k, 1], model.attached_offset[k, 2]
        r0 = rot[0, 0] * a0 + rot[0, 1] * a1 + rot[0, 2] * a2
        r1 = rot[1, 0] * a0 + rot[1, 1] * a1 + rot[1, 2] * a2
        r2 = rot[2, 0] * a0 + rot[2, 1] * a1 + rot[2, 2] * a2
        px[q], py[q], pz[q] = y[ob] + r0, y[ob + 1] + r1, y[ob + 2] + r2
        vx[q] = y[ob + 3] + w1 * r2 - w2 * r1
        vy[q] = y[ob + 4] + w2 * r0 - w0 * r2
        vz[q] = y[ob + 5] + w0 * r1 - w1 * r0
    fx[:] = 0.0
    fy[:] = 0.0
    fz[:] = 0.0

    r_ref, _v_ref = reference_orbit(t, model)
    r_cm = np.empty(3)
    r_cm[0] = r_ref[0] + xc0 / mass_total
    r_cm[1] = r_ref[1] + xc1 / mass_total
    r_cm[2] = r_ref[2] + xc2 / mass_total
    b_eci = geomagnetic_field(t, r_cm, model)  # uniform over the craft (§4.5.1)

    _membrane_runs(model, model.damping_on)
    _wire_forces(model, b_eci, loop_currents, model.field_model != FIELD_OFF)

    # free particles (3-3) with differential point-mass gravity (3-35): g(r_ref + x) - g(r_ref)
    # = [g(r_b) - g(r_ref)] (exact, at the hub CM r_b = r_ref + x_b) + [g(r_b + rho) - g(r_b)]
    # expanded to second order in rho = x - x_b (|rho| < 11 m, so the omitted third-order term is
    # ~1e-11 of the tidal term, 2e-16 m/s^2): no square root or division per particle.
    p0, p1, p2, r0, mu = r_ref[0], r_ref[1], r_ref[2], model.orbit_radius, model.mu
    if model.orbit_model == ORBIT_TABLE:
        r0 = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    gravity_on = model.gravity_on
    gb0, gb1, gb2 = 0.0, 0.0, 0.0
    t1, t2, u0, u1, u2 = 0.0, 0.0, 0.0, 0.0, 0.0
    xb0, xb1, xb2 = y[ob], y[ob + 1], y[ob + 2]
    if gravity_on:
        gb0, gb1, gb2 = differential_gravity(xb0, xb1, xb2, p0, p1, p2, r0, mu)
        rb0, rb1, rb2 = p0 + xb0, p1 + xb1, p2 + xb2
        rb = math.sqrt(rb0 * rb0 + rb1 * rb1 + rb2 * rb2)
        u0, u1, u2 = rb0 / rb, rb1 / rb, rb2 / rb
        t1 = mu / (rb * rb * rb)  # mu / R^3
        t2 = 1.5 * t1 / rb  # 3 mu / (2 R^4)
    free_inverse_mass = model.free_inverse_mass
    for k in range(nf):
        q = free_plane[k]
        inv_m = free_inverse_mass[k]
        ix, iv = 3 * k, n3 + 3 * k
        r0_, r1_, r2_ = y[ix] - xb0, y[ix + 1] - xb1, y[ix + 2] - xb2  # rho
        xi = r0_ * u0 + r1_ * u1 + r2_ * u2
        a = 3.0 * t1 * xi - t2 * (5.0 * xi * xi - (r0_ * r0_ + r1_ * r1_ + r2_ * r2_))
        b = 2.0 * t2 * xi - t1
        dy[ix] = y[iv]
        dy[ix + 1] = y[iv + 1]
        dy[ix + 2] = y[iv + 2]
        # g = g_b - t1 (rho - 3 xi u) - t2 [(5 xi^2 - rho^2) u - 2 xi rho] = g_b + a u + b rho
        dy[iv] = fx[q] * inv_m + (gb0 + a * u0 + b * r0_)
        dy[iv + 1] = fy[q] * inv_m + (gb1 + a * u1 + b * r1_)
        dy[iv + 2] = fz[q] * inv_m + (gb2 + a * u2 + b * r2_)

    # hub: forces on the attached particles are transmitted as force and moment (3-36), (3-40)
    fh0 = 0.0
    fh1 = 0.0
    fh2 = 0.0
    tq = np.zeros(3)  # body axes
    for k in range(attached_plane.size):
        q = attached_plane[k]
        f0, f1, f2 = fx[q], fy[q], fz[q]
        fh0 += f0
        fh1 += f1
        fh2 += f2
        fb0 = rot[0, 0] * f0 + rot[1, 0] * f1 + rot[2, 0] * f2
        fb1 = rot[0, 1] * f0 + rot[1, 1] * f1 + rot[2, 1] * f2
        fb2 = rot[0, 2] * f0 + rot[1, 2] * f1 + rot[2, 2] * f2
        a0, a1, a2 = model.attached_offset[k, 0], model.attached_offset[k, 1], model.attached_offset[k, 2]
        tq[0] += a1 * fb2 - a2 * fb1
        tq[1] += a2 * fb0 - a0 * fb2
        tq[2] += a0 * fb1 - a1 * fb0
    # MTQ torque m_b x B_b (3-38)
    bb0 = rot[0, 0] * b_eci[0] + rot[1, 0] * b_eci[1] + rot[2, 0] * b_eci[2]
    bb1 = rot[0, 1] * b_eci[0] + rot[1, 1] * b_eci[1] + rot[2, 1] * b_eci[2]
    bb2 = rot[0, 2] * b_eci[0] + rot[1, 2] * b_eci[1] + rot[2, 2] * b_eci[2]
    mb0, mb1, mb2 = mtq_dipole_body[0], mtq_dipole_body[1], mtq_dipole_body[2]
    tq[0] += mb1 * bb2 - mb2 * bb1
    tq[1] += mb2 * bb0 - mb0 * bb2
    tq[2] += mb0 * bb1 - mb1 * bb0
    # gravity-gradient torque on the hub, standard (restoring) sign: +3 mu / r^5 r x I r (3-39 erratum)
    if model.gravity_on:
        re0, re1, re2 = r_ref[0] + y[ob], r_ref[1] + y[ob + 1], r_ref[2] + y[ob + 2]
        rb0 = rot[0, 0] * re0 + rot[1, 0] * re1 + rot[2, 0] * re2
        rb1 = rot[0, 1] * re0 + rot[1, 1] * re1 + rot[2, 1] * re2
        rb2 = rot[0, 2] * re0 + rot[1, 2] * re1 + rot[2, 2] * re2
        r2 = rb0 * rb0 + rb1 * rb1 + rb2 * rb2
        kgg = 3.0 * model.mu / (r2 * r2 * math.sqrt(r2))
        ir0 = model.hub_inertia[0, 0] * rb0 + model.hub_inertia[0, 1] * rb1 + model.hub_inertia[0, 2] * rb2
        ir1 = model.hub_inertia[1, 0] * rb0 + model.hub_inertia[1, 1] * rb1 + model.hub_inertia[1, 2] * rb2
        ir2 = model.hub_inertia[2, 0] * rb0 + model.hub_inertia[2, 1] * rb1 + model.hub_inertia[2, 2] * rb2
        tq[0] += kgg * (rb1 * ir2 - rb2 * ir1)
        tq[1] += kgg * (rb2 * ir0 - rb0 * ir2)
        tq[2] += kgg * (rb0 * ir1 - rb1 * ir0)

    # hub translation (3-36)
    g0, g1, g2 = gb0, gb1, gb2
    inv_mh = 1.0 / model.hub_mass
    dy[ob] = y[ob + 3]
    dy[ob + 1] = y[ob + 4]
    dy[ob + 2] = y[ob + 5]
    dy[ob + 3] = fh0 * inv_mh + g0
    dy[ob + 4] = fh1 * inv_mh + g1
    dy[ob + 5] = fh2 * inv_mh + g2
    # hub attitude: q_dot = q (x) [omega, 0] / 2 (Hamilton, body rates) (3-43)
    qx, qy, qz, qw = y[ob + 6], y[ob + 7], y[ob + 8], y[ob + 9]
    w0, w1, w2 = y[ob + 10], y[ob + 11], y[ob + 12]
    dy[ob + 6] = 0.5 * (qw * w0 + qy * w2 - qz * w1)
    dy[ob + 7] = 0.5 * (qw * w1 - qx * w2 + qz * w0)
    dy[ob + 8] = 0.5 * (qw * w2 + qx * w1 - qy * w0)
    dy[ob + 9] = -0.5 * (qx * w0 + qy * w1 + qz * w2)
    # Euler's equation I w_dot + w x I w = T (3-37)
    iw0 = model.hub_inertia[0, 0] * w0 + model.hub_inertia[0, 1] * w1 + model.hub_inertia[0, 2] * w2
    iw1 = model.hub_inertia[1, 0] * w0 + model.hub_inertia[1, 1] * w1 + model.hub_inertia[1, 2] * w2
    iw2 = model.hub_inertia[2, 0] * w0 + model.hub_inertia[2, 1] * w1 + model.hub_inertia[2, 2] * w2
    n0 = tq[0] - (w1 * iw2 - w2 * iw1)
    n1 = tq[1] - (w2 * iw0 - w0 * iw2)
    n2 = tq[2] - (w0 * iw1 - w1 * iw0)
    for c in range(3):
        dy[ob + 10 + c] = (
            model.hub_inertia_inv[c, 0] * n0
            + model.hub_inertia_inv[c, 1] * n1
            + model.hub_inertia_inv[c, 2] * n2
        )


@njit(cache=CACHE, error_model="numpy")
def elastic_energy(pos: FloatArray, model: KernelModel) -> float:
    """Strain energy of membrane springs (incl. the buckling plateau), wire springs and joints."""
    energy = 0.0
    for e in range(model.element_nodes.shape[0]):
        i, j = model.element_nodes[e, 0], model.element_nodes[e, 1]
        dx0, dx1, dx2 = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], pos[j, 2] - pos[i, 2]
        stretch = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2) - model.element_rest_length[e]
        k, lcr = model.element_stiffness[e], model.element_buckling_length[e]
        if stretch > -lcr:
            energy += 0.5 * k * stretch * stretch
        else:
            energy += 0.5 * k * lcr * lcr + k * lcr * (-lcr - stretch)
    for e in range(model.wire_nodes.shape[0]):
        i, j = model.wire_nodes[e, 0], model.wire_nodes[e, 1]
        dx0, dx1, dx2 = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1], pos[j, 2] - pos[i, 2]
        stretch = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2) - model.wire_rest_length[e]
        energy += 0.5 * model.wire_stiffness[e] * stretch * stretch
    if model.bending_on:
        for e in range(model.joint_nodes.shape[0]):
            a, b, c = model.joint_nodes[e, 0], model.joint_nodes[e, 1], model.joint_nodes[e, 2]
            e10, e11, e12 = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1], pos[b, 2] - pos[a, 2]
            e20, e21, e22 = pos[c, 0] - pos[b, 0], pos[c, 1] - pos[b, 1], pos[c, 2] - pos[b, 2]
            x0 = e11 * e22 - e12 * e21
            x1 = e12 * e20 - e10 * e22
            x2 = e10 * e21 - e11 * e20
            phi = math.atan2(math.sqrt(x0 * x0 + x1 * x1 + x2 * x2), e10 * e20 + e11 * e21 + e12 * e22)
            energy += 0.5 * model.joint_stiffness[e] * (phi - model.joint_rest_angle[e]) ** 2
    return energy


@njit(cache=CACHE, error_model="numpy")
def centre_of_mass_velocity(y: FloatArray, model: KernelModel) -> FloatArray:
    """System CM velocity relative to the reference orbit point (eci): free particles + hub."""
    nf = model.free.size
    ob = 6 * nf
    total = model.hub_mass
    v = np.empty(3)
    for c in range(3):
        v[c] = model.hub_mass * y[ob + 3 + c]
    for k in range(nf):
        mk = model.free_mass[k]
        total += mk
        for c in range(3):
            v[c] += mk * y[3 * nf + 3 * k + c]
    for c in range(3):
        v[c] /= total
    return v


@njit(cache=CACHE, error_model="numpy")
def _energy_and_momentum_of(
    y: FloatArray, model: KernelModel, pos: FloatArray, rot: FloatArray, x_cm: FloatArray, v_cm: FloatArray
) -> tuple[float, float, FloatArray]:
    """`energy_and_momentum` for particles already filled (`fill_particles`) and the CM already known."""
    nf = model.free.size
    ob = 6 * nf
    kinetic = 0.0
    h = np.zeros(3)
    for k in range(nf + 1):
        if k < nf:
            mk = model.free_mass[k]
            ix, iv = 3 * k, 3 * nf + 3 * k
        else:
            mk = model.hub_mass
            ix, iv = ob, ob + 3
        r0, r1, r2 = y[ix] - x_cm[0], y[ix + 1] - x_cm[1], y[ix + 2] - x_cm[2]
        u0, u1, u2 = y[iv] - v_cm[0], y[iv + 1] - v_cm[1], y[iv + 2] - v_cm[2]
        kinetic += 0.5 * mk * (u0 * u0 + u1 * u1 + u2 * u2)
        h[0] += mk * (r1 * u2 - r2 * u1)
        h[1] += mk * (r2 * u0 - r0 * u2)
        h[2] += mk * (r0 * u1 - r1 * u0)
    w0, w1, w2 = y[ob + 10], y[ob + 11], y[ob + 12]
    hi = model.hub_inertia
    iw0 = hi[0, 0] * w0 + hi[0, 1] * w1 + hi[0, 2] * w2
    iw1 = hi[1, 0] * w0 + hi[1, 1] * w1 + hi[1, 2] * w2
    iw2 = hi[2, 0] * w0 + hi[2, 1] * w1 + hi[2, 2] * w2
    kinetic += 0.5 * (w0 * iw0 + w1 * iw1 + w2 * iw2)
    for c in range(3):
        h[c] += rot[c, 0] * iw0 + rot[c, 1] * iw1 + rot[c, 2] * iw2
    return kinetic, elastic_energy(pos, model), h


@njit(cache=CACHE, error_model="numpy")
def energy_and_momentum(y: FloatArray, model: KernelModel) -> tuple[float, float, FloatArray]:
    """(kinetic energy in the CM frame, elastic energy, angular momentum about the CM in eci)."""
    pos = np.zeros((model.n_particles, 3))
    vel = np.zeros((model.n_particles, 3))
    rot = fill_particles(y, model, pos, vel)
    x_cm = centre_of_mass_offset(y, model)
    return _energy_and_momentum_of(y, model, pos, rot, x_cm, centre_of_mass_velocity(y, model))


@njit(cache=CACHE, error_model="numpy")
def snapshot(
    y: FloatArray, t: float, model: KernelModel, membrane_body: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, float]:
    """What `MembranePlant.truth()` reports, in one compiled call: (unit q, r_cm eci, v_cm eci, B eci,
    spin axis eci, energy); `membrane_body` (n_p, 3) receives every particle's position from the CM,
    body axes. The particles and the CM are computed once, for the truth and the energy alike."""
    n_p = model.n_particles
    pos = np.zeros((n_p, 3))
    vel = np.zeros((n_p, 3))
    rot = fill_particles(y, model, pos, vel)
    ob = 6 * model.free.size
    x_cm = centre_of_mass_offset(y, model)
    v_rel = centre_of_mass_velocity(y, model)
    kinetic, elastic, _h = _energy_and_momentum_of(y, model, pos, rot, x_cm, v_rel)
    r_ref, v_ref = reference_orbit(t, model)
    r_cm = np.empty(3)
    v_cm = np.empty(3)
    for c in range(3):
        v_cm[c] = v_ref[c] + v_rel[c]
        r_cm[c] = r_ref[c] + x_cm[c]
    for p in range(n_p):
        d0, d1, d2 = pos[p, 0] - x_cm[0], pos[p, 1] - x_cm[1], pos[p, 2] - x_cm[2]
        for c in range(3):
            membrane_body[p, c] = d0 * rot[0, c] + d1 * rot[1, c] + d2 * rot[2, c]
    qn = math.sqrt(y[ob + 6] ** 2 + y[ob + 7] ** 2 + y[ob + 8] ** 2 + y[ob + 9] ** 2)
    q = np.empty(4)
    for c in range(4):
        q[c] = y[ob + 6 + c] / qn
    spin_axis = np.empty(3)
    for c in range(3):
        spin_axis[c] = rot[c, 2]
    return q, r_cm, v_cm, geomagnetic_field(t, r_cm, model), spin_axis, kinetic + elastic
