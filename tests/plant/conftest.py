"""Plant-test configuration: the long plant runs (marker `slow`) run only with MEMBRANE_SIL_SLOW=1.

The skip is restricted to items under tests/plant, so other suites' `slow` tests are unaffected.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

_HERE = Path(__file__).resolve().parent


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: long-running physics check")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if os.environ.get("MEMBRANE_SIL_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow plant run: set MEMBRANE_SIL_SLOW=1")
    for item in items:
        if "slow" in item.keywords and _HERE in Path(str(item.path)).resolve().parents:
            item.add_marker(skip)
