"""The start-up caches (membrane_sil/startup_cache.py, acs_node/control/model_cache.py,
sim_node/plant/numba_cache.py): a hit gives exactly the computed values, a changed input or source
misses, a corrupt entry is recomputed."""

from __future__ import annotations

import ast
import dataclasses
import multiprocessing
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from membrane_sil import startup_cache as sc

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    d = tmp_path / "cache"
    monkeypatch.setenv(sc.ENV_DIR, str(d))
    monkeypatch.delenv(sc.ENV_SWITCH, raising=False)
    return d


def assert_identical(a: Any, b: Any, path: str = "value") -> None:
    """Same types, and arrays with the same dtype, shape, strides, memory order and bytes."""
    assert type(a) is type(b), (path, type(a), type(b))
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        for f in dataclasses.fields(a):
            assert_identical(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert (a.dtype, a.shape, a.strides) == (b.dtype, b.shape, b.strides), path
        assert (a.flags.c_contiguous, a.flags.f_contiguous, a.flags.writeable) == (
            b.flags.c_contiguous,
            b.flags.f_contiguous,
            b.flags.writeable,
        ), path
        assert a.tobytes() == b.tobytes(), path
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_identical(x, y, f"{path}[{i}]")
    elif isinstance(a, dict):
        assert list(a) == list(b), path
        for k in a:
            assert_identical(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, float):
        assert np.float64(a).tobytes() == np.float64(b).tobytes(), path
    else:
        assert a == b, path


# ---------------------------------------------------------------------- the generic cache
ARRAYS = {
    "f": np.array([0.1 + 0.2, 1e-310, -0.0, np.inf, np.nan]),
    "c": np.array([1.0 + 2.0j, -0.0 - 1e-300j], dtype=np.complex128),
    "fortran": np.asfortranarray(np.arange(12.0).reshape(3, 4)),
    "i": np.arange(5, dtype=np.int64),
    "b": np.array([True, False]),
    "s": np.array(["uh", "ua"]),
}


def _cached(key: str, calls: list[int]) -> dict[str, np.ndarray]:
    def compute() -> dict[str, np.ndarray]:
        calls.append(1)
        return {k: v.copy(order="K") for k, v in ARRAYS.items()}

    result: dict[str, np.ndarray] = sc.cached("test", key, compute, lambda v: v, lambda a: a)
    return result


def test_hit_returns_the_stored_arrays_exactly(cache_dir: Path) -> None:
    calls: list[int] = []
    first = _cached("k1", calls)
    second = _cached("k1", calls)
    assert calls == [1]  # the second came from the file
    assert_identical(first, ARRAYS)
    assert_identical(second, ARRAYS)
    assert (cache_dir / "test" / "k1.npz").is_file()


def test_another_key_misses(cache_dir: Path) -> None:
    calls: list[int] = []
    _cached("k1", calls)
    _cached("k2", calls)
    assert calls == [1, 1]


@pytest.mark.parametrize("damage", ["garbage", "truncated", "empty", "foreign_key"])
def test_corrupt_entry_is_recomputed_and_rewritten(cache_dir: Path, damage: str) -> None:
    calls: list[int] = []
    _cached("k1", calls)
    path = cache_dir / "test" / "k1.npz"
    data = path.read_bytes()
    if damage == "garbage":
        path.write_bytes(b"not a zip file at all" * 10)
    elif damage == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif damage == "empty":
        path.write_bytes(b"")
    else:  # a valid file holding another key's entry
        shutil.copy(path, cache_dir / "test" / "k2.npz")
        path = cache_dir / "test" / "k2.npz"
    key = "k2" if damage == "foreign_key" else "k1"
    assert_identical(_cached(key, calls), ARRAYS)
    assert calls == [1, 1]
    assert_identical(_cached(key, calls), ARRAYS)  # rewritten: a hit again
    assert calls == [1, 1]


def test_entry_the_decoder_rejects_is_a_miss(cache_dir: Path) -> None:
    calls: list[int] = []

    def decode(a: dict[str, np.ndarray]) -> int:
        raise KeyError("missing")

    def compute() -> int:
        calls.append(1)
        return 7

    for _ in range(2):
        assert sc.cached("test", "k", compute, lambda v: {"v": np.array(v)}, decode) == 7
    assert calls == [1, 1]


def test_switched_off_computes_and_writes_nothing(cache_dir: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(sc.ENV_SWITCH, "off")
    calls: list[int] = []
    _cached("k1", calls)
    _cached("k1", calls)
    assert calls == [1, 1]
    assert not cache_dir.exists()


def _fill(key: str) -> int:
    calls: list[int] = []
    out = _cached(key, calls)
    assert_identical(out, ARRAYS)
    return len(calls)


def test_processes_filling_one_entry_at_once(cache_dir: Path) -> None:
    with multiprocessing.get_context("spawn").Pool(4) as pool:
        pool.map(_fill, ["shared"] * 8)
    assert _fill("shared") == 0
    assert [p.name for p in (cache_dir / "test").iterdir()] == ["shared.npz"]  # no temporary left over


def test_canonical_keeps_types_and_exact_values() -> None:
    assert sc.canonical({"a": 1, "b": 2}) == sc.canonical({"b": 2, "a": 1})
    texts = {sc.canonical(v) for v in (1, 1.0, True, "1", None, [1], (1,), 0.1, 0.1 + 1e-17 * 2)}
    assert len(texts) == 9
    assert sc.canonical(np.arange(3)) != sc.canonical(np.arange(3.0))
    with pytest.raises(TypeError):
        sc.canonical(object())


def test_cache_root_resolution(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(sc.ENV_DIR, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert sc.cache_root() == tmp_path / "xdg" / "membrane_sil"
    monkeypatch.setenv(sc.ENV_DIR, str(tmp_path / "own"))
    assert sc.cache_root() == tmp_path / "own"


# ---------------------------------------------------------------------- the flight software's model
@pytest.fixture(scope="module")
def computed() -> Any:
    from acs_node.control.config import DEFAULT_VEHICLE_YAML, load_yaml, model_params
    from acs_node.control.membrane_model import MembraneModel

    p = model_params(load_yaml(DEFAULT_VEHICLE_YAML))
    return p, MembraneModel.compute(p)


def test_model_hit_is_the_computed_model_exactly(
    cache_dir: Path, computed: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    from acs_node.control import model_cache
    from acs_node.control.membrane_model import MembraneModel

    p, ref = computed
    calls: list[int] = []

    def compute(params: dict[str, Any]) -> MembraneModel:
        calls.append(1)
        return ref  # type: ignore[no-any-return]

    monkeypatch.setattr(MembraneModel, "compute", staticmethod(compute))
    first = MembraneModel.from_params(p)  # a miss: "computed", stored
    second = MembraneModel.from_params(p)  # a hit: decoded from the file
    assert calls == [1]
    assert first is ref
    assert second is not ref
    assert_identical(second, ref)
    # a corrupt entry: recomputed, not crashed on
    (entry,) = (cache_dir / model_cache.KIND).iterdir()
    entry.write_bytes(entry.read_bytes()[:1000])
    assert MembraneModel.from_params(p) is ref
    assert calls == [1, 1]


def test_model_key_follows_every_input_and_the_source(
    computed: Any, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import copy

    from acs_node.control import model_cache

    p, _ = computed
    base = model_cache.model_key(p)
    assert model_cache.model_key(copy.deepcopy(p)) == base
    changed = copy.deepcopy(p)
    changed["membrane"]["thickness_m"] = float(np.nextafter(changed["membrane"]["thickness_m"], 1.0))
    assert model_cache.model_key(changed) != base
    added = copy.deepcopy(p) | {"extra": None}
    assert model_cache.model_key(added) != base
    # an edit of a computing module
    copies = []
    for f in model_cache.SOURCE_FILES:
        dst = tmp_path / f.name
        shutil.copy(f, dst)
        copies.append(dst)
    monkeypatch.setattr(model_cache, "SOURCE_FILES", tuple(copies))
    monkeypatch.setattr(model_cache, "SOURCE_ROOT", tmp_path)
    model_cache.code_key.cache_clear()
    try:
        same_source = model_cache.model_key(p)
        modes = tmp_path / "membrane_modes.py"
        modes.write_text(modes.read_text() + "\n# an edit\n")
        model_cache.code_key.cache_clear()
        assert model_cache.model_key(p) != same_source
    finally:
        model_cache.code_key.cache_clear()


def test_split_hit_is_exact(cache_dir: Path, computed: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    from acs_node.control import feedforward, model_cache
    from membrane_sil import membrane_layout

    _, ref = computed
    value = feedforward.SplitAnalysis(0.1 + 0.2, 1e-310, -0.0)
    calls: list[Any] = []

    def fake(model: Any, nodes: Any, n_o: float = 1.0e-3) -> feedforward.SplitAnalysis:
        calls.append(np.asarray(nodes))
        return value

    monkeypatch.setattr(feedforward, "vibration_free_loop_share", fake)
    cam = membrane_layout.edge_indices()
    assert model_cache.loop_share(ref, cam) is value
    hit = model_cache.loop_share(ref, cam)
    assert len(calls) == 1
    assert_identical(hit, value)
    model_cache.loop_share(ref, membrane_layout.corner_indices())  # other nodes: a miss
    assert len(calls) == 2


def _project_imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
    return {m for m in out if m.split(".")[0] in ("acs_node", "membrane_sil")}


def _module_file(name: str) -> Path | None:
    base = ROOT.joinpath(*name.split("."))
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def test_model_key_is_the_flight_configurations_and_follows_its_knowledge_errors() -> None:
    """The controllers' cache keys on the flight configuration's model blocks (what the flight software
    knows), so every knowledge error on the model misses; the plant's file plays no part."""
    from acs_node.control import model_cache
    from acs_node.control.config import model_params
    from sil.knowledge import effective_vehicle
    from sil.scenario import load_scenario

    zero = load_scenario(ROOT / "scenarios" / "maneuver_10deg.yaml").data["knowledge"]
    base = model_cache.model_key(model_params(effective_vehicle(zero)))
    changes: dict[str, Any] = {
        "hub_mass_fraction": 0.01,
        "hub_inertia_fraction": [0.0, 0.0, 0.01],
        "membrane_youngs_modulus_fraction": -0.1,
        "membrane_areal_density_fraction": 0.05,
        "loop_area_fraction": -0.02,
    }
    for name, value in changes.items():
        assert model_cache.model_key(model_params(effective_vehicle(zero | {name: value}))) != base, name
    for name, value in {
        "magnetometer_loop_coefficient_fraction": 0.05,
        "magnetometer_mtq_coupling_fraction": 0.04,
        "star_tracker_alignment_rad": [1e-5, 0.0, 0.0],
    }.items():  # not model inputs
        assert model_cache.model_key(model_params(effective_vehicle(zero | {name: value}))) == base, name


def test_model_key_covers_the_computing_code() -> None:
    """Every project module that the cached computations import (transitively) is in SOURCE_FILES."""
    from acs_node.control import model_cache

    keyed = {f.resolve() for f in model_cache.SOURCE_FILES}
    todo = [ROOT / "acs_node/control/membrane_model.py", ROOT / "acs_node/control/feedforward.py"]
    seen: set[Path] = set()
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        for name in _project_imports(f):
            dep = _module_file(name)
            if dep is not None and dep.name != "__init__.py":
                todo.append(dep.resolve())
    assert seen - keyed == set()


# ---------------------------------------------------------------------- the plant's numba cache
def test_numba_cache_dir_follows_the_plant_source(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from sim_node.plant import numba_cache

    pkg = tmp_path / "plant"
    shutil.copytree(numba_cache.PACKAGE_DIR, pkg, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(numba_cache, "PACKAGE_DIR", pkg)
    before = numba_cache.cache_dir()
    assert numba_cache.cache_dir() == before
    for name in ("forces.py", "integrators.py", "geometry.py"):
        f = pkg / name
        text = f.read_text()
        f.write_text(text + "\n# an edit\n")
        assert numba_cache.cache_dir() != before, name
        f.write_text(text)
        assert numba_cache.cache_dir() == before


def test_plant_kernels_and_integrators_cache_in_the_keyed_dir() -> None:
    from sim_node.plant import forces, integrators, numba_cache

    if not numba_cache.CACHE:
        pytest.skip("caching disabled in this environment")
    assert numba_cache.CACHE_DIR is not None
    for fn in (forces.rhs, forces.structural_forces, integrators.rk4_advance, integrators.leapfrog_advance):
        cache: Any = getattr(fn, "_cache")  # noqa: B009  (numba's FunctionCache of the dispatcher)
        path = Path(cache._cache_path)
        assert numba_cache.CACHE_DIR in path.parents or path == numba_cache.CACHE_DIR, fn
