"""membrane.yaml loading: errata values, strictness, overrides."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from sim_node.plant.parameters import DEFAULT_PARAMS_PATH, ParameterError, load_parameters


def test_defaults_carry_the_errata_decisions() -> None:
    p = load_parameters()
    assert p.initial.spin_rate_radps == pytest.approx(0.1)  # not Table 4-1's 1e-2
    assert p.orbit.earth_radius_m == pytest.approx(6371e3)
    assert p.orbit.mu_m3_s2 == pytest.approx(3.982e14, rel=1e-4)  # G M from the table
    assert p.orbit.mean_motion_rad_s == pytest.approx(9.971e-4, rel=1e-3)
    assert p.field.dipole_sign == "thesis"
    assert len(p.wire.loops_m) == 4
    assert p.integrator.time_step_s == pytest.approx(5e-4)


def test_unknown_key_is_named(tmp_path: Path) -> None:
    data = yaml.safe_load(DEFAULT_PARAMS_PATH.read_text())
    data["orbit"]["inclinaton_deg"] = 3.0
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ParameterError, match=r"orbit\.inclinaton_deg"):
        load_parameters(path)


def test_missing_key_and_bad_type_are_named(tmp_path: Path) -> None:
    data = yaml.safe_load(DEFAULT_PARAMS_PATH.read_text())
    del data["hub"]["mass_kg"]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ParameterError, match=r"hub\.mass_kg"):
        load_parameters(path)
    with pytest.raises(ParameterError, match=r"membrane\.thickness_m"):
        load_parameters(overrides={"membrane.thickness_m": "thin"})
    with pytest.raises(ParameterError, match=r"field\.dipole_sign"):
        load_parameters(overrides={"field.dipole_sign": "north"})


def test_overrides_dotted_and_nested() -> None:
    p = load_parameters(overrides={"orbit.inclination_deg": 0.0, "physics": {"gravity": False}})
    assert p.orbit.inclination_deg == 0.0
    assert p.physics.gravity is False
    with pytest.raises(ParameterError, match=r"orbit\.nope"):
        load_parameters(overrides={"orbit.nope": 1.0})
