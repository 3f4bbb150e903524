"""The fast formulations against the thesis reference (RK4 at 5e-4 s).

`leapfrog` (the default: the thesis model, kick-drift-kick at the thesis step 5e-4 s) is compared on every
validation case: the gravity-only tilted spin point by point; the Earth-pointing feed-forward
(EM-driven membrane deflection of ~0.3 m), the chaotic Case 3 and the hub-driven Case 2 on
maxima, envelopes and spectra. `scaled_inplane` (in-plane stiffness / 25) keeps its constant
checks and the test that pins its known Case 2 over-prediction. Tolerances: docs/plant.md §10.
The long versions are `slow` (MEMBRANE_SIL_SLOW=1).
"""

from __future__ import annotations

import numpy as np
import pytest

from sil.validation import dominant_frequencies_hz, feed_forward, simulate
from sim_node.plant.membrane_plant import MembranePlant

FAST = "leapfrog"


def _pair(
    duration_s: float, fast: str = FAST, **kw: object
) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    return simulate("reference", duration_s, **kw), simulate(fast, duration_s, **kw)  # type: ignore[arg-type]


def test_leapfrog_is_the_thesis_model_at_the_thesis_step() -> None:
    ref = MembranePlant.from_yaml(overrides={"integrator.formulation": "reference"})
    fast = MembranePlant.from_yaml()
    assert fast.formulation == FAST  # the default
    assert fast.time_step_s == pytest.approx(5e-4) == ref.time_step_s
    for name in (
        "element_stiffness_n_m",
        "element_damping_n_s_m",
        "element_buckling_length_m",
        "wire_stiffness_n_m",
    ):
        np.testing.assert_array_equal(getattr(fast.geometry, name), getattr(ref.geometry, name))
    np.testing.assert_array_equal(fast.equilibrium.positions_body, ref.equilibrium.positions_body)


def test_leapfrog_gravity_only_tilt_point_by_point_short() -> None:
    """Measured over 20 s: 4e-9 deg in alpha_1,2, 2e-8 deg in dalpha_3, 1e-12 m at the corner."""
    ref, fast = _pair(20.0)
    assert np.max(np.abs(fast["alpha"][:, :2] - ref["alpha"][:, :2])) < 1e-6  # deg
    assert np.max(np.abs(fast["dalpha3"] - ref["dalpha3"])) < 1e-6
    scale = np.max(np.abs(ref["corner"]))
    assert np.max(np.abs(fast["corner"] - ref["corner"])) < 1e-3 * scale


def test_scaled_inplane_selects_scaled_constants_and_step() -> None:
    ref = MembranePlant.from_yaml(overrides={"integrator.formulation": "reference"})
    fast = MembranePlant.from_yaml(overrides={"integrator.formulation": "scaled_inplane"})
    s = fast.params.integrator.scaled_inplane_stiffness_divisor
    assert ref.time_step_s == pytest.approx(5e-4)
    assert fast.time_step_s == pytest.approx(fast.params.integrator.scaled_inplane_time_step_s)
    g0, g1 = ref.geometry, fast.geometry
    np.testing.assert_allclose(g1.element_stiffness_n_m * s, g0.element_stiffness_n_m)
    np.testing.assert_allclose(g1.wire_stiffness_n_m * s, g0.wire_stiffness_n_m)
    # the buckling LOAD k l_cr is kept; dampers follow (3-12) with the scaled k (same zeta)
    np.testing.assert_allclose(
        g1.element_stiffness_n_m * g1.element_buckling_length_m,
        g0.element_stiffness_n_m * g0.element_buckling_length_m,
    )
    np.testing.assert_allclose(g1.element_damping_n_s_m * np.sqrt(s), g0.element_damping_n_s_m)
    np.testing.assert_array_equal(g1.particle_mass_kg, g0.particle_mass_kg)
    np.testing.assert_array_equal(g1.joint_stiffness_n_m_rad, g0.joint_stiffness_n_m_rad)
    # equilibrium: same slack set, shape within 1e-4 m, same spin state
    e0, e1 = ref.equilibrium.positions_body, fast.equilibrium.positions_body
    assert np.max(np.abs(e1 - e0)) < 1e-4
    np.testing.assert_array_equal(
        ref.truth().hub_angular_velocity_body, fast.truth().hub_angular_velocity_body
    )


