"""Where numba caches the plant's compiled code: a directory keyed by the plant package's source.

Numba's on-disk cache is keyed on the defining file only: a cached integrator (integrators.py) would
keep the force code it was compiled against after forces.py changed. So every kernel and integrator
caches (`cache=CACHE`) into `<cache root>/numba/<hash>`, with <hash> the SHA-256 of every `.py` file
of this package (names and bytes): an edit of any of them gives a fresh, empty cache. The cache root
is membrane_sil.startup_cache's (`$MEMBRANE_SIL_CACHE_DIR`, else the per-user cache directory).

`configure()` runs from the package's `__init__`, before forces.py and integrators.py apply their
decorators (numba picks the cache location then). It sets `NUMBA_CACHE_DIR` (and numba's config if
numba is already imported), so it overrides a `NUMBA_CACHE_DIR` of the environment. If the
directory cannot be created, or `MEMBRANE_SIL_CACHE=off`, nothing is cached (`CACHE` False): never the
unkeyed `__pycache__` fallback. Numba writes its index and data files through a temporary file and a
rename, so processes compiling at once are safe.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from membrane_sil import startup_cache as sc

PACKAGE_DIR = Path(__file__).resolve().parent

CACHE = False  # whether the numba functions of this package use cache=True (set by configure)
CACHE_DIR: Path | None = None


def source_hash() -> str:
    return sc.hash_files(PACKAGE_DIR.glob("*.py"), PACKAGE_DIR)


def cache_dir() -> Path:
    return sc.cache_root() / "numba" / source_hash()[:32]


def configure() -> bool:
    """Point numba's cache at the source-keyed directory; returns CACHE."""
    global CACHE, CACHE_DIR
    if not sc.enabled():
        CACHE, CACHE_DIR = False, None
        return CACHE
    path = cache_dir()
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        CACHE, CACHE_DIR = False, None
        return CACHE
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    config = sys.modules.get("numba.core.config")
    if config is not None:  # numba already imported: its config has read the environment
        config.CACHE_DIR = str(path)  # type: ignore[attr-defined]
    CACHE, CACHE_DIR = True, path
    return CACHE
