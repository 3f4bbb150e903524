"""Content-addressed on-disk cache for start-up constants (docs/plant.md §8, docs/control.md).

Two users:

* the plant's numba code (sim_node/plant/numba_cache.py): numba's own cache, in a directory named
  by a hash of the plant package's source, so an edit anywhere in it compiles afresh;
* the flight software's linear model and feed-forward split (acs_node/control/model_cache.py):
  arrays stored exactly (`.npz`, float64 / complex128 / int64 / bool / str), named by a hash of every
  input and of the source of the computing modules.

Location: `$MEMBRANE_SIL_CACHE_DIR`, else `$XDG_CACHE_HOME/membrane_sil`, else `~/.cache/membrane_sil`.
`MEMBRANE_SIL_CACHE=off` disables both caches (everything is computed, nothing is written).

Entries are written to a unique temporary file and renamed into place, so processes that fill the
same entry at once (pytest-xdist workers, the nodes of several runs) never see a partial file. A file
that cannot be read (truncated, corrupt, another layout) is a miss: the value is computed and the
entry rewritten. Nothing here downloads anything.
"""

from __future__ import annotations

import hashlib
import os
import platform
import tempfile
import zipfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

FORMAT_VERSION = "1"
ENV_DIR = "MEMBRANE_SIL_CACHE_DIR"
ENV_SWITCH = "MEMBRANE_SIL_CACHE"


def enabled() -> bool:
    return os.environ.get(ENV_SWITCH, "").strip().lower() not in ("off", "0", "false", "no")


def cache_root() -> Path:
    """The per-user cache directory (not created here)."""
    explicit = os.environ.get(ENV_DIR)
    if explicit:
        return Path(explicit).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "membrane_sil"


