"""Truth is not knowledge: the flight software's configuration (acs_node/params/vehicle.yaml) is its
own, the plant and the sensors keep the truth, and the scenario's `knowledge.*` errors are the only way
from a scenario into what the flight software knows (docs/flight_configuration.md)."""

from __future__ import annotations

import hashlib
import math
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from acs_node.control.config import DEFAULT_VEHICLE_YAML, model_params
from acs_node.vehicle import load_vehicle
from membrane_sil import params as P
from membrane_sil import quaternion as Q
from membrane_sil.schema import SchemaError
from membrane_sil.topics import GRAPH_NODES, RECORDER
from sil.knowledge import effective_vehicle
from sil.runner import VEHICLE_FILE, flight_configuration_sha256, write_node_parameters
from sil.scenario import load_scenario
from tests.conftest import ROOT

DEMO = ROOT / "scenarios" / "maneuver_10deg.yaml"
REALISTIC = ROOT / "scenarios" / "maneuver_10deg_realistic.yaml"
ACTIVE = [*GRAPH_NODES, RECORDER]
ERRORS = [
    "knowledge.hub_mass_fraction=0.01",
    "knowledge.hub_inertia_fraction=[0.03, -0.02, 0.05]",
    "knowledge.membrane_youngs_modulus_fraction=-0.1",
    "knowledge.membrane_areal_density_fraction=0.05",
    "knowledge.loop_area_fraction=-0.02",
    "knowledge.magnetometer_loop_coefficient_fraction=0.05",
    "knowledge.magnetometer_mtq_coupling_fraction=0.04",
    "knowledge.star_tracker_alignment_rad=[4.8e-5, -4.8e-5, 0.0]",
]


def written(sets: list[str], out: Path) -> dict[str, bytes]:
    write_node_parameters(load_scenario(DEMO, sets), out, ACTIVE)
    return {f.name: f.read_bytes() for f in sorted((out / "params").iterdir())}


# ---------------------------------------------------------------------- the design values
def test_the_design_values_are_todays_thesis_plant_and_sensor_geometry() -> None:
    """Numerically the thesis plant's (so the flight software linearises the same model as before):
    every model key of vehicle.yaml has the plant file's value; the magnetometer coupling is the
    sensor model's geometry. (Only this test reads those files: they are the truth to compare with.)"""
    vehicle = load_vehicle()
    plant = P.load_yaml(ROOT / "sim_node" / "params" / "membrane.yaml")
    for block, values in model_params(vehicle).items():
        for k, v in values.items():
            if k == "loop_areas_m2":
                assert v == [(x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in plant["wire"]["loops_m"]]
            elif k == "spin_rate_radps":
                assert v == plant["initial"][k]
            else:
                assert v == plant[block][k], f"{block}.{k}"
    mag = P.load_ros_params(ROOT / "sensors_node" / "params" / "sensors.yaml", "sensors_node")["magnetometer"]
    coupling = vehicle["magnetometer_coupling"]
    assert coupling["magnetometer_position_body_m"] == mag["position_body_m"]
    assert coupling["mtq_position_body_m"] == mag["mtq_position_body_m"]
    assert coupling["loop_coefficients_t_per_a"] == mag["loop_coefficients_t_per_a"]
    assert coupling["mtq_field_scale"] == 1.0 and vehicle["star_tracker"]["alignment_rad"] == [0.0] * 3


def test_the_geometry_of_the_flight_configuration_is_the_plant_files_exactly() -> None:
    from acs_node.control.membrane_geometry import build_geometry

    a = build_geometry(model_params(load_vehicle()))
    b = build_geometry(P.load_yaml(ROOT / "sim_node" / "params" / "membrane.yaml"))
    for name in ("design", "masses", "loop_areas_m2", "hub_inertia", "hub_inertia_raw"):
        assert getattr(a, name).tobytes() == getattr(b, name).tobytes(), name
    assert a.elements == b.elements and a.hub_mass == b.hub_mass and a.spin_rate == b.spin_rate


# ---------------------------------------------------------------------- strict loading
def _vehicle_file(tmp_path: Path, edit: Any) -> Path:
    data = P.load_yaml(DEFAULT_VEHICLE_YAML)
    edit(data)
    f = tmp_path / "vehicle.yaml"
    f.write_text(yaml.safe_dump(data, sort_keys=False))
    return f


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d["hub"].update(mass_kgs=1.0), "unknown key 'vehicle.hub.mass_kgs'"),
        (lambda d: d.update(gyro={}), "unknown key 'vehicle.gyro'"),
        (lambda d: d["hub"].update(mass_kg=math.nan), "bad value for 'vehicle.hub.mass_kg'"),
        (
            lambda d: d["magnetometer_coupling"]["loop_coefficients_t_per_a"][1].__setitem__(2, math.inf),
            "bad value for 'vehicle.magnetometer_coupling.loop_coefficients_t_per_a[1][2]'",
        ),
        (
            lambda d: d["membrane"].pop("youngs_modulus_pa"),
            "missing key 'vehicle.membrane.youngs_modulus_pa'",
        ),
        (lambda d: d["wire"]["loop_areas_m2"].pop(), "bad value for 'vehicle.wire.loop_areas_m2'"),
        (
            lambda d: d["star_tracker"].update(alignment_rad=[0.0, 0.3, 0.0]),
            "vehicle.star_tracker.alignment_rad",
        ),
    ],
)
def test_a_bad_flight_configuration_is_refused_naming_the_key(
    tmp_path: Path, edit: Any, message: str
) -> None:
    with pytest.raises(SchemaError, match=re.escape(message)):
        load_vehicle(_vehicle_file(tmp_path, edit))


