"""Selectable plant formulations (`integrator.formulation` in membrane.yaml; docs/plant.md §10).

* ``reference``: the thesis model exactly as built by `geometry.build_geometry`, RK4 at
  `integrator.time_step_s` (5e-4 s, Table 4-1): four force evaluations per step.
* ``leapfrog`` (the default): the same model, unchanged, integrated by kick-drift-kick (velocity
  Verlet, `integrators.leapfrog_step`) at `integrator.leapfrog_time_step_s` (5e-4 s): ONE force
  evaluation per step. Why it is the right scheme here: the step of an explicit method on this
  model is set by the in-plane stiffness (omega_max = 3 019 rad/s, 3 095 with every element taut),
  i.e. by the stability bound on the imaginary axis, and per force evaluation leapfrog's bound
  (omega dt < 2) is 2.8 times RK4's (2.83 over four evaluations). It is second order, symplectic for
  the conservative part (no numerical damping of the spin or of the membrane), and it changes no
  constant of the model: the quasi-static in-plane stretching that the hub-driven Case 2 depends on
  is the thesis's. Velocity-dependent forces (dampers, the gyroscopic torque) are evaluated at the
  predicted end velocity, which keeps the step second order; the hub attitude is rotated exactly
  with the half-step body rate. It needs the structural dampers (refused without them,
  `parameters.LEAPFROG_MIN_DAMPING_RATIO`): undamped, the tension-only kink lets the symplectic step
  pump energy into the stiff in-plane modes (docs/plant.md §10.1).
* ``scaled_inplane``: the same particles, masses, hub, loads and slack/taut law, with the
  **in-plane axial stiffness** of every membrane line element and every wire element divided by
  s = `integrator.scaled_inplane_stiffness_divisor`, RK4 at `integrator.scaled_inplane_time_step_s`.
  Faster than leapfrog, but it changes the physics where large out-of-plane deflection needs
  in-plane stretching (Case 2 corner +55 %, Earth-pointing tilt mean +9 %, docs/plant.md §10).
  Kept for comparison and for quick studies; not validated as reference-equivalent.

What the scaling changes and keeps (force-strain curve of one element, F(delta), delta = l - l0):

* taut branch F = (k/s) delta: the same tension needs s times the (tiny) strain; the equilibrium
  tensions are fixed by statics (centrifugal load, relative stiffnesses unchanged);
* slack branch F = -k l_cr: the buckling load P_cr = k l_cr is kept, i.e. l_cr is multiplied by s;
* dampers follow the thesis's own rule (3-12), c = 2 zeta sqrt(k m_bar), on the scaled k: c / sqrt(s);
* every in-plane elastic frequency drops by sqrt(s) (3 019 -> 604 rad/s at s = 25), which moves the
  explicit RK4 limit from 9.6e-4 to ~4.8e-3 s.
"""

from __future__ import annotations

import dataclasses

from sim_node.plant.geometry import PlantGeometry
from sim_node.plant.parameters import PlantParameters

FORMULATIONS = ("reference", "leapfrog", "scaled_inplane")


def time_step_s(params: PlantParameters) -> float:
    """The fixed step of the selected formulation's integrator."""
    integ = params.integrator
    if integ.formulation == "scaled_inplane":
        return float(integ.scaled_inplane_time_step_s)
    if integ.formulation == "leapfrog":
        return float(integ.leapfrog_time_step_s)
    return float(integ.time_step_s)


def stiffness_divisor(params: PlantParameters) -> float:
    integ = params.integrator
    return float(integ.scaled_inplane_stiffness_divisor) if integ.formulation == "scaled_inplane" else 1.0


def apply_formulation(geometry: PlantGeometry, params: PlantParameters) -> PlantGeometry:
    """Return the geometry the kernels run on for `params.integrator.formulation`."""
    s = stiffness_divisor(params)
    if s == 1.0:
        return geometry
    return dataclasses.replace(
        geometry,
        element_stiffness_n_m=geometry.element_stiffness_n_m / s,
        element_buckling_length_m=geometry.element_buckling_length_m * s,  # keeps k l_cr
        element_damping_n_s_m=geometry.element_damping_n_s_m / s**0.5,  # (3-12) with k / s
        wire_stiffness_n_m=geometry.wire_stiffness_n_m / s,
    )
