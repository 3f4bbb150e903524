from pathlib import Path

import pytest

from sil.scenario import ScenarioError, load_scenario, merge_checked, parse_set

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "scenarios" / "maneuver_10deg.yaml"


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "s.yaml"
    p.write_text(text)
    return p


def test_every_committed_scenario_is_valid() -> None:
    files = sorted((ROOT / "scenarios").glob("*.yaml"))
    assert files
    for f in files:
        scn = load_scenario(f)
        assert scn.duration_s > 0


def test_defaults_fill_what_the_file_omits() -> None:
    scn = load_scenario(DEMO)
    assert scn.data["orbit"]["altitude_km"] == 1000.0
    assert scn.data["lockstep"]["mode"] == "lockstep"
    assert "gyro" in scn.node_params["sensors"]


def test_set_overrides_with_types() -> None:
    scn = load_scenario(DEMO, ["orbit.altitude_km=700", "seed=42", "acs.limits.loop_current_a=2.5"])
    assert scn.data["orbit"]["altitude_km"] == 700.0
    assert isinstance(scn.data["orbit"]["altitude_km"], float)
    assert scn.seed == 42
    assert scn.node_params["acs"]["limits"]["loop_current_a"] == 2.5


@pytest.mark.parametrize(
    ("sets", "message"),
    [
        (["orbit.altitud_km=3"], "unknown key 'orbit.altitud_km'"),
        (["bogus=1"], "unknown key 'bogus'"),
        (["acs.limits.mtq=3"], "unknown key 'acs.limits.mtq'"),
        (["plant.no_such_parameter=1"], "unknown key 'plant.no_such_parameter'"),
        (["orbit.altitude_km=abc"], "bad value for 'orbit.altitude_km'"),
        (["seed=1.5"], "bad value for 'seed'"),
        (["duration_s=-3"], "bad value for 'duration_s'"),
        (["orbit.inclination_deg=200"], "bad value for 'orbit.inclination_deg'"),
        (["lockstep.mode=fast"], "bad value for 'lockstep.mode'"),
        (["plant_model=nonexistent"], "bad value for 'plant_model'"),
        (["sensors.gyro.rate_hz=true"], "bad value for 'sensors.gyro.rate_hz'"),
        (["orbit=3"], "bad value for 'orbit'"),
        (["novalue"], "--set expects key=value"),
        (["plant.integrator.formulation=euler"], "plant.integrator.formulation: 'euler' is not one of"),
        (["plant.physics.structural_damping=false"], "plant.integrator.formulation: 'leapfrog' needs"),
        (["plant.integrator.leapfrog_time_step_s=0"], "plant.integrator.leapfrog_time_step_s: must be"),
    ],
)
def test_bad_input_names_the_key(sets: list[str], message: str) -> None:
    with pytest.raises(ScenarioError, match=message.replace("(", r"\(").replace(".", r"\.")):
        load_scenario(DEMO, sets)


def test_unknown_key_in_file(tmp_path: Path) -> None:
    p = write(tmp_path, "name: x\ninitial:\n  tilt_degs: 3\n")
    with pytest.raises(ScenarioError, match="unknown key 'initial.tilt_degs'"):
        load_scenario(p)


def test_not_yaml_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(write(tmp_path, "a: [1, 2\n"))
    with pytest.raises(ScenarioError, match="not found"):
        load_scenario(tmp_path / "missing.yaml")


def test_merge_checked_keeps_defaults_untouched() -> None:
    defaults = {"a": {"b": 1.0, "c": [1.0, 2.0]}}
    out = merge_checked(defaults, {"a": {"b": 2}})
    assert out == {"a": {"b": 2.0, "c": [1.0, 2.0]}}
    assert defaults["a"]["b"] == 1.0
    with pytest.raises(ScenarioError, match="bad value for 'a.c'"):
        merge_checked(defaults, {"a": {"c": ["x"]}})


def test_parse_set_yaml_values() -> None:
    assert parse_set("a.b=[1, 2]") == ("a.b", [1, 2])
    assert parse_set("x=true") == ("x", True)
    assert parse_set("x=1e-3") == ("x", 1e-3)
