"""Dispersion draws: reproducible per (seed, key), independent across keys, and distributed as stated
(Kolmogorov-Smirnov / chi-square on 4000 draws, at significance 1e-3 so a correct sampler fails once
in a thousand test runs; the draws are seeded, so a given tree passes or fails deterministically)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import stats

from sil.dispersions import DispersionError, as_sets, draw, parse_dispersions
from sil.scenario import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parents[2]
MERGED: dict[str, Any] = {
    "initial": {"tilt_deg": 10.0, "transverse_rate_radps": [0.0, 0.0], "base_attitude": "lvlh"},
    "orbit": {"phase_deg": 0.0},
    "knowledge": {"hub_inertia_fraction": [0.0, 0.0, 0.0]},
    "sensors": {"gyro": {"seed_offset": 3}},
    "seed": 1,
}
N = 4000


def _samples(spec: dict[str, Any], key: str) -> np.ndarray:
    ds = parse_dispersions({key: spec}, MERGED)
    return np.array([draw(ds, MERGED, s)[key.split("[")[0]] for s in range(N)], dtype=float)


def test_normal_around_the_nominal() -> None:
    x = _samples({"dist": "normal", "sigma": 2.0}, "initial.tilt_deg")
    assert stats.kstest(x, "norm", args=(10.0, 2.0)).pvalue > 1e-3


def test_truncated_normal_stays_in_its_bounds() -> None:
    x = _samples({"dist": "truncnormal", "sigma": 3.0, "low": 8.0, "high": 20.0}, "initial.tilt_deg")
    assert x.min() >= 8.0 and x.max() <= 20.0
    a, b = (8.0 - 10.0) / 3.0, (20.0 - 10.0) / 3.0
    assert stats.kstest(x, "truncnorm", args=(a, b, 10.0, 3.0)).pvalue > 1e-3


def test_uniform() -> None:
    x = _samples({"dist": "uniform", "low": 0.0, "high": 360.0}, "orbit.phase_deg")
    assert stats.kstest(x, "uniform", args=(0.0, 360.0)).pvalue > 1e-3


def test_choice_frequencies() -> None:
    x = _samples({"dist": "choice", "values": [1, 2, 5], "weights": [1, 1, 2]}, "sensors.gyro.seed_offset")
    counts = [int(np.sum(x == v)) for v in (1, 2, 5)]
    assert stats.chisquare(counts, [N / 4, N / 4, N / 2]).pvalue > 1e-3


def test_list_key_draws_each_element_and_an_index_draws_one() -> None:
    both = _samples({"dist": "normal", "sigma": 1e-3}, "initial.transverse_rate_radps")
    ds = parse_dispersions({"initial.transverse_rate_radps": {"dist": "normal", "sigma": 1e-3}}, MERGED)
    pairs = np.array([draw(ds, MERGED, s)["initial.transverse_rate_radps"] for s in range(N)])
    assert abs(np.corrcoef(pairs.T)[0, 1]) < 0.06 and len(both) == N
    ds = parse_dispersions(
        {"knowledge.hub_inertia_fraction[2]": {"dist": "uniform", "low": -0.1, "high": 0.1}}, MERGED
    )
    v = draw(ds, MERGED, 7)["knowledge.hub_inertia_fraction"]
    assert v[:2] == [0.0, 0.0] and -0.1 <= v[2] <= 0.1


def test_same_seed_same_draws_and_keys_independent() -> None:
    one = {"initial.tilt_deg": {"dist": "normal", "sigma": 1.0}}
    two = one | {"orbit.phase_deg": {"dist": "uniform", "low": 0.0, "high": 360.0}}
    a = draw(parse_dispersions(one, MERGED), MERGED, 42)
    b = draw(parse_dispersions(two, MERGED), MERGED, 42)
    assert a == draw(parse_dispersions(one, MERGED), MERGED, 42)
    assert a["initial.tilt_deg"] == b["initial.tilt_deg"]  # adding a key leaves the others' draws
    assert draw(parse_dispersions(one, MERGED), MERGED, 43) != a
    assert as_sets(b)[0] == f"initial.tilt_deg={b['initial.tilt_deg']!r}"


@pytest.mark.parametrize(
    ("key", "spec", "message"),
    [
        ("initial.tilt_dg", {"dist": "normal", "sigma": 1.0}, "no scenario key 'initial.tilt_dg'"),
        ("initial.tilt_deg", {"dist": "gauss", "sigma": 1.0}, "unknown distribution 'gauss'"),
        ("initial.tilt_deg", {"dist": "normal"}, "normal needs sigma"),
        ("initial.tilt_deg", {"dist": "normal", "sigma": -1.0}, "sigma': must be >= 0"),
        ("initial.tilt_deg", {"dist": "normal", "sigma": 1.0, "width": 2}, "unknown parameter width"),
        ("initial.tilt_deg", {"dist": "uniform", "low": 2.0, "high": 1.0}, "low must be < high"),
        ("initial.tilt_deg", {"dist": "normal", "sigma": float("nan")}, "expected a finite number"),
        ("initial.base_attitude", {"dist": "normal", "sigma": 1.0}, "is not numeric"),
        ("sensors.gyro.seed_offset", {"dist": "normal", "sigma": 1.0}, "holds integers; use dist: choice"),
        ("initial.tilt_deg[0]", {"dist": "normal", "sigma": 1.0}, "is not a list"),
        ("knowledge.hub_inertia_fraction[3]", {"dist": "normal", "sigma": 1.0}, "index 3 out of range"),
        ("seed", {"dist": "choice", "values": [1, 2]}, "seed cannot be dispersed"),
        ("initial.tilt_deg", {"dist": "choice", "values": []}, "non-empty list"),
    ],
)
def test_bad_entries_are_named(key: str, spec: dict[str, Any], message: str) -> None:
    with pytest.raises(DispersionError) as e:
        parse_dispersions({key: spec}, MERGED)
    assert f"'dispersions.{key}" in str(e.value) and message in str(e.value)


def test_a_scenario_with_a_bad_dispersion_is_refused(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text("dispersions:\n  initial.tilt: {dist: normal, sigma: 1.0}\n")
    with pytest.raises(ScenarioError, match="dispersions.initial.tilt': no scenario key"):
        load_scenario(f)
    f.write_text("criteria:\n  checks: ['pointing_eror_final_deg <= 0.1']\n")
    with pytest.raises(ScenarioError, match="unknown metric 'pointing_eror_final_deg'"):
        load_scenario(f)
    f.write_text("dispersions:\n  plant.membrane.youngs_modulus_pa: {dist: normal, sigma: 1.0e8}\n")
    assert load_scenario(f).data["dispersions"]  # a plant key
