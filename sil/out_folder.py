"""The `--out` folder of a command: made before anything starts, or refused with its reason."""

from __future__ import annotations

from pathlib import Path


class OutFolderError(ValueError):
    """An --out folder that cannot be created; the message names it and the reason."""


def make_out_folder(path: str | Path) -> Path:
    """`path` created (with its parents) if missing -> the resolved folder; OutFolderError if it
    cannot be (below a regular file, no permission, a read-only file system)."""
    out = Path(path)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutFolderError(f"--out {path}: cannot create the folder: {e.strerror}") from None
    return out.resolve()
