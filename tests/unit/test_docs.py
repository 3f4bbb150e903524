import subprocess
import sys

from tests.conftest import ROOT


def test_docs_list_every_scenario_key() -> None:
    script = ROOT / "tools" / "scenario_keys.py"
    p = subprocess.run([sys.executable, str(script), "--check"], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout
