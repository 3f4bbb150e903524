"""Print (or check) the table of every scenario key for docs/scenarios.md.

python tools/scenario_keys.py            # print the table
python tools/scenario_keys.py --check    # exit 1 if docs/scenarios.md misses a key
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from membrane_sil import params as P  # noqa: E402
from sil.scenario import DEFAULTS_FILE, NODE_PARAM_FILES, PLANT_MODELS, plant_param_file  # noqa: E402


def leaves(tree: Any, prefix: str) -> list[tuple[str, Any]]:
    if isinstance(tree, dict) and tree:
        out = []
        for k, v in tree.items():
            out += leaves(v, f"{prefix}.{k}" if prefix else str(k))
        return out
    return [(prefix, tree)]


def all_keys() -> list[tuple[str, Any, str]]:
    rows = [(k, v, "scenarios/defaults.yaml") for k, v in leaves(P.load_yaml(DEFAULTS_FILE), "")]
    for section, (file, node) in NODE_PARAM_FILES.items():
        rel = str(file.relative_to(ROOT))
        rows += [(k, v, rel) for k, v in leaves(P.load_ros_params(file, node), section)]
    for model in PLANT_MODELS:
        plant_file = plant_param_file(model)
        if not plant_file.is_file():
            continue
        rel = str(plant_file.relative_to(ROOT))
        rows += [(k, v, rel) for k, v in leaves(P.load_yaml(plant_file) or {}, "plant")]
    return rows


def main() -> int:
    rows = all_keys()
    if "--check" in sys.argv:
        text = (ROOT / "docs" / "scenarios.md").read_text()
        missing = [k for k, _, _ in rows if f"`{k}`" not in text]
        for k in missing:
            print(f"docs/scenarios.md does not list `{k}`")
        return 1 if missing else 0
    print("| key | default | defined in |\n|---|---|---|")
    for k, v, f in rows:
        print(f"| `{k}` | `{v!r}` | {f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
