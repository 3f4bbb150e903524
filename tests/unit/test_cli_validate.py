import json
from pathlib import Path

from sil.cli import main


def test_sil_validate_takes_leading_options_and_writes_the_table(tmp_path: Path) -> None:
    out = tmp_path / "v5.json"
    main(["validate", "--cases", "V5", "--json", str(out)])
    rows = json.loads(out.read_text())
    assert [r["id"] for r in rows] == ["V5", "V5"]
    assert set(rows[0]) == {"id", "quantity", "thesis", "ours", "tolerance", "pass", "note"}