def hash_files(paths: Iterable[Path], root: Path | None = None) -> str:
    """SHA-256 over the names (relative to `root`, if given) and bytes of `paths`, in sorted order."""
    h = hashlib.sha256()
    for p in sorted(Path(x) for x in paths):
        name = str(p.relative_to(root)) if root is not None else p.name
        data = p.read_bytes()
        h.update(f"{name}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()


def _cpu_signature() -> str:
    """The CPU model and feature flags (BLAS/LAPACK pick their kernels by them) and the machine type."""
    parts = [platform.machine(), platform.system()]
    try:
        with open("/proc/cpuinfo") as f:
            seen: set[str] = set()
            for line in f:
                key, _, value = line.partition(":")
                key = key.strip()
                if (
                    key in ("model name", "flags", "Features", "CPU implementer", "CPU part")
                    and key not in seen
                ):
                    seen.add(key)
                    parts.append(f"{key}={value.strip()}")
    except OSError:
        parts.append(platform.processor())
    return "\n".join(parts)


_OPENBLAS_PREFIXES = ("scipy_openblas_", "openblas_")
_OPENBLAS_SUFFIXES = ("64_", "")


def _blas_signature() -> str:
    """The kernel set and the thread count of every OpenBLAS loaded in this process (numpy's and
    scipy's): a multi-threaded BLAS sums in an order that depends on its thread count, so a value
    computed with 2 threads (a test process) must not be served to a node running 1
    (membrane_sil.ros_env.graph_environment). Falls back to the thread variables and the usable cores."""
    import ctypes

    paths: set[str] = set()
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                path = line.rsplit(" ", 1)[-1].strip()
                if "openblas" in os.path.basename(path).lower():
                    paths.add(path)
    except OSError:
        pass
    parts: list[str] = []
    for path in sorted(paths):
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        found = False
        for prefix in _OPENBLAS_PREFIXES:
            for suffix in _OPENBLAS_SUFFIXES:
                threads = getattr(lib, f"{prefix}get_num_threads{suffix}", None)
                if threads is None:
                    continue
                threads.restype = ctypes.c_int
                info = [os.path.basename(path), f"threads={threads()}"]
                for what in ("get_corename", "get_config"):
                    fn = getattr(lib, f"{prefix}{what}{suffix}", None)
                    if fn is not None:
                        fn.restype = ctypes.c_char_p
                        info.append(f"{what}={fn()!r}")
                parts.append(" ".join(info))
                found = True
                break
            if found:
                break
        if not found:
            parts.append(f"{os.path.basename(path)} unknown")
    if not parts or any(p.endswith(" unknown") for p in parts):
        threads_env = [
            f"{v}={os.environ.get(v)}"
            for v in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
        ]
        parts += [*threads_env, f"cores={len(os.sched_getaffinity(0))}", f"cpus={os.cpu_count()}"]
    return "\n".join(parts)


def numeric_environment() -> str:
    """What else decides the floating-point results: the numerical libraries' versions, builds and
    BLAS threads, the interpreter and the CPU. Imports scipy.linalg (its BLAS must be loaded to be
    asked)."""
    import scipy
    import scipy.linalg  # loads scipy's BLAS

    parts = [
        f"python={platform.python_version()}",
        f"numpy={np.__version__}",
        f"scipy={scipy.__version__}",
        _cpu_signature(),
        _blas_signature(),
    ]
    for mod in (np, scipy):
        config = getattr(getattr(mod, "__config__", None), "CONFIG", None)
        if config is not None:
            parts.append(repr(config))
    return "\n".join(parts)


def canonical(value: Any) -> str:
    """A text that differs whenever `value` (nested mappings, sequences, scalars, arrays) does: keys
    sorted, floats by repr (exact), types kept apart (1, 1.0 and True differ)."""
    if isinstance(value, Mapping):
        items = sorted((str(k), canonical(v)) for k, v in value.items())
        return "{" + ",".join(f"{k!r}:{v}" for k, v in items) + "}"
    if isinstance(value, (list, tuple)):
        return type(value).__name__ + "[" + ",".join(canonical(v) for v in value) + "]"
    if isinstance(value, np.ndarray):
        arr = np.ascontiguousarray(value)
        return f"ndarray({arr.dtype.str},{arr.shape},{hashlib.sha256(arr.tobytes()).hexdigest()})"
    if isinstance(value, (bool, int, float, str, type(None), np.generic)):
        return f"{type(value).__name__}:{value!r}"
    raise TypeError(f"cannot key a cache on a {type(value).__name__}")


def key_of(*parts: str) -> str:
    h = hashlib.sha256()
    for part in (FORMAT_VERSION, *parts):
        data = part.encode()
        h.update(f"{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()


def _entry_path(kind: str, key: str) -> Path:
    return cache_root() / kind / f"{key}.npz"


def load_arrays(kind: str, key: str) -> dict[str, np.ndarray] | None:
    """The arrays of entry `key`, or None (absent, unreadable or not the entry of that key)."""
    path = _entry_path(kind, key)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except FileNotFoundError:
        return None
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile):
        return None  # corrupt or foreign: a miss, rewritten by the caller
    stored_key = arrays.pop("__key__", None)
    if stored_key is None or stored_key.shape != () or str(stored_key) != key:
        return None
    # fresh, writeable, ordinarily allocated copies (same dtype, shape and memory order)
    return {name: np.array(a, copy=True, order="K") for name, a in arrays.items()}


def save_arrays(kind: str, key: str, arrays: Mapping[str, np.ndarray]) -> None:
    """Write entry `key` atomically; a failure to write (read-only disk, ...) is ignored."""
    path = _entry_path(kind, key)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key[:16]}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                np.savez(f, __key__=np.array(key), **dict(arrays))  # type: ignore[arg-type]
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        pass


def cached(
    kind: str,
    key: str,
    compute: Callable[[], Any],
    encode: Callable[[Any], dict[str, np.ndarray]],
    decode: Callable[[dict[str, np.ndarray]], Any],
) -> Any:
    """`decode(entry)` on a hit, else `compute()` (stored through `encode`). An entry that `decode`
    rejects (missing names, wrong shapes: raises KeyError, ValueError, TypeError or IndexError) is a
    miss."""
    if not enabled():
        return compute()
    arrays = load_arrays(kind, key)
    if arrays is not None:
        try:
            return decode(arrays)
        except (KeyError, ValueError, TypeError, IndexError):
            pass
    value = compute()
    save_arrays(kind, key, encode(value))
    return value
