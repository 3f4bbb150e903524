"""Start-up constants of the flight software from the content-addressed cache (membrane_sil.startup_cache).

The linear membrane model (geometry, spinning equilibrium, M G K J, modes: `MembraneModel`) and the
vibration-free feed-forward split cost seconds to compute and are the same every start with the same
parameter file. They are stored exactly (every array with its dtype, shape and memory order; Python
scalars with their type) under a key that hashes

* every input: the whole plant parameter mapping (and, for the split, the camera nodes and n_o);
* the source of every module of acs_node/control and of membrane_sil's membrane_layout.py,
  params.py, startup_cache.py and vec3.py (the computing code and the format, `SOURCE_FILES`;
  tests/unit/test_startup_cache.py checks that it covers the project imports of the computing
  modules);
* the numerical environment (numpy / scipy versions and builds, BLAS threads, interpreter, CPU).

So a hit returns bit for bit what the computation would return; any edit of an input or of the code
is a miss. `MEMBRANE_SIL_CACHE=off` computes everything.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from membrane_sil import membrane_layout, vec3
from membrane_sil import params as params_module
from membrane_sil import startup_cache as sc

if TYPE_CHECKING:
    from acs_node.control.feedforward import SplitAnalysis
    from acs_node.control.membrane_model import MembraneModel

CONTROL_DIR = Path(__file__).resolve().parent
SOURCE_FILES = (
    *sorted(CONTROL_DIR.glob("*.py")),
    Path(membrane_layout.__file__).resolve(),
    Path(params_module.__file__).resolve(),  # config.py's YAML loader
    Path(sc.__file__).resolve(),  # the key and the file format
    Path(vec3.__file__).resolve(),  # frames.py, safe.py, modal_estimate.py
)
SOURCE_ROOT = CONTROL_DIR.parents[1]  # SOURCE_FILES are hashed with their names relative to this
KIND = "acs"


@cache
def code_key() -> str:
    """Hash of the computing code and of the numerical environment (once per process)."""
    return sc.key_of(sc.hash_files(SOURCE_FILES, SOURCE_ROOT), sc.numeric_environment())


def model_key(params: dict[str, Any]) -> str:
    return sc.key_of("MembraneModel", code_key(), sc.canonical(params))


# ---------------------------------------------------------------------- MembraneModel
def _encode_model(model: MembraneModel) -> dict[str, np.ndarray]:
    geo, eq, lin, modal = model.geometry, model.static, model.linear, model.modal
    els = geo.elements
    return {
        "geo_design": geo.design,
        "geo_masses": geo.masses,
        "geo_hub_nodes": geo.hub_nodes,
        "geo_free_nodes": geo.free_nodes,
        "geo_el_i": np.array([e.i for e in els], dtype=np.int64),
        "geo_el_j": np.array([e.j for e in els], dtype=np.int64),
        "geo_el_k": np.array([e.k for e in els], dtype=np.float64),
        "geo_el_l0": np.array([e.l0 for e in els], dtype=np.float64),
        "geo_el_tension_only": np.array([e.tension_only for e in els], dtype=bool),
        "geo_el_l_cr": np.array([e.l_cr for e in els], dtype=np.float64),
        "geo_loops": np.concatenate(geo.loops) if geo.loops else np.zeros(0, dtype=np.int64),
        "geo_loop_lengths": np.array([len(loop) for loop in geo.loops], dtype=np.int64),
        "geo_loop_areas_m2": geo.loop_areas_m2,
        "geo_spin_rate": np.array(geo.spin_rate, dtype=np.float64),
        "geo_hub_mass": np.array(geo.hub_mass, dtype=np.float64),
        "geo_hub_inertia": geo.hub_inertia,
        "geo_hub_inertia_raw": geo.hub_inertia_raw,
        "eq_positions": eq.positions,
        "eq_tensions": eq.tensions,
        "eq_slack": eq.slack,
        "lin_M": lin.M,
        "lin_G": lin.G,
        "lin_K": lin.K,
        "lin_J_nodes": lin.J_nodes,
        "lin_hub_preload": lin.hub_preload,
        "modal_eigenvalues": modal.eigenvalues,
        "modal_Phi": modal.Phi,
        "modal_groups": np.array(modal.groups, dtype=str),
    }


def _f64(a: np.ndarray) -> np.ndarray:
    if a.dtype != np.float64:
        raise TypeError(f"expected float64, got {a.dtype}")
    return a


def _i64(a: np.ndarray) -> np.ndarray:
    if a.dtype != np.int64:
        raise TypeError(f"expected int64, got {a.dtype}")
    return a


def _decode_model(params: dict[str, Any], a: dict[str, np.ndarray]) -> MembraneModel:
    from acs_node.control.membrane_equilibrium import SpinningEquilibrium
    from acs_node.control.membrane_geometry import Element, MembraneGeometry
    from acs_node.control.membrane_linearisation import LinearModel
    from acs_node.control.membrane_model import MembraneModel
    from acs_node.control.membrane_modes import ModalModel

    n_el = a["geo_el_i"].shape[0]
    cols = [a[f"geo_el_{c}"] for c in ("i", "j", "k", "l0", "tension_only", "l_cr")]
    if any(c.shape != (n_el,) for c in cols) or a["geo_el_tension_only"].dtype != bool:
        raise ValueError("element table")
    elements = [
        Element(int(i), int(j), float(k), float(l0), bool(t), float(lc))
        for i, j, k, l0, t, lc in zip(*(c.tolist() for c in cols), strict=True)
    ]
    lengths = _i64(a["geo_loop_lengths"])
    flat = _i64(a["geo_loops"])
    if int(lengths.sum()) != flat.shape[0]:
        raise ValueError("loop table")
    ends = np.cumsum(lengths)
    loops = [flat[e - n : e].copy() for n, e in zip(lengths.tolist(), ends.tolist(), strict=True)]
    geo = MembraneGeometry(
        design=_f64(a["geo_design"]),
        masses=_f64(a["geo_masses"]),
        hub_nodes=_i64(a["geo_hub_nodes"]),
        free_nodes=_i64(a["geo_free_nodes"]),
        elements=elements,
        loops=loops,
        loop_areas_m2=_f64(a["geo_loop_areas_m2"]),
        spin_rate=float(_f64(a["geo_spin_rate"])),
        hub_mass=float(_f64(a["geo_hub_mass"])),
        hub_inertia=_f64(a["geo_hub_inertia"]),
        hub_inertia_raw=_f64(a["geo_hub_inertia_raw"]),
    )
    if a["eq_slack"].dtype != bool:
        raise TypeError("slack")
    eq = SpinningEquilibrium(_f64(a["eq_positions"]), _f64(a["eq_tensions"]), a["eq_slack"])
    lin = LinearModel(
        _f64(a["lin_M"]),
        _f64(a["lin_G"]),
        _f64(a["lin_K"]),
        _f64(a["lin_J_nodes"]),
        _f64(a["lin_hub_preload"]),
    )
    groups = [str(g) for g in a["modal_groups"].tolist()]
    modal = ModalModel(_f64(a["modal_eigenvalues"]), _f64(a["modal_Phi"]), groups)
    nq = 6 + 3 * geo.free_nodes.shape[0]
    if lin.M.shape != (nq, nq) or modal.Phi.shape[0] != nq or len(groups) != modal.Phi.shape[1]:
        raise ValueError("model shapes")
    return MembraneModel(params, geo, eq, lin, modal)


def membrane_model(params: dict[str, Any]) -> MembraneModel:
    """`MembraneModel.compute(params)`, from the cache when it holds this parameter set."""
    from acs_node.control.membrane_model import MembraneModel

    return sc.cached(  # type: ignore[no-any-return]
        KIND,
        model_key(params),
        lambda: MembraneModel.compute(params),
        _encode_model,
        lambda arrays: _decode_model(params, arrays),
    )


# ---------------------------------------------------------------------- feed-forward split
def loop_share(model: MembraneModel, node_indices: ArrayLike) -> SplitAnalysis:
    """`feedforward.vibration_free_loop_share(model, node_indices)`, from the cache when it holds it."""
    from acs_node.control.feedforward import SplitAnalysis, vibration_free_loop_share

    nodes = np.asarray(node_indices, dtype=np.int64)
    key = sc.key_of("SplitAnalysis", model_key(model.params), sc.canonical(nodes))

    def encode(s: SplitAnalysis) -> dict[str, np.ndarray]:
        return {name: np.array(getattr(s, name), dtype=np.float64) for name in _SPLIT_FIELDS}

    def decode(a: dict[str, np.ndarray]) -> SplitAnalysis:
        return SplitAnalysis(*(float(_f64(a[name])) for name in _SPLIT_FIELDS))

    return sc.cached(KIND, key, lambda: vibration_free_loop_share(model, nodes), encode, decode)  # type: ignore[no-any-return]


_SPLIT_FIELDS = ("loop_share", "amplitude_thesis_m", "amplitude_split_m")
