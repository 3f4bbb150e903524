"""Validation rows against the thesis (sil/validation.py): quick subset here, full set slow."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sil import validation


def test_linear_modes_v1_v2_and_feed_forward_v5() -> None:
    rows = {(r.id, r.quantity): r for r in validation.run_validation(["V1", "V2", "V5"])}
    by_id = {r.id: r for r in rows.values()}
    assert by_id["V1"].passed and by_id["V2"].passed
    ff = [r for r in rows.values() if r.id == "V5"]
    assert ff[0].passed  # m_bz = 488
    assert ff[1].ours == pytest.approx(2.19, abs=0.01)  # layout A: not the thesis's 2.42 (A_w)


def test_main_writes_json_rows(tmp_path: Path) -> None:
    out = tmp_path / "v.json"
    assert validation.main(["--cases", "V9,V10", "--seconds", "30", "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [r["id"] for r in rows] == ["V9", "V10"]
    for r in rows:
        assert set(r) == {"id", "quantity", "thesis", "ours", "tolerance", "pass", "note"}
    assert rows[0]["pass"] is True  # 10 deg tilt seen at spin rate


def test_euler_312_of_a_pure_tilt() -> None:
    import numpy as np

    from membrane_sil import quaternion as quat

    r = quat.to_matrix(quat.from_axis_angle([1.0, 0.0, 0.0], np.radians(10.0)))
    np.testing.assert_allclose(validation.euler_312_deg(r), [10.0, 0.0, 0.0], atol=1e-12)


@pytest.mark.slow
def test_quick_validation_set_runs_and_quiet_rows_pass() -> None:
    rows = validation.run_validation(quick=True)
    by_id = {r.id: r for r in rows}
    assert {"V1", "V2", "V9", "V26", "V23", "V24"} <= set(by_id)
    assert by_id["V9"].passed
    assert by_id["V26"].passed  # Earth pointing at i = 0 within the thesis's 0.371 deg band
