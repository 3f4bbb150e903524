"""`sil bench plant` prints and writes the figures of every formulation, measured in one run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sil.bench_plant import DEFAULT, FORMULATIONS, main


def test_bench_plant_writes_every_formulation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "plant.json"
    assert main(["--seconds", "0.05", "--repeats", "1", "--json", str(out)]) == 0
    printed = capsys.readouterr().out
    figures = json.loads(out.read_text())
    assert DEFAULT == "leapfrog" and set(FORMULATIONS) <= set(figures)
    for f in FORMULATIONS:
        x = figures[f]
        assert f in printed
        assert x["us_per_step"] > 0 and x["us_per_rhs"] > 0
        assert x["real_time_factor"] == pytest.approx(x["time_step_s"] / (x["us_per_step"] * 1e-6))
        assert x["us_per_particle_step"] == pytest.approx(x["us_per_step"] / 221)
    ratio = figures[DEFAULT]["real_time_factor"] / figures["reference"]["real_time_factor"]
    assert figures["speedup"] == pytest.approx(ratio)
    assert "speed-up leapfrog (default) / reference" in printed