def _statistics(h: dict[str, np.ndarray]) -> dict[str, float]:
    c = h["corner"]
    return {
        "corner_max": float(np.max(np.abs(c))),
        "corner_rms": float(np.sqrt(np.mean(c**2))),
        "tilt_max": float(np.max(h["tilt"])),
        "tilt_mean": float(np.mean(h["tilt"])),
        "f_peak": dominant_frequencies_hz(h["t"], c, 1)[0],
    }


def _earth_pointing_kw() -> dict[str, object]:
    ff = feed_forward(0.0)
    return dict(
        inclination_deg=0.0,
        tilt_deg=0.0,
        base_attitude="lvlh",
        mtq=(0.0, 0.0, ff["m_bz"]),
        current_a=ff["current"],
    )


def test_earth_pointing_statistics_300s() -> None:
    """V26-V28 case (2.2 A feed-forward, ~0.3 m of corner motion). It is chaotic: 1e-12 m in one
    coordinate grows to 1.2 mm at 40 s, so it is compared on statistics (docs/plant.md sec. 10).
    Measured (leapfrog, 3 runs at 5.56e-4 s; at 5e-4 s 0.282 m, 0.128 m, 0.363 deg, 0.202 deg):
    corner max 0.285-0.294 vs 0.282-0.289 m, RMS 0.128-0.131 vs
    0.127-0.129 m, tilt max 0.359-0.363 vs 0.362-0.365 deg, tilt mean 0.2026-0.2036 vs 0.199-0.202 deg
    (reference ensemble of 7: 1e-9/1e-6 m perturbations, two time steps), whose spans are 2.4 %,
    1.8 %, 0.8 %, 1.2 %. Bounds: about twice those spans."""
    r, f = (_statistics(h) for h in _pair(300.0, **_earth_pointing_kw()))
    assert abs(f["corner_max"] / r["corner_max"] - 1.0) < 0.06
    assert abs(f["corner_rms"] / r["corner_rms"] - 1.0) < 0.04
    assert abs(f["tilt_max"] / r["tilt_max"] - 1.0) < 0.02
    assert abs(f["tilt_mean"] / r["tilt_mean"] - 1.0) < 0.03
    assert f["f_peak"] == r["f_peak"]


@pytest.mark.acceptance  # 90-150 s of a worker: with the long runs in `make acceptance`
def test_case3_statistics_300s() -> None:
    """Table 4-5 Case 3 (I = 1 A), chaotic. Measured (leapfrog, 3 runs at 5.56e-4 s; 0.337 m at
    5e-4 s): corner max 0.332-0.347 m, RMS 0.1598-0.1608 m, tilt max 10.0112 deg, mean
    9.3935-9.3956 deg; the reference ensemble's corner max spans 0.319-0.371 m (+-8 %), RMS
    0.1565-0.1619 m, tilt mean 9.394-9.397 deg."""
    r, f = (_statistics(h) for h in _pair(300.0, current_a=1.0))
    assert abs(f["corner_max"] / r["corner_max"] - 1.0) < 0.12
    assert abs(f["corner_rms"] / r["corner_rms"] - 1.0) < 0.04
    assert abs(f["tilt_max"] - r["tilt_max"]) < 0.02  # deg, of a 10 deg tilt
    assert abs(f["tilt_mean"] - r["tilt_mean"]) < 0.02
    assert f["f_peak"] == r["f_peak"]


