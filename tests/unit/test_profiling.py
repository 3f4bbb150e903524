"""membrane_sil/profiling.py: a node's main() under cProfile when asked, on the wall or the CPU clock."""

from __future__ import annotations

import pstats
import time
from pathlib import Path

import pytest

from membrane_sil import profiling


def _busy_main() -> int:
    deadline = time.process_time() + 0.05
    while time.process_time() < deadline:
        pass
    time.sleep(0.2)  # idle: counted by the wall clock only
    return 7


def test_without_the_variable_main_runs_untouched(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(profiling.PROFILE_DIR_ENV, raising=False)
    monkeypatch.chdir(tmp_path)
    assert profiling.run_main("probe", _busy_main) == 7
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("clock", ["wall", "cpu"])
def test_the_profile_is_written_on_the_chosen_clock(
    clock: str, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv(profiling.PROFILE_DIR_ENV, str(tmp_path / "prof"))
    monkeypatch.setenv(profiling.PROFILE_CLOCK_ENV, clock)
    assert profiling.run_main("probe", _busy_main) == 7
    total = pstats.Stats(str(tmp_path / "prof" / "probe.prof")).total_tt
    if clock == "wall":
        assert total >= 0.2  # the sleep is in it
    else:
        assert 0.04 <= total < 0.15  # the busy loop, not the sleep


def test_an_unknown_clock_is_refused_by_name(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(profiling.PROFILE_DIR_ENV, str(tmp_path / "prof"))
    monkeypatch.setenv(profiling.PROFILE_CLOCK_ENV, "gpu")
    with pytest.raises(SystemExit, match="MEMBRANE_SIL_PROFILE_CLOCK='gpu': give 'wall' or 'cpu'"):
        profiling.run_main("probe", _busy_main)
