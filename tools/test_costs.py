"""Write a "which test costs what" table of docs/benchmarks.md (section 6) from a pytest JUnit report.

    .venv/bin/python -m pytest -q -n 2 --dist loadfile -m "not acceptance" --junitxml=build/junit.xml
    .venv/bin/python tools/test_costs.py build/junit.xml --write     # or without --write: print it
    make acceptance PYTEST_ARGS=--junitxml=build/acceptance.xml
    .venv/bin/python tools/test_costs.py build/acceptance.xml --write --block "acceptance costs" --top 20

A table (between the BEGIN/END markers of `--block` in docs/benchmarks.md) lists every test file with
its total time and its costliest tests; the sums are worker time (two workers run in parallel).
"""

from __future__ import annotations

import argparse
import sys
import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "benchmarks.md"
BLOCK = "test costs"


def test_times(junit: Path) -> list[tuple[str, str, float, str]]:
    """(file, test name, seconds, outcome) of every test case in the report."""
    out = []
    for case in ET.parse(junit).getroot().iter("testcase"):
        classname = case.get("classname", "")
        parts = classname.split(".")  # tests.unit.test_x or tests.unit.test_x.TestClass
        path = next(
            (
                f"{'/'.join(parts[:i])}.py"
                for i in range(len(parts), 0, -1)
                if (ROOT / "/".join(parts[:i])).with_suffix(".py").is_file()
            ),
            classname,
        )
        if case.find("skipped") is not None:
            outcome = "skipped"
        elif case.find("failure") is not None or case.find("error") is not None:
            outcome = "FAILED"
        else:
            outcome = "passed"
        out.append((path, case.get("name", ""), float(case.get("time", "0")), outcome))
    return out


def table(cases: list[tuple[str, str, float, str]], top: int = 3) -> str:
    by_file: dict[str, list[tuple[str, float, str]]] = defaultdict(list)
    for path, name, seconds, outcome in cases:
        by_file[path].append((name, seconds, outcome))
    total = sum(c[2] for c in cases)
    lines = [
        f"{len(cases)} tests, {total / 60:.1f} min of worker time in all "
        f"({sum(1 for c in cases if c[3] == 'skipped')} skipped).",
        "",
        "| test file | tests | worker time | costliest tests (s) |",
        "|---|---|---|---|",
    ]
    for path, tests in sorted(by_file.items(), key=lambda kv: -sum(t[1] for t in kv[1])):
        costly = sorted(tests, key=lambda t: -t[1])[:top]
        names = ", ".join(f"`{n}` {s:.0f}" for n, s, _ in costly if s >= 1.0)
        lines.append(f"| `{path}` | {len(tests)} | {sum(t[1] for t in tests):.0f} s | {names} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("junit", type=Path)
    ap.add_argument("--write", action="store_true", help=f"replace the table in {DOC.relative_to(ROOT)}")
    ap.add_argument(
        "--block", default=BLOCK, help=f"the table's markers: <!-- BEGIN BLOCK --> (default {BLOCK!r})"
    )
    ap.add_argument("--top", type=int, default=3, help="costliest tests listed per file")
    args = ap.parse_args(argv)
    text = table(test_times(args.junit), args.top)
    if not args.write:
        sys.stdout.write(text)
        return 0
    begin, end = f"<!-- BEGIN {args.block} -->", f"<!-- END {args.block} -->"
    doc = DOC.read_text()
    if begin not in doc or end not in doc:
        print(f"test_costs: no {begin} ... {end} block in {DOC}", file=sys.stderr)
        return 2
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    DOC.write_text(f"{head}{begin}\n{text}{end}{tail}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
