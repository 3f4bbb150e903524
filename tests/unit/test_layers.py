"""The house plan, read from the import graph (docs/architecture.md, "Layers").

    sil (tools: cli, runner, recorder, replay, report, campaign, benches, validation)
      ↓ may import everything below
    sim_node   sensors_node   acs_node   ground_node     (the four nodes; never each other)
      ↓ may import only the conventions
    membrane_sil (conventions: quaternions, topics, commands, parameters, rosnode, ...)
      ↓ imports no project package

Every `import` statement in every module is read with `ast` (function-level imports included),
so a lazy import that runs upward fails here too.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CONVENTIONS = "membrane_sil"
NODES = ("sim_node", "sensors_node", "acs_node", "ground_node")
TOOLS = "sil"
PROJECT = (CONVENTIONS, *NODES, TOOLS)


def allowed(package: str) -> set[str]:
    if package == CONVENTIONS:
        return {CONVENTIONS}
    if package in NODES:
        return {CONVENTIONS, package}
    return set(PROJECT)


def project_imports(path: Path) -> list[tuple[int, str]]:
    """(line, top-level project package) of every import in a module."""
    tree = ast.parse(path.read_text(), filename=str(path))
    found: list[tuple[int, str]] = []
    for node in ast.walk(tree):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        for name in names:
            top = name.split(".")[0]
            if top in PROJECT:
                found.append((node.lineno, top))
    return found


def modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


@pytest.mark.parametrize("package", PROJECT)
def test_no_import_runs_upward(package: str) -> None:
    ok = allowed(package)
    bad = [
        f"{p.relative_to(ROOT)}:{line} imports {top}"
        for p in modules(package)
        for line, top in project_imports(p)
        if top not in ok
    ]
    assert not bad, f"{package} may import only {sorted(ok)}:\n" + "\n".join(bad)


def test_every_package_is_placed() -> None:
    """A new top-level Python package must be given a layer here (and in docs/architecture.md)."""
    packages = {p.parent.name for p in ROOT.glob("*/__init__.py")} - {"tests"}
    assert packages == set(PROJECT)


def test_the_checker_sees_an_upward_import(tmp_path: Path) -> None:
    f = tmp_path / "m.py"
    f.write_text("def f():\n    from sil.runner import run_scenario\n    import acs_node.node\n")
    assert project_imports(f) == [(2, "sil"), (3, "acs_node")]
