"""Star tracker (VECTRONIC VST-41M): attitude quaternion with rate smear, rate limit and exclusion cones.

Sensor frame: z_s = boresight (parameter, body axes), R_bs = shortest rotation body z -> boresight
(`errors.frame_from_boresight`). Measurement (rotation vectors in body axes, q ⊗ exp(δθ) = small body
rotation):

    q_m = q_bi ⊗ exp(θ_mis) ⊗ exp(R_bs δθ_s),   δθ_s ~ N(0, diag(σ_x², σ_y², σ_z²) g(ω)²)

θ_mis: the residual mounting misalignment, constant over a run (the tracker's attitude bias; scale factor
does not apply to an attitude): `misalignment_rad` + `misalignment_std_rad` · N(0, I₃), drawn once at
construction from the tracker's seeded generator (same seed, same θ_mis). The flight software cannot see
it (one attitude sensor) and carries its calibration sigma as a consider covariance (docs/estimator.md).
σ_x = σ_y = cross-boresight NEA, σ_z = about-boresight NEA.

**Smear (rate-dependent noise).** During an exposure, star images move on the focal plane at
v = √(ω_sx² + ω_sy² + (r̄ ω_sz)²) (rad/s on the sky; r̄ = rms angular radius of the stars from the
boresight, so the roll rate moves them by r̄ ω_sz). Centroid noise grows with the streak length compared
with the image (PSF) size: g(ω) = √(1 + (v/v_s)²), with v_s = PSF width / exposure time
(`smear_rate_radps`). The claimed `sigma` grows by the same factor.

**Validity.** valid = False if |ω| > `rate_limit_radps` (capture-rate limit), if the Sun is inside the
Sun exclusion cone (angle(boresight, Sun) < `sun_exclusion_rad`; not applied in eclipse, when the Earth
hides the Sun), if the Earth limb is inside the Earth cone (angle(boresight, nadir) − asin(R_E/|r|) <
`earth_exclusion_rad`), while 'off', and for `acquisition_time_s` after any of these ends (or after the
start): the tracker has to re-acquire (lost-in-space solution). An invalid sample publishes
orientation (0, 0, 0, 1) and sigma = π rad (no information).

Quantisation: each quaternion component to `quantization` (not re-normalised). Moon exclusion is not
modelled (no Moon in the truth).

value: {"orientation": (4,) x y z w body->eci, "valid": bool, "sigma": (3,) rad about body x, y, z}.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from membrane_sil import quaternion as Q
from membrane_sil.star_tracker_status import REASON_STATUS
from membrane_sil.star_tracker_status import StarTrackerStatus as Status
from sensors_node.models.base import FloatArray, SensorModel
from sensors_node.models.errors import frame_from_boresight, quantize
from sensors_node.types import TruthSample

MAX_RATE_HZ = 8.0  # VST-41M: 4 to 8 Hz


class StarTrackerModel(SensorModel):
    name = "star_tracker"
    has_validity = True

    def __init__(self, params: dict[str, Any], rng: np.random.Generator) -> None:
        super().__init__(params, rng)
        if self.rate_hz > MAX_RATE_HZ:
            raise ValueError(f"star_tracker.rate_hz must be <= {MAX_RATE_HZ} (VST-41M), got {self.rate_hz}")
        cross, roll = self.num("noise_std_rad"), self.num("noise_about_boresight_rad")
        self.sigma_s = np.array([cross, cross, roll])
        self.R_bs = frame_from_boresight(self.vec("boresight_body"))
        self.boresight = self.R_bs[:, 2]
        # this vehicle's residual mounting error: fixed part + a per-run draw (drawn first, always, so
        # the noise stream does not depend on misalignment_std_rad)
        draw = rng.standard_normal(3)
        self.theta_mis = self.vec("misalignment_rad") + self.num("misalignment_std_rad") * draw
        self.q_mis = Q.from_rotation_vector(self.theta_mis)
        self.rate_limit = self.num("rate_limit_radps")
        self.v_smear = self.num("smear_rate_radps")
        self.r_star = self.num("mean_star_radius_rad")
        self.sun_cone = self.num("sun_exclusion_rad")
        self.earth_cone = self.num("earth_exclusion_rad")
        self.earth_radius = self.num("earth_radius_m")
        self.acq_ns = round(1e9 * self.num("acquisition_time_s"))
        self.q = self.num("quantization")
        self.ok_since_ns: int | None = None
        self.last_reason = ""

    def smear_factor(self, omega_body: FloatArray) -> float:
        """g(ω) = √(1 + (v/v_s)²), v = star-image speed on the focal plane."""
        ws = self.R_bs.T @ omega_body
        v = math.sqrt(ws[0] ** 2 + ws[1] ** 2 + (self.r_star * ws[2]) ** 2)
        return math.sqrt(1.0 + (v / self.v_smear) ** 2) if self.v_smear > 0 else 1.0

    def blocked(self, truth: TruthSample) -> str:
        """Why no solution is possible now ('' if none): rate, sun or earth."""
        if float(np.linalg.norm(truth.hub_angular_velocity_body)) > self.rate_limit:
            return "rate"
        bore_eci = Q.rotate(truth.hub_attitude_eci, self.boresight)
        if not truth.in_eclipse:
            s = np.asarray(truth.sun_direction_eci, dtype=float)
            if _angle(bore_eci, s) < self.sun_cone:
                return "sun"
        r = np.asarray(truth.position_eci, dtype=float)
        rn = float(np.linalg.norm(r))
        if rn > self.earth_radius:
            limb = _angle(bore_eci, -r) - math.asin(self.earth_radius / rn)
            if limb < self.earth_cone:
                return "earth"
        return ""

    def measure(self, truth: TruthSample, dt_s: float) -> dict[str, Any]:
        z = self.rng.standard_normal(3)  # always drawn: the stream does not depend on validity
        g = self.smear_factor(truth.hub_angular_velocity_body)
        sig_s = self.sigma_s * g
        dtheta = self.R_bs @ (sig_s * self.noise_factor * z)
        q = Q.multiply(Q.multiply(truth.hub_attitude_eci, self.q_mis), Q.from_rotation_vector(dtheta))
        cov = self.R_bs @ np.diag(sig_s**2) @ self.R_bs.T
        reason = "off" if self.is_off else self.blocked(truth)
        self.last_reason = reason
        t = truth.time_ns
        if reason:
            self.ok_since_ns = None
        elif self.ok_since_ns is None:
            self.ok_since_ns = t
        valid = self.ok_since_ns is not None and t - self.ok_since_ns >= self.acq_ns
        if not valid:
            return self.invalid({"status": int(REASON_STATUS[reason] if reason else Status.ACQUIRING)})
        return {
            "orientation": quantize(q, self.q),
            "valid": True,
            "sigma": np.sqrt(np.diag(cov)),
            "status": int(Status.OK),
        }

    def invalid(self, value: dict[str, Any]) -> dict[str, Any]:
        status = int(value.get("status", Status.NO_OUTPUT))
        return {
            "orientation": np.array([0.0, 0.0, 0.0, 1.0]),
            "valid": False,
            "sigma": np.full(3, math.pi),
            "status": int(Status.NO_OUTPUT) if status == Status.OK else status,
        }

    def offset(self, value: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
        dq = Q.from_rotation_vector(np.asarray(params["value"], dtype=float))
        return value | {"orientation": Q.multiply(value["orientation"], dq)}


def _angle(a: FloatArray, b: FloatArray) -> float:
    c = float(a @ b) / (float(np.linalg.norm(a)) * float(np.linalg.norm(b)))
    return math.acos(max(-1.0, min(1.0, c)))
