"""acs_control tests: the long closed-loop runs (marker `slow`) run only with MEMBRANE_SIL_SLOW=1."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from acs_node.control.membrane_model import MembraneModel

_HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if os.environ.get("MEMBRANE_SIL_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow closed-loop run: set MEMBRANE_SIL_SLOW=1")
    for item in items:
        if "slow" in item.keywords and _HERE in Path(str(item.path)).resolve().parents:
            item.add_marker(skip)


@pytest.fixture(scope="module")
def model() -> MembraneModel:
    """The flight software's linear membrane model from the plant parameter file."""
    return MembraneModel.from_yaml()
