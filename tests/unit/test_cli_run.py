"""`sil run` input that is not a scenario key: an --out folder that cannot be made is refused before
anything starts (exit 2, named), not a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from sil.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = str(ROOT / "scenarios" / "maneuver_10deg.yaml")


def test_an_out_folder_that_cannot_be_made_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    out = blocker / "run"  # below a regular file: no folder can be made there
    assert main(["run", SCENARIO, "--out", str(out), "--quiet"]) == 2
    assert f"sil run: --out {out}: cannot create the folder: Not a directory" in capsys.readouterr().err
    assert blocker.read_text() == ""
