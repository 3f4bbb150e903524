"""Flight software is separate: acs_node never imports plant code nor reads /truth/*.
Cores are ROS-free: only the node adapters import rclpy."""

import ast
from pathlib import Path

from membrane_sil.topics import subscribed_by
from tests.conftest import ROOT


def imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module.split(".")[0])
    return out


def test_acs_never_imports_plant_or_truth() -> None:
    files = sorted((ROOT / "acs_node").rglob("*.py"))
    assert files
    for f in files:
        assert "sim_node" not in imports(f), f
        literals = [n.value for n in ast.walk(ast.parse(f.read_text())) if isinstance(n, ast.Constant)]
        assert not any(isinstance(v, str) and v.startswith("/truth") for v in literals), f
    assert not any(t.name.startswith("/truth") for t in subscribed_by("acs_node"))


def test_cores_are_ros_free() -> None:
    ros = {
        "rclpy",
        "rosgraph_msgs",
        "sensor_msgs",
        "geometry_msgs",
        "std_msgs",
        "diagnostic_msgs",
        "membrane_sil_interfaces",
    }
    adapters = {"node.py"}
    shared_ros = {
        "rosnode.py",
        "recorder.py",
        "runner.py",
        "cli.py",
        "replay.py",
        "command_client.py",
    }  # the ROS-side tools
    for pkg in ("sim_node", "sensors_node", "acs_node", "ground_node", "membrane_sil"):
        for f in sorted((ROOT / pkg).rglob("*.py")):
            if f.name in adapters or (pkg == "membrane_sil" and f.name in shared_ros):
                continue
            assert not (imports(f) & ros), f"{f} imports ROS: {imports(f) & ros}"
