"""Selectable plant formulations (`integrator.formulation` in membrane.yaml; docs/plant.md §10).

* ``reference``: the thesis model exactly as built by `geometry.build_geometry`, RK4 at
  `integrator.time_step_s` (5e-4 s, Table 4-1).
* ``scaled_inplane``: the same particles, masses, hub, loads and slack/taut law, with the
  **in-plane axial stiffness** of every membrane line element and every wire element divided by
  s = `integrator.scaled_inplane_stiffness_divisor`. RK4 at `integrator.scaled_inplane_time_step_s`.

What the scaling changes and keeps (force-strain curve of one element, F(δ) with δ = l - l0):

* taut branch F = (k/s) δ: the same tension needs s times the (tiny) strain. At the spinning
  equilibrium the strain is ~1e-7 (reference) and ~6e-6 (s = 36); the equilibrium tensions are
  fixed by statics (centrifugal load, relative stiffnesses unchanged), so they are the same;
* slack branch F = -k l_cr: the **buckling load** P_cr = k l_cr is kept, i.e. l_cr is multiplied
  by s. The force-strain curve is therefore the reference curve stretched by s along δ: the
  same taut/slack set at equilibrium, the same slack plateau force, a continuous kink;
* dampers follow the thesis's own rule (3-12), c = 2 zeta sqrt(k m_bar), applied to the scaled k:
  c / sqrt(s), so every in-plane mode keeps its damping ratio zeta = 0.02 (an alternative that kept
  c itself, i.e. zeta -> 0.1, matched the reference corner maximum worse in a 200 s Case 3 run:
  0.307 m against 0.3665 m, vs 0.3664 m for the zeta-preserving rule);
* wire bending joints, masses, hub, gravity, Lorentz force and the field are untouched;
* consequence: every in-plane elastic frequency drops by sqrt(s) (3 019 -> 604 rad/s for the
  stiffest one at s = 25), which moves the explicit RK4 limit from 9.6e-4 to ~4.8e-3 s (the step is
  3.125e-3 s, 67 % of the RK4 limit, docs/plant.md §10), while the out-of-plane (tension-stiffened, T/l) and
  attitude dynamics, 0.05-10 rad/s, are unchanged to the order of the strain while the deflection
  stays small.
* NOT kept exactly: when EM loads drive large out-of-plane deflection (tens of cm), the second-order
  in-plane stretching it needs is resisted s times more softly. Those cases are chaotic; on their
  statistics the default (s = 25) lies inside the reference's own ensemble for Case 3 and is ~9 %
  more deflected / tilted on average in the Earth-pointing feed-forward case (docs/plant.md sec. 10,
  tests/plant/test_plant_formulation.py). `scaled_inplane` is the default; `reference` is the thesis.
"""

from __future__ import annotations

import dataclasses

from sim_node.plant.geometry import PlantGeometry
from sim_node.plant.parameters import PlantParameters

FORMULATIONS = ("reference", "scaled_inplane")


def time_step_s(params: PlantParameters) -> float:
    """The fixed RK4 step of the selected formulation."""
    integ = params.integrator
    if integ.formulation == "scaled_inplane":
        return float(integ.scaled_inplane_time_step_s)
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