# ---------------------------------------------------------------------- truth is not knowledge
def test_the_truth_does_not_reach_the_flight_software(tmp_path: Path) -> None:
    """Plant and sensor keys change the truth; the flight software's inputs (its ROS parameter file
    and its flight configuration) stay byte for byte the same."""
    out = tmp_path / "run"
    before = written([], out)
    after = written(
        [
            "plant.hub.mass_kg=300.0",
            "plant.hub.inertia_diag_kg_m2=[65.0, 61.0, 97.0]",
            "plant.membrane.youngs_modulus_pa=2.9e9",
            "plant.membrane.density_kg_m3=1500.0",
            "sensors.magnetometer.position_body_m=[1.3, -1.4, 0.9]",
            "sensors.magnetometer.mtq_position_body_m=[-1.0, 1.1, -0.5]",
            "sensors.magnetometer.loop_coefficients_t_per_a=" + str([[0.0, 0.0, 1e-8]] * 4),
            "sensors.star_tracker.misalignment_rad=[1.0e-4, 0.0, 0.0]",
        ],
        out,
    )
    assert (
        after["plant.yaml"] != before["plant.yaml"]
        and after["sensors_node.yaml"] != before["sensors_node.yaml"]
    )
    assert after["acs_node.yaml"] == before["acs_node.yaml"]
    assert after[VEHICLE_FILE] == before[VEHICLE_FILE]
    acs = P.load_ros_params(out / "params" / "acs_node.yaml", "acs_node")
    assert acs["vehicle_file"] == str(out / "params" / VEHICLE_FILE) and "membrane_params_file" not in acs
    assert flight_configuration_sha256(out) == hashlib.sha256(before[VEHICLE_FILE]).hexdigest()


def test_zero_knowledge_errors_give_the_design_values_exactly() -> None:
    scn = load_scenario(DEMO)
    assert effective_vehicle(scn.data["knowledge"]) == load_vehicle()


def test_knowledge_errors_are_applied_to_the_flight_configuration_only(tmp_path: Path) -> None:
    out = tmp_path / "run"
    base = written([], out)
    changed = written(ERRORS, out)
    assert (
        changed["plant.yaml"] == base["plant.yaml"]
        and changed["sensors_node.yaml"] == base["sensors_node.yaml"]
    )
    assert changed["acs_node.yaml"] == base["acs_node.yaml"]
    d, v = load_vehicle(), load_vehicle(out / "params" / VEHICLE_FILE)
    assert v["hub"]["mass_kg"] == 295.0 * 1.01
    assert v["hub"]["inertia_diag_kg_m2"] == [62.9 * 1.03, 62.9 * 0.98, 94.4 * 1.05]
    assert v["membrane"]["youngs_modulus_pa"] == 3.2e9 * 0.9
    assert v["membrane"]["density_kg_m3"] == 1420.0 * 1.05
    assert v["membrane"]["thickness_m"] == d["membrane"]["thickness_m"]
    assert v["wire"]["loop_areas_m2"] == [56.25 * 0.98] * 4
    assert v["wire"]["loops_m"] == d["wire"]["loops_m"]  # the layout (node sequences) is not an error
    mag, mag0 = v["magnetometer_coupling"], d["magnetometer_coupling"]
    assert mag["mtq_field_scale"] == 1.04
    assert np.array_equal(
        mag["loop_coefficients_t_per_a"], np.array(mag0["loop_coefficients_t_per_a"]) * 1.05
    )
    assert mag["magnetometer_position_body_m"] == mag0["magnetometer_position_body_m"]
    assert v["star_tracker"]["alignment_rad"] == [4.8e-5, -4.8e-5, 0.0]


