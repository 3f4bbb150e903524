"""An --out folder that cannot be made is refused before anything starts (exit 2, named), not a
traceback: `sil run`, `sil faults`, `sil campaign` (sil/out_folder.py)."""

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


@pytest.mark.parametrize("command", ["faults", "campaign"])
def test_sil_faults_and_campaign_refuse_it_too(
    tmp_path: Path, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    out = blocker / "out"
    args = [command, *([] if command == "faults" else [SCENARIO, "--runs", "1"]), "--out", str(out)]
    assert main(args) == 2
    assert f"sil {command}: --out {out}: cannot create the folder: Not a directory" in capsys.readouterr().err
