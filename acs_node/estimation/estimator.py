"""`AttitudeEstimator`: the façade flight_software.py calls every control step (ROS-free).

    est = AttitudeEstimator(params)           # params: the `estimator` mapping (estimator_fragment.yaml)
    est.gyro(t_ns, rate_body)                 # every gyro sample
    est.star_tracker(t_ns, q_xyzw, valid, sigma_xyz)
    est.magnetometer(t_ns, b_body);  est.gps(t_ns, r_eci, v_eci, fix);  est.sun_sensor(t_ns, d, valid)
    est.valid, est.attitude_eci, est.rate_body, est.gyro_bias, est.covariance, est.last_nis, ...

**Frames of the outputs.** The filter estimates the star tracker's frame (the only attitude reference);
the tracker-to-body alignment residual δ (`star_tracker_alignment_sigma_rad`, constant, unobservable) is
not estimated but considered: `covariance` (published) = `tracker_frame_covariance` + G σ_a² I Gᵀ.
Internal decisions (gates, NIS monitors, magnetometer calibration) use the filter's own covariance.

**Late measurements (latency).** Measurements carry their measurement stamp and arrive up to the sensor
latency later (star tracker 0.25 s). The façade keeps every input event of the last `history_s` seconds in
time order, each with the filter state (q̂, b̂, P, time, held rate) from just before it. An event whose
stamp is older than the newest one is inserted at its place; the filter is restored to the state before
the event that now follows it and all later events are re-applied (exact retrodiction: the result is the
same as if every measurement had arrived on time). Order at equal stamps: gyro, measurements, reset.
A measurement between two gyro samples is reached with the rate of the next gyro sample (the gyro gives
the mean rate over its interval) or, if it has not arrived yet, the last rate (zero-order hold).

**Initialisation and reset.** The first valid star-tracker quaternion initialises q̂ (P_att from its
sigma, b̂ and P_bias from the parameters). The `NisMonitor`s (star tracker, magnetometer) trip on a
windowed-NIS excess or a run of gated-out measurements: the filter is then marked diverged (invalid),
`reset_count` grows and the next valid star-tracker quaternion re-initialises it (bias kept, covariance
re-initialised). Divergence is only declared while the tracker is in use: a returning tracker (no accepted
update for `star_tracker_timeout_s`) whose gated-out solutions agree with each other re-initialises the
attitude instead (`reacquire` event, `reacquisitions`, `events`). TRIAD from magnetometer + sun sensor is
not implemented (no on-board sun ephemeris yet).

**Gyro timing and magnetometer.** `gyro_sample_timing: instantaneous` propagates with the trapezoid of two
samples; the magnetometer is calibrated (`MagCalibration`) while the tracker is active and used, corrected,
only while it is not (docs/estimator.md).
"""

from __future__ import annotations

import bisect
import math
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acs_node.estimation.divergence import NisMonitor, chi2_quantile
from acs_node.estimation.field_model import onboard_field_model
from acs_node.estimation.mag_calibration import MagCalibration
from acs_node.estimation.mekf import Mekf, quat_exp, quat_mul, skew
from acs_node.estimation.orbit import OrbitKnowledge

FloatArray = NDArray[np.float64]
ACS_PARAMS = Path(__file__).resolve().parents[1] / "params" / "acs.yaml"
_PRIORITY = {"gyro": 0, "star_tracker": 1, "magnetometer": 1, "reset": 2, "reacquire": 2}


def default_params() -> dict[str, Any]:
    """The `estimator` block of acs_node/params/acs.yaml."""
    import yaml

    from acs_node.vehicle import load_vehicle

    with ACS_PARAMS.open() as f:
        params = dict(yaml.safe_load(f)["acs_node"]["ros__parameters"]["estimator"])
    # the tracker alignment's stated calibration sigma is vehicle knowledge (acs_node/params/vehicle.yaml)
    params["star_tracker_alignment_sigma_rad"] = load_vehicle()["star_tracker"]["alignment_sigma_rad"]
    return params


@dataclass
class _Snapshot:
    initialised: bool
    t_ns: int
    q: FloatArray
    b: FloatArray
    P: FloatArray
    rate: FloatArray
    rate_ns: int | None
    k: FloatArray


