"""`sil bench acs` (a tool beside the flight software, not part of it: it builds sensor data from a
plant): the flight software's step time (filter + mode manager + control), on sensor
data from the real sensor models. Prints median / p90 / max in ms; `--json FILE` writes them."""

from __future__ import annotations

import argparse
import importlib
import json
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from acs_node.flight_software import FlightSoftware, SensorFrame
from membrane_sil.commands import MANEUVER, TARGET_ORBIT, ModeRequest
from membrane_sil.sensor_channels import BY_SENSOR

ROOT = Path(__file__).resolve().parent.parent


def _message_class(msgtype: str) -> Any:
    """'sensor_msgs/msg/Imu' -> the message class (no rclpy needed)."""
    pkg, kind, name = msgtype.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def _recorded_frames(steps: int, seed: int) -> tuple[list[SensorFrame], dict[str, Any]]:
    """Sensor frames of a stand-in spinner (bench input only; the FSW never sees the truth)."""
    from membrane_sil import params as P
    from sensors_node.models import SensorSuite
    from sensors_node.types import TruthSample
    from sil.scenario import load_scenario
    from sim_node.plant_factory import make_plant
    from sim_node.plant_interface import ActuatorInput

    scn = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml", ["plant_model=standin"])
    plant = make_plant("standin", scn.plant_params, scn.data["orbit"], scn.data["initial"])
    suite = SensorSuite(scn.node_params["sensors"], seed)
    period = float(scn.data["lockstep"]["period_s"])
    frames = []
    for k in range(steps):
        tr = plant.truth()
        t_ns = round(k * period * 1e9)
        sample = TruthSample(
            t_ns,
            tr.hub_attitude_eci,
            tr.hub_angular_velocity_body,
            tr.position_eci,
            tr.velocity_eci,
            tr.magnetic_field_body,
            tr.membrane_positions_body,
        )
        frame = SensorFrame(time_ns=t_ns, step=k)
        for m in suite.sample(sample):  # through the messages, as in the graph (channel table)
            channel = BY_SENSOR[m.sensor]
            msg = _message_class(channel.msgtype)()
            channel.to_message(m.value, msg)
            frame.add(channel.sensor, m.time_ns, channel.from_message(msg))
        frames.append(frame)
        plant.advance(period, ActuatorInput(np.zeros(3), np.zeros(plant.loop_count)))
    acs = P.load_ros_params(ROOT / "acs_node" / "params" / "acs.yaml", "acs_node")
    return frames, acs | {"period_s": period, "epoch_utc": scn.data["environment"]["epoch_utc"]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="sil bench acs")
    ap.add_argument("--steps", type=int, default=3000, help="control steps (0.1 s each)")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args(argv)
    frames, params = _recorded_frames(args.steps, seed=1)
    fs = FlightSoftware(params, float(params["period_s"]))
    fs.command(ModeRequest(1, MANEUVER, TARGET_ORBIT, (0.0, 0.0, 1.0), execute_at_s=70.0), 0)
    times = []
    for frame in frames:
        t0 = time.perf_counter()
        fs.step(frame)
        times.append(time.perf_counter() - t0)
    ms = sorted(1e3 * t for t in times)
    figures = {
        "steps": len(ms),
        "median_ms": round(statistics.median(ms), 4),
        "p90_ms": round(ms[int(0.9 * len(ms))], 4),
        "max_ms": round(ms[-1], 4),
        "budget_median_ms": 5.0,
    }
    print(
        f"ACS step ({figures['steps']} steps, sensors from the real models): "
        f"median {figures['median_ms']} ms, p90 {figures['p90_ms']} ms, max {figures['max_ms']} ms "
        "(budget: median <= 5 ms)"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")
    return 0
