"""The fault pieces below the graph: FDIR's loop monitor and level-1 warnings, the GPS orbit-consistency
gate, a one-axis stuck sensor, plant-side loop faults and the process faults `sil run` injects."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from acs_node.estimation.orbit import OrbitKnowledge, rk4_two_body
from acs_node.fdir import Fdir, UnitChecks
from sensors_node.models import SensorSuite
from sensors_node.models.suite import parse_faults
from sil.process_faults import (
    ProcessFaultError,
    ProcessFaultInjector,
    hold_step,
    hold_steps,
    is_stopped,
    parse_process_faults,
)
from sim_node.actuator_faults import ActuatorFaultError, ActuatorFaults, parse_actuator_faults
from tests.sensors.conftest import default_params, truth
from tests.unit.test_fdir import FDIR, gyro_sample

MU = 3.98199e14
R0, V0 = np.array([7.378e6, 0.0, 0.0]), np.array([0.0, 7347.0, 0.0])


def check(
    f: Fdir,
    k: int,
    units: UnitChecks | None = None,
    loops: list[np.ndarray] | None = None,
    cmd: np.ndarray | None = None,
) -> list[str]:
    t = k * 100_000_000
    zero = np.zeros(3)
    rate = np.array([0.0, 0.0, 0.1])
    return f.check(
        t,
        rate,
        gyro_sample(t),
        [t],
        [t],
        [],
        zero,
        False,
        units=units,
        loop_telemetry=loops,
        loop_command_in_force=cmd,
    )


def test_open_loop_is_an_actuator_fault_that_holds_safe() -> None:
    f = Fdir(FDIR)
    cmd = np.array([-1.5, -1.5, -1.5, -1.5])
    ok = [cmd + 0.01]
    assert all(check(f, k, loops=ok, cmd=cmd) == [] for k in range(5))
    open_loop = [np.array([0.0, -1.5, -1.5, -1.5])]
    events = [e for k in range(5, 12) for e in check(f, k, loops=open_loop, cmd=cmd)]
    assert events == ["actuator fault: loop 0 commanded -1.50 A, measured 0.00 A"]
    assert "loop" in f.active
    # zero command (SAFE): an open loop is not observable, the fault clears after clear_time_s
    zero = np.zeros(4)
    for k in range(12, 12 + round(FDIR["clear_time_s"] / 0.1) + 2):
        check(f, k, loops=[zero], cmd=zero)
    assert "loop" not in f.active


def test_gps_and_magnetometer_are_warnings_that_keep_the_mode() -> None:
    f = Fdir(FDIR)
    timeout = FDIR["gps_timeout_s"]
    assert check(f, 0, UnitChecks(gps_fix_age_s=0.0)) == []
    events = check(f, 1, UnitChecks(gps_fix_age_s=timeout + 1.0, magnetometer_rejection="sample rejected: x"))
    assert events == []  # no SAFE ...
    assert sorted(f.warnings) == [
        "GPS: no accepted fix for 61 s, orbit propagated on board",
        "magnetometer: sample rejected: x",
    ]  # ... but warnings
    assert f.active == {} and sorted(f.active_warnings) == ["gps", "magnetometer"]
    check(f, 2, UnitChecks(gps_fix_age_s=timeout + 1.1))
    assert f.warnings == []  # one event per warning while it stays active
    assert check(f, 3, UnitChecks(gps_fix_age_s=None, gps_rejection="fix rejected: 5000 m")) == []
    assert f.warnings == ["GPS: fix rejected: 5000 m"]
    assert f.warning_count == 3 and f.last_warning == "GPS: fix rejected: 5000 m"


def test_gps_gate_rejects_a_jump_grows_with_the_fix_age_and_believes_a_persistent_one() -> None:
    orbit = OrbitKnowledge(
        MU, 5.0, 3600.0, gate_m=200.0, gate_velocity_mps=0.5, gate_accel_mps2=0.015, max_rejections=3
    )
    orbit.gps(0, R0, V0, True)
    r1, v1 = rk4_two_body(R0, V0, 1.0, MU, 5.0)
    orbit.gps(1_000_000_000, r1 + np.array([30.0, 0.0, 0.0]), v1, True)  # noise: accepted
    assert orbit.last_rejection == "" and orbit.rejections == 0
    r2, v2 = rk4_two_body(R0, V0, 2.0, MU, 5.0)
    orbit.gps(2_000_000_000, r2 + np.array([5000.0, 0.0, 0.0]), v2, True)  # a 5 km jump
    assert orbit.rejections == 1  # 4970 m from the orbit through the held (+30 m) fix
    assert orbit.last_rejection == "fix rejected: 4970 m from the propagated orbit (gate 201 m)"
    r600, v600 = rk4_two_body(R0, V0, 600.0, MU, 5.0)
    # 10 min later (held fix at 1 s): a 2 km propagation error is inside 200 + 0.5 x 599 + 0.0075 x 599^2
    orbit.gps(600_000_000_000, r600 + np.array([2000.0, 0.0, 0.0]), v600, True)
    assert orbit.last_rejection == "" and orbit.last_fix_ns == 600_000_000_000
    for k in range(1, 5):  # a jump that persists: 3 rejections, then the receiver is believed
        r, v = rk4_two_body(R0, V0, 600.0 + k, MU, 5.0)
        orbit.gps(round((600.0 + k) * 1e9), r + np.array([1.0e5, 0.0, 0.0]), v, True)
    assert orbit.rejections == 4 and orbit.last_rejection == "" and orbit.last_fix_ns == 604_000_000_000


def test_one_stuck_gyro_axis_holds_that_axis_only() -> None:
    p = default_params()
    p["faults"] = [{"t": 1.0, "sensor": "gyro", "fault": "stuck", "axis": "x", "duration_s": 1.0}]
    suite = SensorSuite(p, 3)
    rates = []
    for k in range(30):
        w = [0.01 * np.sin(k), 0.01 * np.cos(k), 0.1]
        rates += [
            m.value["angular_velocity"] for m in suite.sample(truth(k * 0.1, w=w)) if m.sensor == "gyro"
        ]
    held = np.array(rates[10:20])
    assert np.all(held[:, 0] == rates[9][0])  # x held at its last value from 1.0 s to 2.0 s
    assert len(set(held[:, 1])) > 5  # y live
    assert rates[20][0] != rates[9][0]  # cleared


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"t": 1, "sensor": "star_tracker", "fault": "stuck", "axis": "x"}, "has no axes"),
        ({"t": 1, "sensor": "gyro", "fault": "stuck", "axis": "q"}, "axis must be x, y or z"),
        ({"t": 1, "sensor": "gyro", "fault": "off", "factor": 2}, "has no parameter 'factor'"),
        ({"t": -1, "sensor": "gyro", "fault": "off"}, "faults[0].t must be a time >= 0 s"),
    ],
)
def test_bad_sensor_fault_entries_name_the_entry(entry: dict, message: str) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        parse_faults([entry])


def test_loop_faults_open_and_stuck() -> None:
    faults = ActuatorFaults(
        parse_actuator_faults(
            [
                {"t": 1.0, "actuator": "loop", "loop": 2, "kind": "off", "duration_s": 1.0},
                {"t": 1.0, "actuator": "loop", "loop": 0, "kind": "stuck"},
            ],
            loop_count=4,
        )
    )
    cmd = np.array([-1.0, -2.0, -3.0, -4.0])
    np.testing.assert_array_equal(faults.apply_loops(0.0, cmd), cmd)
    np.testing.assert_array_equal(faults.apply_loops(1.0, cmd * 0.5), [-1.0, -1.0, 0.0, -2.0])
    np.testing.assert_array_equal(faults.apply_loops(2.0, cmd * 0.0), [-1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(faults.apply(1.5, np.ones(3)), np.ones(3))  # the MTQ is untouched
    for bad, fragment in (
        ([{"t": 1, "actuator": "loop", "loop": 4, "kind": "off"}], "expected a loop index 0..3, got 4"),
        (
            [{"t": 1, "actuator": "loop", "loop": 0, "kind": "off", "axis": "x"}],
            "unknown key 'axis' for a loop",
        ),
        ([{"t": 1, "actuator": "wheel", "kind": "off"}], "expected mtq or loop"),
    ):
        with pytest.raises(ActuatorFaultError, match=fragment):
            parse_actuator_faults(bad, loop_count=4)


def test_process_fault_entries_are_checked() -> None:
    assert parse_process_faults([{"t": 5, "node": "acs_node", "kind": "kill"}])[0].node == "acs_node"
    for bad, fragment in (
        ([{"t": 5, "node": "acs", "kind": "kill"}], "process_faults[0].node"),
        ([{"t": 5, "node": "acs_node", "kind": "hang"}], "expected kill or stall"),
        ([{"t": 5, "node": "acs_node", "kind": "stall"}], "a stall needs a duration"),
        ([{"t": 5, "node": "acs_node", "kind": "kill", "duration_s": 2}], "a kill has no duration"),
        ([{"t": 5, "node": "acs_node", "kind": "kill", "when": 1}], "unknown key 'when'"),
    ):
        with pytest.raises(
            ProcessFaultError,
            match=re.escape(fragment),
        ):
            parse_process_faults(bad)


def test_a_fault_lands_before_the_first_step_at_or_after_its_time() -> None:
    assert hold_step(0.0, 0.1) == 0 and hold_step(300.0, 0.1) == 3000 and hold_step(300.05, 0.1) == 3001
    faults = parse_process_faults(
        [
            {"t": 20.0, "node": "acs_node", "kind": "kill"},
            {"t": 19.95, "node": "sensors_node", "kind": "stall", "duration_s": 1.0},
        ]
    )
    assert hold_steps(faults, 0.1) == [200]  # both land before step 200: one hold


def _hold(pid: int) -> None:
    """As sim_node does at a hold step: its process stopped by SIGSTOP."""
    os.kill(pid, signal.SIGSTOP)
    assert _wait_state(pid, "T") and is_stopped(pid)


def test_the_injector_lands_faults_while_sim_node_holds_and_continues_it() -> None:
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    sim, a, b = (subprocess.Popen(sleeper) for _ in range(3))
    settled = {"now": False}
    try:
        faults = parse_process_faults(
            [
                {"t": 1.0, "node": "sensors_node", "kind": "stall", "duration_s": 0.3},
                {"t": 2.0, "node": "acs_node", "kind": "kill"},
            ]
        )
        pids = {"sim_node": sim.pid, "sensors_node": a.pid, "acs_node": b.pid}
        asked: list[int] = []

        def step_recorded(step: int) -> bool:
            asked.append(step)
            return settled["now"]

        inj = ProcessFaultInjector(faults, pids, 0.1, step_recorded)
        inj.poll()
        assert inj.injected == [] and not is_stopped(sim.pid)  # sim_node running: nothing lands
        _hold(sim.pid)
        threading.Timer(0.2, lambda: settled.update(now=True)).start()
        t0 = time.monotonic()
        inj.poll()  # waits for the last step's outputs to be recorded, then lands the stall
        assert time.monotonic() - t0 >= 0.15 and set(asked) == {10}  # the states before step 10
        assert _wait_state(a.pid, "T") and "sensors_node" in inj.stopped
        assert _wait_state(sim.pid, "S")  # sim_node continued
        time.sleep(0.35)
        inj.poll()
        assert _wait_state(a.pid, "S") and not inj.stopped  # the stalled node continued
        _hold(sim.pid)
        inj.poll()
        assert b.wait(timeout=5) == -signal.SIGKILL and _wait_state(sim.pid, "S")
        assert inj.injected == [
            {
                "entry": 0,
                "node": "sensors_node",
                "kind": "stall",
                "sim_time_s": 1.0,
                "step": 10,
                "wall_duration_s": 0.3,
            },
            {"entry": 1, "node": "acs_node", "kind": "kill", "sim_time_s": 2.0, "step": 20},
        ]
    finally:
        for p in (sim, a, b):
            p.kill()
            p.wait()


def test_a_stalled_sim_node_stays_stopped_until_due_and_resume_all_continues_a_hold() -> None:
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    sim = subprocess.Popen(sleeper)
    try:
        faults = parse_process_faults([{"t": 1.0, "node": "sim_node", "kind": "stall", "duration_s": 0.3}])
        inj = ProcessFaultInjector(faults, {"sim_node": sim.pid}, 0.1)
        _hold(sim.pid)
        inj.poll()
        time.sleep(0.1)
        assert is_stopped(sim.pid) and "sim_node" in inj.stopped  # the stall, not the hold's release
        time.sleep(0.25)
        inj.poll()
        assert _wait_state(sim.pid, "S")
        _hold(sim.pid)  # a run interrupted while sim_node holds: it must take its SIGINT
        inj.resume_all()
        assert _wait_state(sim.pid, "S")
    finally:
        sim.kill()
        sim.wait()


def _wait_state(pid: int, state: str, timeout_s: float = 5.0) -> bool:
    """The process reaches `state` (/proc stat: T stopped, S sleeping) within the timeout."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with open(f"/proc/{pid}/stat") as f:
            if f.read().rsplit(")", 1)[1].split()[0] == state:
                return True
        time.sleep(0.01)
    return False