def test_the_realistic_scenarios_carry_knowledge_errors_and_the_others_none() -> None:
    """*_realistic scenarios: every knowledge error set, the realistic world (IGRF + J2) and an on-board
    IGRF; each differs from its thesis-world base scenario only there. Every other scenario carries no
    knowledge error, and a thesis-world truth comes with a flight software that knows that world."""
    zero = load_scenario(DEMO).data["knowledge"]
    assert all(not any(np.atleast_1d(v)) for v in zero.values())
    realistic = sorted((ROOT / "scenarios").glob("*_realistic.yaml"))
    assert REALISTIC in realistic and len(realistic) >= 3
    for f in sorted((ROOT / "scenarios").glob("*.yaml")):
        if f.name == "defaults.yaml":
            continue
        scn = load_scenario(f)
        world = scn.data["environment"]["field_model"], scn.data["environment"]["orbit_model"]
        onboard = scn.node_params["acs"]["estimator"]["field_model"]
        if f in realistic:
            assert all(any(np.atleast_1d(v)) for v in scn.data["knowledge"].values()), f.name
            assert world == ("igrf", "j2") and onboard == "igrf", f.name
            base = load_scenario(f.with_name(f.name.replace("_realistic", "")))
            differ = ("name", "description", "knowledge", "environment", "dispersions", "criteria")
            assert {k: v for k, v in scn.data.items() if k not in differ} == {
                k: v for k, v in base.data.items() if k not in differ
            }, f.name
        else:
            assert scn.data["knowledge"] == zero, f.name
            if world[0] == "dipole_thesis":
                assert onboard == "dipole_thesis", f.name


# ---------------------------------------------------------------------- bad scenario input
def test_sil_check_and_sil_run_refuse_a_bad_knowledge_key_before_anything_starts(tmp_path: Path) -> None:
    from sil.cli import main

    out = tmp_path / "run"
    assert main(["run", str(DEMO), "--out", str(out), "--set", "knowledge.bogus_fraction=0.1"]) == 2
    assert not (out / "params").exists()
    p = subprocess.run(
        [sys.executable, "-m", "sil.cli", "check", str(DEMO), "--set", "knowledge.loop_area_fraction=.nan"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert p.returncode == 2 and "knowledge.loop_area_fraction" in p.stderr


# ---------------------------------------------------------------------- the flight software uses it
def test_the_flight_software_uses_its_configuration(tmp_path: Path) -> None:
    """Star-tracker quaternions through the believed mounting; the magnetometer compensation from the
    configuration's coupling (the model blocks are the design's: a start-up cache hit)."""
    from acs_node.estimation.mag_calibration import own_field
    from acs_node.flight_software import FlightSoftware

    out = tmp_path / "run"
    written(
        [
            "knowledge.star_tracker_alignment_rad=[1.0e-3, 0.0, -2.0e-3]",
            "knowledge.magnetometer_mtq_coupling_fraction=0.5",
            "knowledge.magnetometer_loop_coefficient_fraction=-0.5",
        ],
        out,
    )
    acs = P.decode_tree(P.load_ros_params(out / "params" / "acs_node.yaml", "acs_node"))
    fs = FlightSoftware(acs, float(acs["period_s"]))
    q = Q.from_rotation_vector([0.3, -0.2, 0.1])
    seen = fs._aligned(q)
    assert Q.angle_between(seen, Q.multiply(q, Q.from_rotation_vector([-1.0e-3, 0.0, 2.0e-3]))) < 1e-12
    design = dict(load_vehicle()["magnetometer_coupling"], enabled=True)
    m, i = np.array([100.0, -50.0, 20.0]), np.array([1.0, 0.5, -0.3, 2.0])
    mtq_design, loops_design = own_field(design, m, 0 * i), own_field(design, 0 * m, i)
    assert np.allclose(own_field(fs.compensation, m, 0 * i), 1.5 * mtq_design, rtol=1e-12, atol=0)
    assert np.allclose(own_field(fs.compensation, 0 * m, i), 0.5 * loops_design, rtol=1e-12, atol=0)
