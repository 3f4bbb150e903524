"""Criteria parsing, per-run checks and the Clopper-Pearson interval (against its closed forms)."""

from __future__ import annotations

import math

import pytest

from sil.criteria import CriteriaError, clopper_pearson, parse_criteria, percentile_table, verdict

SPEC = {
    "checks": ["pointing_error_final_deg <= 0.1", "lockstep_misses == 0", "exit_status == completed"],
    "success_probability": 0.9,
    "confidence": 0.95,
}


def test_checks_hold_and_a_missing_metric_fails() -> None:
    c = parse_criteria(SPEC)
    ok = {"pointing_error_final_deg": 0.05, "lockstep_misses": 0, "exit_status": "completed"}
    assert c.failed_checks(ok) == []
    assert c.failed_checks(ok | {"pointing_error_final_deg": 0.2}) == ["pointing_error_final_deg <= 0.1"]
    assert c.failed_checks(ok | {"pointing_error_final_deg": None}) == ["pointing_error_final_deg <= 0.1"]
    assert c.failed_checks(ok | {"exit_status": "node_failed"}) == ["exit_status == completed"]
    assert c.failed_checks(ok | {"pointing_error_final_deg": float("nan")}) == [
        "pointing_error_final_deg <= 0.1"
    ]


def test_clopper_pearson_closed_forms() -> None:
    alpha = 0.05
    for n in (1, 10, 100):
        lo, hi = clopper_pearson(n, n, 0.95)  # all succeed: lower = (alpha/2)^(1/n)
        assert hi == 1.0 and math.isclose(lo, (alpha / 2) ** (1 / n), rel_tol=1e-9)
        lo, hi = clopper_pearson(0, n, 0.95)  # none: upper = 1 - (alpha/2)^(1/n)
        assert lo == 0.0 and math.isclose(hi, 1 - (alpha / 2) ** (1 / n), rel_tol=1e-9)
    lo, hi = clopper_pearson(95, 100, 0.95)  # tabulated: [0.8872, 0.9836]
    assert abs(lo - 0.8872) < 5e-4 and abs(hi - 0.9836) < 5e-4


def test_verdict_passes_on_the_lower_bound() -> None:
    c = parse_criteria(SPEC)
    ok = {"pointing_error_final_deg": 0.05, "lockstep_misses": 0, "exit_status": "completed"}
    bad = ok | {"lockstep_misses": 3}
    assert verdict(c, [ok] * 36).passed  # 0.025^(1/36) = 0.903
    assert not verdict(c, [ok] * 34).passed  # 0.897
    v = verdict(c, [ok] * 40 + [bad])
    assert v.successes == 40 and not v.passed and v.interval[1] > 0.97


def test_percentiles() -> None:
    rows = [{"pointing_error_final_deg": float(x), "convergence_time_s": None} for x in range(101)]
    t = percentile_table(rows)
    assert t["pointing_error_final_deg"]["p50"] == 50.0 and t["pointing_error_final_deg"]["p95"] == 95.0
    assert "convergence_time_s" not in t


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ({"checks": ["pointing <= 1"]}, "unknown metric 'pointing'"),
        ({"checks": ["pointing_error_final_deg ~ 1"]}, "expected 'metric <op> value'"),
        ({"checks": ["pointing_error_final_deg <= abc"]}, "'abc' is not a number"),
        ({"checks": ["exit_status <= completed"]}, "compare it with == or !="),
        ({"checks": [], "success_probability": 1.5}, "criteria.success_probability"),
    ],
)
def test_bad_criteria_are_named(spec: dict, message: str) -> None:
    with pytest.raises(CriteriaError, match="criteria") as e:
        parse_criteria({"success_probability": 0.9, "confidence": 0.95} | spec)
    assert message in str(e.value)
