"""Where bimnav keeps its on-disk caches, and how it writes them (atomically, never fatally).

Every cache lives in one folder per kind under ``$BIMNAV_CACHE_DIR`` when that variable is set,
else under the platform's user cache folder (``platformdirs.user_cache_dir("bimnav")``):
``ifc`` (tessellated geometry), ``footprints`` (band cuts), ``assess`` (danger answers),
``numba`` (compiled kernels).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO

CACHE_ENV = "BIMNAV_CACHE_DIR"


def cache_folder(kind: str) -> Path:
    """The folder of one cache kind (not created)."""
    root = os.environ.get(CACHE_ENV)
    if root:
        return Path(root).expanduser() / kind
    import platformdirs

    return Path(platformdirs.user_cache_dir("bimnav", appauthor=False)) / kind


def write_atomic(path: Path, write: Callable[[IO[bytes]], None]) -> bool:
    """Write a cache entry through a temporary file renamed into place.

    Returns False (and leaves nothing behind) when the folder cannot be written: a cache that
    cannot be written only costs time.
    """
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".part", dir=path.parent)
    except OSError:
        return False
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except OSError:
        Path(tmp).unlink(missing_ok=True)
        return False
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return True