@dataclass
class _Event:
    key: tuple[int, int, int]
    kind: str
    payload: tuple[Any, ...]
    before: _Snapshot | None = field(default=None, repr=False)


class AttitudeEstimator:
    def __init__(self, params: dict[str, Any] | None = None, epoch_utc: str = "2026-03-20T12:00:00") -> None:
        """`epoch_utc`: UTC of on-board time 0 (the IGRF model's Earth rotation and coefficients)."""
        self.last_field_reference: tuple[int, FloatArray] | None = None  # (stamp, on-board B_eci)
        p = default_params() | dict(params or {})
        self.params = p
        self.filter = Mekf(float(p["gyro_arw_rad_rts"]), float(p["gyro_rrw_rad_s15"]))
        self.field = onboard_field_model(
            str(p["field_model"]),
            float(p["field_dipole_moment_a_m2"]),
            epoch_utc,
            int(p["field_igrf_max_degree"]),
        )
        self.orbit = OrbitKnowledge(
            float(p["orbit_mu_m3ps2"]),
            float(p["orbit_step_s"]),
            float(p["orbit_max_age_s"]),
            float(p["gps_gate_m"]),
            float(p["gps_gate_velocity_mps"]),
            float(p["gps_gate_accel_mps2"]),
            int(p["gps_max_rejections"]),
        )
        self.mag_magnitude_gate_t = float(p["magnetometer_magnitude_gate_t"])
        self.magnetometer_rejections = 0
        self.magnetometer_rejection = ""  # why the newest sample was rejected ("" if it was not)
        self.mag_cal = MagCalibration(
            str(p["mag_calibration"]),
            float(p["mag_cal_prior_linear_sigma"]),
            float(p["mag_cal_prior_bias_sigma_t"]),
            float(p["mag_cal_noise_t"]),
            float(p["mag_cal_bias_random_walk_t_rts"]),
            float(p["mag_cal_max_attitude_sigma_rad"]),
        )
        self.mag_cal_inflation = float(p["mag_cal_error_inflation"])
        win_p, rej = float(p["nis_window_probability"]), int(p["nis_max_rejections"])
        self.monitors = {
            "star_tracker": NisMonitor(3, int(p["nis_window_star_tracker"]), win_p, rej),
            "magnetometer": NisMonitor(3, int(p["nis_window_magnetometer"]), win_p, rej),
        }
        self.gates = {
            "star_tracker": float(p["gate_nis_star_tracker"]),
            "magnetometer": float(p["gate_nis_magnetometer"]),
        }
        self.use_magnetometer = bool(p["use_magnetometer"])
        backup = bool(p["magnetometer_backup_only"])
        self.st_timeout_ns = round(1e9 * float(p["star_tracker_timeout_s"]))
        self.mag_backup_ns = self.st_timeout_ns if backup else -1
        timing = str(p["gyro_sample_timing"])
        if timing not in ("instantaneous", "interval_mean"):
            raise ValueError(
                f"estimator.gyro_sample_timing must be instantaneous or interval_mean, got {timing!r}"
            )
        self.gyro_instantaneous = timing == "instantaneous"
        self._last_st_ns: int | None = None
        self.mag_sigma = float(p["magnetometer_sigma_t"])
        self.st_scale = float(p["star_tracker_sigma_scale"])
        sigma_a = np.asarray(p["star_tracker_alignment_sigma_rad"], dtype=float) * np.ones(3)
        self.alignment_variance = np.diag(sigma_a**2)  # per body axis, from the flight configuration
        self.history_ns = round(1e9 * float(p["history_s"]))
        self.reacq_n = int(p["reacquisition_samples"])
        self.reacq_bound = chi2_quantile(float(p["reacquisition_probability"]), 3 * (self.reacq_n - 1))
        self.reacq_max_ns = round(1e9 * float(p["reacquisition_max_s"]))
        self.b0 = np.array(p["initial_bias_radps"], dtype=float)
        self.sigma_b0 = float(p["initial_bias_sigma_radps"])
        self.sigma_k0 = float(p["gyro_spin_coefficient_sigma"])
        self.sigma_att0_floor = float(p["initial_attitude_sigma_floor_rad"])
        # filter-level state (restored on replay)
        self._initialised = False
        self._t_ns = 0
        self._rate = np.zeros(3)
        self._rate_ns: int | None = None  # stamp of the last gyro sample (None: none yet)
        # bookkeeping (first application only)
        self._events: list[_Event] = []
        self._keys: list[tuple[int, int, int]] = []
        self._seq = 0
        self._replaying = False
        self.last_nis: dict[str, float] = {}
        self.nis_log: deque[tuple[int, str, float, bool]] = deque(maxlen=int(p["nis_log_length"]))
        self.reset_count = 0
        self._pending_reset: int | None = None
        self._pending_reacq: tuple[int, FloatArray, FloatArray] | None = None
        # re-acquisition after a tracker outage: start stamp and the rejected solutions (t, r_k, σ_k)
        self._reacq: tuple[int, list[tuple[int, FloatArray, FloatArray]]] | None = None
        self._last_st_sigma = np.ones(3)
        self.reacquisitions = 0
        self.events: deque[tuple[int, str]] = deque(maxlen=100)
        self.dropped_late = 0
        self.sun_body: tuple[int, FloatArray] | None = None
        self._bias_kept: FloatArray | None = None
        self._k_kept: FloatArray | None = None

    # ---- outputs ----------------------------------------------------------------------------------
    @property
    def valid(self) -> bool:
        return self._initialised

    @property
    def diverged(self) -> bool:
        """A divergence was detected and the filter waits for the next valid star-tracker quaternion."""
        return self.reset_count > 0 and not self._initialised

    @property
    def time_ns(self) -> int:
        return self._t_ns

    @property
    def attitude_eci(self) -> FloatArray:
        """q̂ (x, y, z, w), body -> eci."""
        return self.filter.q.copy()

    @property
    def rate_body(self) -> FloatArray:
        """Bias-corrected rate of the last gyro sample (rad/s, body)."""
        return self._rate - self.filter.rate_error(self._rate)

    @property
    def gyro_bias(self) -> FloatArray:
        """Effective gyro bias at the last sample's rate, b̂ + k̂ u_z (rad/s, body)."""
        return self.filter.rate_error(self._rate)

    @property
    def spin_rate_coefficient(self) -> FloatArray:
        """k̂: gyro rate error per rad/s of body-z rate (scale factor + misalignment column), body."""
        return self.filter.k.copy()

    @property
    def covariance(self) -> FloatArray:
        """Published 6×6 covariance of [δθ (rad, body), effective bias error (rad/s, body)] against the
        hub's body frame: the filter's own (tracker frame) plus the consider term G Σ_a Gᵀ of the
        unobservable tracker alignment δ ~ N(0, σ_a² I), G = [−I; [ω̂×]] (docs/estimator.md)."""
        return self.tracker_frame_covariance + self.alignment_covariance

    @property
    def tracker_frame_covariance(self) -> FloatArray:
        """The filter's own 6×6 covariance: errors of the tracker frame (the frame it estimates)."""
        return self.filter.effective_bias_covariance(self._rate)

    @property
    def alignment_covariance(self) -> FloatArray:
        """G Σ_a Gᵀ: the tracker alignment δ moves the body attitude by −δ and the body-frame rate error
        by [ω̂×] δ (the filter's bias absorbs the tracker-frame rate, R(δ)ᵀ ω = ω + ω × δ)."""
        G = np.vstack([-np.eye(3), skew(self.rate_body)])
        out: FloatArray = G @ self.alignment_variance @ G.T
        return out

    @property
    def full_covariance(self) -> FloatArray:
        """9×9 covariance of the filter state [δθ, δb, δk]."""
        return self.filter.P.copy()

    @property
    def magnetometer_bias(self) -> FloatArray:
        return self.mag_cal.bias.copy()

    def orbit_position_velocity(self, t_ns: int) -> tuple[FloatArray, FloatArray] | None:
        return self.orbit.position_velocity(t_ns)

    # ---- inputs -----------------------------------------------------------------------------------
    def gyro(self, t_ns: int, rate_body: ArrayLike) -> None:
        w = np.array(rate_body, dtype=float)
        if w.shape == (3,) and np.all(np.isfinite(w)):
            self._submit(int(t_ns), "gyro", (w,))

    def star_tracker(self, t_ns: int, q_xyzw: ArrayLike, valid: bool, sigma_xyz: ArrayLike) -> None:
        if not valid:
            return
        q = np.array(q_xyzw, dtype=float)
        s = self.st_scale * np.array(sigma_xyz, dtype=float)
        n = float(np.linalg.norm(q)) if q.shape == (4,) else 0.0
        if not (math.isfinite(n) and n > 0.5 and s.shape == (3,) and np.all(s > 0) and np.all(s < 1.0)):
            return
        self._submit(int(t_ns), "star_tracker", (q / n, s))

    def magnetometer(self, t_ns: int, b_body: ArrayLike) -> None:
        b = np.array(b_body, dtype=float)
        if not self.use_magnetometer or b.shape != (3,) or not np.all(np.isfinite(b)):
            return
        rv = self.orbit.position_velocity(int(t_ns))
        if rv is None:
            return
        b_ref = self.field.field_eci(rv[0], t_ns * 1e-9)
        self.last_field_reference = (int(t_ns), b_ref)  # FDIR's attitude check reuses it
        # field-magnitude check, attitude-free: |b| against the model's |B| at the known position
        b_norm, ref_norm = float(np.linalg.norm(b)), float(np.linalg.norm(b_ref))
        self.magnetometer_rejection = ""
        if 0.0 < self.mag_magnitude_gate_t < abs(b_norm - ref_norm):
            self.magnetometer_rejections += 1
            self.magnetometer_rejection = (
                f"sample rejected: |B| {b_norm:.3g} T, the model {ref_norm:.3g} T "
                f"(gate {self.mag_magnitude_gate_t:.2g} T)"
            )
            return
        b_pred = self.filter.predicted_body(b_ref)
        if self.valid and self.tracker_active(int(t_ns)):  # learn only on star-tracker attitude
            att_sigma = math.sqrt(max(0.0, float(np.trace(self.filter.P[0:3, 0:3]))) / 3.0)
            self.mag_cal.learn(int(t_ns), b, b_pred, att_sigma)
        else:
            self.mag_cal.hold()
        if self._last_st_ns is not None and t_ns - self._last_st_ns <= self.mag_backup_ns:
            return  # star tracker active: magnetometer only calibrates (see docs/estimator.md)
        var = self.mag_sigma**2 + self.mag_cal_inflation * self.mag_cal.error_variance(b_pred)
        self._submit(int(t_ns), "magnetometer", (self.mag_cal.correct(b), b_ref, math.sqrt(var)))

    def tracker_active(self, t_ns: int) -> bool:
        """An accepted star-tracker update within `star_tracker_timeout_s` before t."""
        return self._last_st_ns is not None and t_ns - self._last_st_ns <= self.st_timeout_ns

    def gps(self, t_ns: int, r_eci: ArrayLike, v_eci: ArrayLike, fix: bool) -> None:
        self.orbit.gps(int(t_ns), r_eci, v_eci, bool(fix))

    def sun_sensor(self, t_ns: int, dir_body: ArrayLike, valid: bool) -> None:
        """Held for a future TRIAD re-initialisation (not used by the filter yet)."""
        if valid:
            self.sun_body = (int(t_ns), np.array(dir_body, dtype=float))

    # ---- event buffer -----------------------------------------------------------------------------
    def _snapshot(self) -> _Snapshot:
        f = self.filter
        return _Snapshot(
            self._initialised,
            self._t_ns,
            f.q.copy(),
            f.b.copy(),
            f.P.copy(),
            self._rate.copy(),
            self._rate_ns,
            f.k.copy(),
        )

    def _restore(self, s: _Snapshot) -> None:
        self._initialised, self._t_ns = s.initialised, s.t_ns
        self.filter.restore((s.q, s.b, s.P, s.k))
        self._rate, self._rate_ns = s.rate.copy(), s.rate_ns

    def _submit(self, t_ns: int, kind: str, payload: tuple[Any, ...]) -> None:
        self._seq += 1
        ev = _Event((t_ns, _PRIORITY[kind], self._seq), kind, payload)
        pos = bisect.bisect_right(self._keys, ev.key)
        if pos < len(self._events):
            first = self._events[pos].before
            assert first is not None
            if first.t_ns > t_ns and first.initialised:
                self.dropped_late += 1  # older than the history
                return
            self._restore(first)
        ev.before = self._snapshot()
        self._events.insert(pos, ev)
        self._keys.insert(pos, ev.key)
        self._apply(pos, new=True)
        for i in range(pos + 1, len(self._events)):
            self._events[i].before = self._snapshot()
            self._apply(i, new=False)
        if self._pending_reset is not None:
            t_reset, self._pending_reset = self._pending_reset, None
            self._submit(t_reset, "reset", ())
            return
        if self._pending_reacq is not None:
            t_re, q_re, p_re = self._pending_reacq
            self._pending_reacq = None
            self._submit(t_re, "reacquire", (q_re, p_re))
            return
        self._prune()

    def _prune(self) -> None:
        newest = self._keys[-1][0]
        n = bisect.bisect_left(self._keys, (newest - self.history_ns, -1, -1))
        if n > 0:
            del self._events[:n]
            del self._keys[:n]

    def _interval_rate(self, u_next: FloatArray) -> FloatArray:
        """Measured rate held from the last gyro sample to the next one (u_next, its output).

        interval_mean: the sample is the mean rate over its interval, so u_next itself.
        instantaneous: the sample is the rate at its stamp; the interval mean to second order is the
        trapezoid ½(u_prev + u_next) (a held end-of-interval rate lags by Δt/2: see docs/estimator.md).
        """
        if self.gyro_instantaneous and self._rate_ns is not None:
            return 0.5 * (self._rate + u_next)
        return u_next

    def _next_rate(self, i: int) -> FloatArray:
        for ev in self._events[i + 1 :]:
            if ev.kind == "gyro":
                return self._interval_rate(ev.payload[0])
        return self._rate

    def _advance_to(self, t_ns: int, rate: FloatArray) -> None:
        if t_ns > self._t_ns:
            self.filter.propagate(rate, 1e-9 * (t_ns - self._t_ns))
            self._t_ns = t_ns

    def _apply(self, i: int, new: bool) -> None:
        ev = self._events[i]
        t = ev.key[0]
        if ev.kind == "gyro":
            if self._initialised:
                self._advance_to(t, self._interval_rate(ev.payload[0]))
            self._t_ns = max(self._t_ns, t)
            self._rate, self._rate_ns = ev.payload[0], t
            return
        if ev.kind == "reset":
            self._initialised = False
            return
        if ev.kind == "reacquire":
            if self._initialised:
                self._advance_to(t, self._next_rate(i))
                self.filter.reinitialise_attitude(ev.payload[0], ev.payload[1])
            return
        if ev.kind == "star_tracker" and not self._initialised:
            self._initialise(t, ev.payload[0], ev.payload[1], new)
            return
        if not self._initialised:
            return
        self._advance_to(t, self._next_rate(i))
        if ev.kind == "star_tracker":
            nis, ok = self.filter.update_attitude(ev.payload[0], ev.payload[1], self.gates["star_tracker"])
            self._last_st_sigma = ev.payload[1]
        else:
            nis, ok = self.filter.update_vector(
                ev.payload[0], ev.payload[1], ev.payload[2], self.gates["magnetometer"]
            )
        if new:
            self._record(t, ev.kind, nis, ok)

    def _initialise(self, t_ns: int, q: FloatArray, sigma: FloatArray, new: bool) -> None:
        s = np.maximum(sigma, self.sigma_att0_floor)
        P = np.diag(np.concatenate([s**2, np.full(3, self.sigma_b0**2), np.full(3, self.sigma_k0**2)]))
        b = self.b0 if self._bias_kept is None else self._bias_kept
        self.filter.initialise(q, b, P, np.zeros(3) if self._k_kept is None else self._k_kept)
        self._initialised = True
        self._t_ns = t_ns
        if new:
            for m in self.monitors.values():
                m.clear()

    def _record(self, t_ns: int, kind: str, nis: float, ok: bool) -> None:
        if kind == "star_tracker" and ok:
            self._last_st_ns = t_ns if self._last_st_ns is None else max(t_ns, self._last_st_ns)
            self._reacq = None
        self.last_nis[kind] = nis
        self.nis_log.append((t_ns, kind, nis, ok))
        if kind == "star_tracker" and not ok and self._reacquiring(t_ns):
            return  # returning tracker, not yet in agreement with the filter: not a divergence
        if self.monitors[kind].add(nis, ok) and self._pending_reset is None:
            self.reset_count += 1
            self._bias_kept, self._k_kept = self._kept_calibration(t_ns)
            for m in self.monitors.values():
                m.clear()
            self._pending_reset = t_ns
            self._last_st_ns = None
            self._reacq = None
            self.events.append((t_ns, "estimator diverged: reset, waiting for the star tracker"))

    def _kept_calibration(self, t_ns: int) -> tuple[FloatArray | None, FloatArray | None]:
        """The gyro bias and spin coefficient a reset keeps (`reset_keeps_bias`), or (None, None): the
        prior. An estimate farther than `reset_calibration_gate_sigma` prior sigmas from the prior on any
        element is not kept: a diverging filter learns rate errors that are not the gyro's (a tracker
        frame error of angle a about an axis ⟂ spin looks like a rate error of a·|ω|, 1.7e-2 rad/s for
        10° at 0.1 rad/s, 85 prior sigmas) and would carry them into every later re-initialisation."""
        if not bool(self.params["reset_keeps_bias"]):
            return None, None
        b, k = self.filter.b.copy(), self.filter.k.copy()
        gate = float(self.params["reset_calibration_gate_sigma"])
        far_b = float(np.max(np.abs(b - self.b0))) / self.sigma_b0 if self.sigma_b0 > 0 else 0.0
        far_k = float(np.max(np.abs(k))) / self.sigma_k0 if self.sigma_k0 > 0 else 0.0
        if gate > 0 and max(far_b, far_k) > gate:
            self.events.append(
                (t_ns, f"gyro calibration estimate {max(far_b, far_k):.0f} prior sigmas off: not kept")
            )
            return None, None
        return b, k

    def _reacquiring(self, t_ns: int) -> bool:
        """A gated-out tracker solution after an outage (docs/estimator.md, re-acquisition).

        The run of rejections is a re-acquisition when it began with no accepted tracker update for more
        than `star_tracker_timeout_s`. Its solutions, each q̂ ⊗ exp(r_k) with r_k the residual against the
        gyro-propagated estimate, are collected; once the last `reacquisition_samples` agree with each
        other (Σ (r_k − r̄)ᵀ R_k⁻¹ (r_k − r̄) below the chi2(3(N−1)) quantile, r̄ the weighted mean), the
        attitude is re-initialised at the newest stamp: q̂ ⊗ exp(r̄), P_att = (Σ R_k⁻¹)⁻¹ (floored), bias
        kept. A re-acquisition lasting more than `reacquisition_max_s` falls back to the divergence
        monitor (False).
        """
        if self._reacq is None:
            if self._last_st_ns is not None and t_ns - self._last_st_ns <= self.st_timeout_ns:
                return False  # the tracker was in use: a divergence candidate
            self._reacq = (t_ns, [])
        start, buf = self._reacq
        if t_ns - start > self.reacq_max_ns:
            self._reacq = None
            self.events.append((t_ns, "star-tracker re-acquisition failed: solutions inconsistent"))
            return False
        buf.append((t_ns, self.filter.last_residual.copy(), self._last_st_sigma))
        del buf[: -self.reacq_n]
        if len(buf) < self.reacq_n or self._pending_reacq is not None:
            return True
        r_arr = np.array([r for _, r, _ in buf])
        w_arr = np.array([1.0 / np.asarray(s, dtype=float) ** 2 for _, _, s in buf])
        info = w_arr.sum(axis=0)
        mean = (w_arr * r_arr).sum(axis=0) / info
        spread = float(((r_arr - mean) ** 2 * w_arr).sum())
        if spread > self.reacq_bound:
            return True
        s0 = np.maximum(np.sqrt(1.0 / info), self.sigma_att0_floor)
        self._pending_reacq = (t_ns, quat_mul(self.filter.q, quat_exp(mean)), np.diag(s0**2))
        self.reacquisitions += 1
        self._reacq = None
        self._last_st_ns = t_ns
        for m in self.monitors.values():
            m.clear()
        ang = float(np.linalg.norm(mean)) * 180.0 / math.pi * 3600.0
        self.events.append(
            (t_ns, f"star tracker re-acquired: attitude re-initialised ({ang:.0f} arcsec step)")
        )
        return True

    @property
    def last_event(self) -> str:
        return self.events[-1][1] if self.events else ""
