"""Façade: the mode -> law map of the three ACS control modes on top of the thesis laws (docs/control.md).

    ctl = Controllers(params, model)   # params: the `control` fragment dict (or None); model: the
                                       # flight configuration's model blocks, or a vehicle.yaml path
    est = ctl.estimate(q, rate, r, v, camera_disp, t, target_eci=None)   # None target -> nadir
    inp = ControlInput(q, rate, b_body, r, v, t, modal_estimate=est, target_spin_axis_eci=target_eci)
    cmd = ctl.command(MANEUVER, inp)      # mode: membrane_sil.commands SAFE | NOMINAL | MANEUVER
    cmd.mtq_dipole_body_am2, cmd.loop_currents_a, cmd.saturated, cmd.diagnostics

`ctl.laws` maps every mode of membrane_sil.commands to its `ControlLaw` (law.py, laws.py); `command`
resets every law's state when the mode changes, then runs the mode's law.
q: body -> eci (x, y, z, w); rate: body rad/s; b_body: measured field, T, body axes; r, v: eci m, m/s;
est: `ModalEstimate` (or None: estimated by the law from attitude only); target_eci: unit spin-axis target
(MANEUVER: None = orbit normal; NOMINAL: always nadir; SAFE: unused).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.control import model_cache
from acs_node.control.allocation import ActuatorLimits
from acs_node.control.config import DEFAULT_VEHICLE_YAML, load_control_params
from acs_node.control.feedforward import (
    THESIS_AXIAL_DIPOLE_A_M2,
    EarthPointingFeedForward,
    FieldAt,
    SplitAnalysis,
)
from acs_node.control.law import ControlCommand, ControlInput, ControlLaw
from acs_node.control.laws import EarthPointingLaw, SafeLaw, SpinAxisManeuverLaw, estimate_toward, nadir
from acs_node.control.membrane_model import MembraneModel
from acs_node.control.modal_estimate import ModalEstimate, ModalEstimator
from acs_node.control.pseudo_inverse_pid import PidGains, PseudoInversePID, SpinHold
from acs_node.control.safe import SafeController, SafeGains
from membrane_sil import membrane_layout
from membrane_sil.commands import MANEUVER, NOMINAL, SAFE

FloatArray = NDArray[np.float64]


def _merge(base: dict[str, Any], over: dict[str, Any] | None) -> dict[str, Any]:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for k, v in (over or {}).items():
        if k not in out:
            raise ValueError(f"unknown control parameter {k!r}")
        if isinstance(out[k], dict):
            if not isinstance(v, dict):
                raise ValueError(f"control parameter {k!r} must be a mapping")
            for kk in v:
                if kk not in out[k]:
                    raise ValueError(f"unknown control parameter {k}.{kk}")
            out[k].update(v)
        else:
            out[k] = v
    return out


def limits_from(cfg: dict[str, Any]) -> ActuatorLimits:
    return ActuatorLimits(
        mtq_dipole_am2=None if cfg["mtq_dipole_am2"] is None else float(cfg["mtq_dipole_am2"]),
        loop_current_a=None if cfg["loop_current_a"] is None else float(cfg["loop_current_a"]),
        strategy=str(cfg["strategy"]),
        rcond=float(cfg["rcond"]),
    )


def _spin_hold(cfg: dict[str, Any]) -> SpinHold:
    hold = SpinHold(
        float(cfg["spin_hold_gain_per_s"]), float(cfg["spin_hold_weight"]), float(cfg["spin_hold_band_radps"])
    )
    if not (hold.gain_per_s >= 0 and hold.weight > 0 and hold.band_radps >= 0):
        raise ValueError(
            "control spin hold: spin_hold_gain_per_s and spin_hold_band_radps must be >= 0 and "
            f"spin_hold_weight > 0, got {hold}"
        )
    return hold


def _gains(cfg: dict[str, Any], n: int) -> PidGains:
    g = PidGains.thesis(n)
    for name in ("kp", "kd", "ki"):
        if cfg.get(name) is not None:
            setattr(g, name, np.asarray(cfg[name], dtype=float).reshape(n))
    s = float(cfg.get("gain_scale", 1.0))
    g.kp, g.kd, g.ki = g.kp * s, g.kd * s, g.ki * s
    return g


class Controllers:
    def __init__(
        self,
        params: dict[str, Any] | None = None,
        model: dict[str, Any] | str | Path | None = None,
        axial_dipole_a_m2: float = THESIS_AXIAL_DIPOLE_A_M2,
        field_eci: FieldAt | None = None,
    ) -> None:
        """`axial_dipole_a_m2`: the on-board field model's signed axial dipole (the feed-forward's B0);
        `field_eci`: the on-board field model when it is not an aligned dipole (feedforward.py)."""
        self.cfg = _merge(load_control_params(), params)  # acs.yaml's control block: the one set of defaults
        self.model = (
            MembraneModel.from_params(model)
            if isinstance(model, dict)
            else MembraneModel.from_yaml(model or DEFAULT_VEHICLE_YAML)
        )
        n = int(self.cfg["n_modes"])
        self.limits = limits_from(self.cfg["limits"])
        self.n_loops = len(self.model.loops)
        mode = str(self.cfg["current_mode"])
        self.pid = {
            m: PseudoInversePID(self.model, _gains(self.cfg[m], n), mode, _spin_hold(self.cfg[m]))
            for m in ("maneuver", "nominal")
        }
        est = self.cfg["estimator"]
        idx = est["camera_indices"]
        self.camera_indices = (
            membrane_layout.edge_indices() if idx is None else np.asarray(idx, dtype=np.int64)
        )
        nom = self.cfg["nominal"]
        self.split: SplitAnalysis | None = None
        if nom["loop_share"] is not None:
            share = float(nom["loop_share"])
        elif nom["feedforward_split"] == "thesis":
            share = 1.0
        elif nom["feedforward_split"] == "vibration_free":
            # feedforward.vibration_free_loop_share, from the start-up cache when it holds it
            self.split = model_cache.loop_share(self.model, self.camera_indices)
            share = self.split.loop_share
        else:
            raise ValueError(
                "control.nominal.feedforward_split must be thesis | vibration_free, "
                f"got {nom['feedforward_split']!r}"
            )
        self.ff = EarthPointingFeedForward(
            self.model, loop_share=share, axial_dipole_a_m2=axial_dipole_a_m2, field_eci=field_eci
        )
        self.safe_ctl = SafeController(
            self.model.inertia_transverse,
            self.model.inertia_spin,
            self.model.spin_rate,
            SafeGains(**self.cfg["safe"]),
        )
        self.estimator = ModalEstimator(
            self.model, n, self.camera_indices, float(est["attitude_weight_m"]), float(est["rate_filter_s"])
        )
        self.laws: dict[int, ControlLaw] = {
            SAFE: SafeLaw(self.safe_ctl, self.limits, self.n_loops),
            NOMINAL: EarthPointingLaw(
                self.pid["nominal"],
                self.ff,
                self.estimator,
                self.limits,
                self.n_loops,
                use_feedforward=bool(nom["feedforward"]),
                use_feedback=bool(nom["feedback"]),
            ),
            MANEUVER: SpinAxisManeuverLaw(self.pid["maneuver"], self.estimator, self.limits, self.n_loops),
        }
        self._last_mode: int | None = None

    # ------------------------------------------------------------------ modes
    def law(self, mode: int) -> ControlLaw:
        """The law of `mode` (membrane_sil.commands SAFE | NOMINAL | MANEUVER)."""
        try:
            return self.laws[mode]
        except KeyError:
            raise ValueError(f"no control law for mode {mode!r}") from None

    def command(self, mode: int, inp: ControlInput) -> ControlCommand:
        """Run `mode`'s law; on a mode change every law's state (PID integrals, ...) is reset first."""
        law = self.law(mode)
        if mode != self._last_mode:
            for each in self.laws.values():
                each.reset()
            self._last_mode = mode
        return law.command(inp)

    @staticmethod
    def nadir(r_eci: ArrayLike) -> FloatArray:
        return nadir(r_eci)

    def estimate(
        self,
        q_body_eci: ArrayLike,
        rate_body: ArrayLike,
        r_eci: ArrayLike,
        v_eci: ArrayLike,
        camera_displacement_body: ArrayLike | None,
        time_s: float,
        target_eci: ArrayLike | None = None,
    ) -> ModalEstimate:
        """Modal estimate relative to `target_eci` (None: nadir, rotating at the orbit rate)."""
        return estimate_toward(
            self.estimator, q_body_eci, rate_body, r_eci, v_eci, camera_displacement_body, time_s, target_eci
        )