@pytest.mark.acceptance  # 200-260 s of one worker: with the long runs in `make acceptance`
def test_case2_hub_driven_corner_600s() -> None:
    """Table 4-5 Case 2 (m_bx = 200 A m^2, no current): the MTQ drives the membrane through the hub,
    and the corner response depends on the in-plane stretching that out-of-plane deflection
    needs: the case scaled_inplane gets 55 % wrong. Its corner MAXIMUM is sensitive: 1e-9 m in one
    coordinate moves the reference's from 0.0378 to 0.0309-0.0320 m (5 runs incl. RK4 at 4e-4 s:
    0.0309-0.0378); leapfrog 0.0304-0.0337 (4 runs; 0.0303-0.0312 at 5.56e-4 s); thesis V20 0.0315.
    The RMS is not: reference 0.01816-0.01835 m, leapfrog 0.01814-0.01836 m. So: RMS within 3 %,
    maximum within the spread."""
    ref, fast = _pair(600.0, mtq=(200.0, 0.0, 0.0))
    cr, cf = np.max(np.abs(ref["corner"])), np.max(np.abs(fast["corner"]))
    assert abs(cf / cr - 1.0) < 0.25
    rms_r, rms_f = np.sqrt(np.mean(ref["corner"] ** 2)), np.sqrt(np.mean(fast["corner"] ** 2))
    assert abs(rms_f / rms_r - 1.0) < 0.03
    assert abs(np.max(fast["tilt"]) - np.max(ref["tilt"])) < 0.01  # deg, of a 10 deg tilt
    assert dominant_frequencies_hz(fast["t"], fast["corner"], 1) == dominant_frequencies_hz(
        ref["t"], ref["corner"], 1
    )


@pytest.mark.slow
def test_gravity_only_tilt_point_by_point_300s() -> None:
    ref, fast = _pair(300.0)
    assert np.max(np.abs(fast["alpha"][:, :2] - ref["alpha"][:, :2])) < 1e-5
    assert np.max(np.abs(fast["dalpha3"] - ref["dalpha3"])) < 1e-5
    assert np.max(np.abs(fast["corner"] - ref["corner"])) < 1e-3 * np.max(np.abs(ref["corner"]))


@pytest.mark.slow
def test_earth_pointing_maxima_600s() -> None:
    ref, fast = _pair(600.0, **_earth_pointing_kw())
    tr, tf = np.max(ref["tilt"]), np.max(fast["tilt"])
    assert abs(tf - tr) < 0.05 * tr  # maxima (V26), not point by point: see the short test
    cr, cf = np.max(np.abs(ref["corner"])), np.max(np.abs(fast["corner"]))
    assert abs(cf - cr) < 0.10 * cr


@pytest.mark.slow
def test_case3_envelopes_spectra_maxima_600s() -> None:
    """Chaotic case: the two runs diverge at the cm level (RK4 2.5e-4 vs 5e-4 do too), so compare
    the corner maximum, the 100 s-window envelope, the tilt history and the spectral peak."""
    ref, fast = _pair(600.0, current_a=1.0)
    cr, cf = np.max(np.abs(ref["corner"])), np.max(np.abs(fast["corner"]))
    assert abs(cf - cr) < 0.15 * cr
    win = 200  # 100 s at 0.5 s sampling
    env_r = np.abs(ref["corner"][1:]).reshape(-1, win).max(axis=1)
    env_f = np.abs(fast["corner"][1:]).reshape(-1, win).max(axis=1)
    assert np.max(np.abs(env_f - env_r)) < 0.2 * cr
    assert np.max(np.abs(fast["tilt"] - ref["tilt"])) < 0.5  # deg, of a ~10 deg tilt
    fr = dominant_frequencies_hz(ref["t"], ref["corner"], 1)[0]
    ff_ = dominant_frequencies_hz(fast["t"], fast["corner"], 1)[0]
    assert abs(fr - ff_) <= 2.0 / 600.0  # within two frequency bins


@pytest.mark.slow
def test_scaled_inplane_case2_corner_is_over_predicted_within_the_stated_bound() -> None:
    """Table 4-5 Case 2 (m_bx = 200 A m^2, no current): the MTQ drives the membrane through the hub.
    Known weak case of scaled_inplane (docs/plant.md sec. 11): measured over 600 s, corner max 0.0325 m
    (reference) vs 0.0505 m (s = 25); the tilt agrees. The test pins that the over-prediction stays
    one-sided and below a factor 1.8 (a regression beyond it, or a sign change, fails)."""
    ref, fast = _pair(600.0, "scaled_inplane", mtq=(200.0, 0.0, 0.0))
    ratio = np.max(np.abs(fast["corner"])) / np.max(np.abs(ref["corner"]))
    assert 1.0 < ratio < 1.8
    assert abs(np.max(fast["tilt"]) - np.max(ref["tilt"])) < 0.1  # deg, of a 10 deg tilt
