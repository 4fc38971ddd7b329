"""Where numba keeps its compiled-kernel cache.

Importing this module (``bimnav/__init__.py`` does it first thing) points numba's
on-disk cache at ``platformdirs.user_cache_dir("bimnav")/numba`` so that compiled
search kernels survive across processes even when the package is installed in a
read-only location. A ``NUMBA_CACHE_DIR`` the user already set is left alone.

Two processes starting at once are safe: ``os.makedirs(exist_ok=True)`` tolerates
the race, and numba writes each cache file to a temporary name and renames it into
place, so a reader never sees half a file.
"""

from __future__ import annotations

import os
import sys

CACHE_ENV = "NUMBA_CACHE_DIR"


def default_cache_dir() -> str:
    """The directory bimnav asks numba to cache compiled kernels in."""
    from platformdirs import user_cache_dir

    return os.path.join(user_cache_dir("bimnav", appauthor=False), "numba")


def configure_numba_cache() -> str | None:
    """Set ``NUMBA_CACHE_DIR`` unless the user did; return the directory in use.

    Returns ``None`` when no writable directory could be made; numba then falls back
    to its own default (next to the sources, or no caching at all).
    """
    if os.environ.get(CACHE_ENV):
        return os.environ[CACHE_ENV]
    path = default_cache_dir()
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return None
    if not os.access(path, os.W_OK):
        return None
    os.environ[CACHE_ENV] = path
    if "numba" in sys.modules:
        # numba read its configuration at import; make it see the new directory.
        from numba.core import config

        config.reload_config()
    return path


CACHE_DIR = configure_numba_cache()
