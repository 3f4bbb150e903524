"""Closed-loop checks of acs_node.control with the nonlinear plant and TRUTH feedback (test-only).

    .venv/bin/python -m tests.acs_control.closed_loop_check maneuver --duration 3600 [--unlimited]
    .venv/bin/python -m tests.acs_control.closed_loop_check nominal --duration 1500 \
        --formulation scaled_inplane [--acs-yaml] [--set '{"nominal": {"feedback": false}}'] [--trace F.npz]

Attitude, rate, field, orbit and the camera displacements come from the plant's truth (ideal sensors,
as in the thesis). Prints error vs time, final error and the max corner displacement. The pointing
error maximum is taken over every control step. `--formulation scaled_inplane` selects the fast plant
(sim_node/plant/formulation.py); `--acs-yaml` starts from the `control:` block and limits of
acs_node/params/acs.yaml (as the flight software does) instead of the controller defaults; `--set`
merges a JSON fragment on top; `--trace` saves per-step time, error, corner, commands and modal estimate.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from acs_node.control.config import load_control_params
from acs_node.control.controller import Controllers
from acs_node.control.law import ControlInput
from membrane_sil import membrane_layout
from membrane_sil import quaternion as Q
from membrane_sil.commands import MANEUVER, NOMINAL
from sim_node.plant.membrane_plant import MembranePlant
from sim_node.plant_interface import ActuatorInput


@dataclass
class RunResult:
    times: list[float] = field(default_factory=list)
    error_deg: list[float] = field(default_factory=list)
    corner_max_m: float = 0.0
    error_max_deg: float = 0.0  # over every control step
    mtq_max: float = 0.0
    current_max: float = 0.0
    saturated_fraction: float = 0.0
    wall_s: float = 0.0


def run(
    mode: str,
    duration_s: float,
    control_dt_s: float = 0.5,
    unlimited: bool = False,
    log_every_s: float = 100.0,
    params: dict[str, Any] | None = None,
    verbose: bool = True,
    formulation: str = "reference",
    acs_yaml: bool = False,
    trace: dict[str, list[Any]] | None = None,
    inclination_deg: float = 0.0,
) -> RunResult:
    cfg: dict[str, Any] = load_control_params() if acs_yaml else {}
    for k, v in (params or {}).items():
        cfg[k] = (dict(cfg.get(k) or {}) | v) if isinstance(v, dict) else v
    if unlimited:
        cfg["limits"] = dict(cfg.get("limits") or {}) | {"mtq_dipole_am2": None, "loop_current_a": None}
    ctl = Controllers(cfg)
    fo: dict[str, Any] = {"integrator.formulation": formulation}
    if mode == "maneuver":
        plant = MembranePlant.from_yaml(overrides=fo)  # defaults: i = 99.5 deg, orbit-plane start, 10 deg
    else:
        plant = MembranePlant.from_yaml(
            overrides={"orbit.inclination_deg": inclination_deg, "initial.base_attitude": "lvlh"} | fo,
            initial_tilt_deg=0.0,
        )
    design = membrane_layout.design_positions()
    corners = membrane_layout.corner_indices()
    out = RunResult()
    n_sat = n_steps = 0
    t0 = time.time()
    next_log = 0.0
    while plant.time_s < duration_s - 1e-9:
        tr = plant.truth()
        b_body = tr.magnetic_field_body
        disp = tr.membrane_positions_body[ctl.camera_indices] - design[ctl.camera_indices]
        if mode == "nominal":
            err = float(
                np.degrees(
                    np.arccos(
                        np.clip(-tr.spin_axis_eci @ tr.position_eci / np.linalg.norm(tr.position_eci), -1, 1)
                    )
                )
            )
            est = ctl.estimate(
                tr.hub_attitude_eci,
                tr.hub_angular_velocity_body,
                tr.position_eci,
                tr.velocity_eci,
                disp,
                tr.time_s,
                None,
            )
            cmd = ctl.command(
                NOMINAL,
                ControlInput(
                    tr.hub_attitude_eci,
                    tr.hub_angular_velocity_body,
                    b_body,
                    tr.position_eci,
                    tr.velocity_eci,
                    tr.time_s,
                    modal_estimate=est,
                    target_spin_axis_eci=None,
                ),
            )
            m, cur, sat = cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated
        else:
            h = np.cross(tr.position_eci, tr.velocity_eci)
            h /= np.linalg.norm(h)
            est = ctl.estimate(
                tr.hub_attitude_eci,
                tr.hub_angular_velocity_body,
                tr.position_eci,
                tr.velocity_eci,
                disp,
                tr.time_s,
                h,
            )
            err = float(np.degrees(np.arccos(np.clip(tr.spin_axis_eci @ h, -1, 1))))
            cmd = ctl.command(
                MANEUVER,
                ControlInput(
                    tr.hub_attitude_eci,
                    tr.hub_angular_velocity_body,
                    b_body,
                    tr.position_eci,
                    tr.velocity_eci,
                    tr.time_s,
                    modal_estimate=est,
                    target_spin_axis_eci=h,
                ),
            )
            m, cur, sat = cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated
        corner = float(
            np.max(np.abs(tr.membrane_positions_body[corners, 2] - plant.membrane_reference_body[corners, 2]))
        )
        out.corner_max_m = max(out.corner_max_m, corner)
        out.error_max_deg = max(out.error_max_deg, err)
        if trace is not None:
            for key, val in (
                ("t", tr.time_s),
                ("err", err),
                ("corner", corner),
                ("m", m),
                ("cur", cur),
                ("sat", sat),
                ("z", est.z),
                ("z_dot", est.z_dot),
                ("b", b_body),
                ("membrane_z", tr.membrane_positions_body[:, 2] - plant.membrane_reference_body[:, 2]),
            ):
                trace.setdefault(key, []).append(np.copy(val))
        out.mtq_max = max(out.mtq_max, float(np.max(np.abs(m))))
        out.current_max = max(out.current_max, float(np.max(np.abs(cur))))
        n_sat += int(sat)
        n_steps += 1
        if tr.time_s >= next_log - 1e-9:
            out.times.append(tr.time_s)
            out.error_deg.append(err)
            if verbose:
                print(
                    f"t={tr.time_s:7.1f}s err={err:8.4f}deg corner={corner:.4f}m m={np.round(m, 1)} "
                    f"I={cur[0]:+.3f}A sat={sat} spin={tr.hub_angular_velocity_body[2]:.4f} "
                    f"wall={time.time() - t0:.0f}s",
                    flush=True,
                )
            next_log += log_every_s
        plant.advance(control_dt_s, ActuatorInput(mtq_dipole_body=m, loop_currents=cur))
    tr = plant.truth()
    if mode == "nominal":
        err = float(
            np.degrees(
                np.arccos(
                    np.clip(-tr.spin_axis_eci @ tr.position_eci / np.linalg.norm(tr.position_eci), -1, 1)
                )
            )
        )
    else:
        h = np.cross(tr.position_eci, tr.velocity_eci)
        err = float(np.degrees(np.arccos(np.clip(tr.spin_axis_eci @ h / np.linalg.norm(h), -1, 1))))
    out.times.append(tr.time_s)
    out.error_deg.append(err)
    out.error_max_deg = max(out.error_max_deg, err)
    out.saturated_fraction = n_sat / max(n_steps, 1)
    out.wall_s = time.time() - t0
    if verbose:
        print(
            f"FINAL t={tr.time_s:.1f}s err={err:.4f}deg max_err={out.error_max_deg:.4f} "
            f"corner_max={out.corner_max_m:.4f}m mtq_max={out.mtq_max:.1f} I_max={out.current_max:.3f} "
            f"sat_frac={out.saturated_fraction:.2f} spin={tr.hub_angular_velocity_body[2]:.4f} "
            f"wall={out.wall_s:.0f}s",
            flush=True,
        )
    _ = Q
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["maneuver", "nominal"])
    ap.add_argument("--duration", type=float, default=3600.0)
    ap.add_argument("--dt", type=float, default=0.5)
    ap.add_argument("--unlimited", action="store_true")
    ap.add_argument("--log-every", type=float, default=100.0)
    ap.add_argument("--formulation", choices=["reference", "leapfrog", "scaled_inplane"], default="reference")
    ap.add_argument("--acs-yaml", action="store_true", help="start from acs.yaml's control block and limits")
    ap.add_argument("--set", default=None, help="JSON control-parameter fragment merged on top")
    ap.add_argument("--trace", default=None, help="save a per-step trace to this .npz file")
    ap.add_argument("--inclination", type=float, default=0.0, help="nominal: orbit inclination, deg")
    a = ap.parse_args(argv)
    tr: dict[str, list[Any]] | None = {} if a.trace else None
    run(
        a.mode,
        a.duration,
        a.dt,
        a.unlimited,
        a.log_every,
        params=json.loads(a.set) if a.set else None,
        formulation=a.formulation,
        acs_yaml=a.acs_yaml,
        trace=tr,
        inclination_deg=a.inclination,
    )
    if a.trace and tr is not None:
        np.savez_compressed(a.trace, **{k: np.asarray(v) for k, v in tr.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
