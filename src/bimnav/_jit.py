"""Where numba keeps its compiled-kernel cache.

Importing this module (``bimnav/__init__.py`` does it first thing) points numba's
on-disk cache at ``platformdirs.user_cache_dir("bimnav")/numba`` so that compiled
search kernels survive across processes even when the package is installed in a
read-only location. A ``NUMBA_CACHE_DIR`` the user already set is left alone.

Two processes starting at once are safe: ``os.makedirs(exist_ok=True)`` tolerates
the race, and numba writes each cache file to a temporary name and renames it into
place, so a reader never sees half a file.

numba trusts its cache files: a truncated ``.nbi`` index or ``.nbc`` data file makes
every later call of that kernel fail with ``UnpicklingError``. :func:`check_numba_cache`
(run at import) walks each new or changed file's pickle opcodes without building any
object (:mod:`pickletools`) and notes every good file's inode, size and mtime in
:data:`CHECKED_FILE`; a file that fails, or that changed in place (numba only ever
renames new files in), is reported once as a warning and deleted with the rest of its
kernel's entries, so numba compiles that kernel again.
"""

from __future__ import annotations

import json
import os
import sys
import warnings

CACHE_ENV = "NUMBA_CACHE_DIR"


#: Where the inode, size and mtime of every numba cache file found good are noted.
CHECKED_FILE = ".bimnav-checked.json"


class NumbaCacheWarning(UserWarning):
    """A numba cache file was bad; it was deleted and its kernel is compiled again."""


def _format_warning(message, category, filename, lineno, line=None, _original=warnings.formatwarning):
    if getattr(category, "__module__", "").startswith("bimnav"):
        return f"bimnav: warning: {message}\n"
    return _original(message, category, filename, lineno, line)


def one_line_warnings() -> None:
    """Show bimnav's own warnings as one line, ``bimnav: warning: ...``, like its errors (others unchanged)."""
    if warnings.formatwarning is not _format_warning:
        warnings.formatwarning = _format_warning


def default_cache_dir() -> str:
    """The directory bimnav asks numba to cache compiled kernels in."""
    from platformdirs import user_cache_dir

    return os.path.join(user_cache_dir("bimnav", appauthor=False), "numba")


def _pickle_ok(path: str) -> bool:
    """True when the file is a sequence of complete pickles (an ``.nbi`` holds two, an ``.nbc`` one)."""
    import io
    import pickletools

    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError:
        return False
    stream = io.BytesIO(data)
    count = 0
    try:
        while stream.tell() < len(data):
            for _op, _arg, _pos in pickletools.genops(stream):
                pass
            count += 1
    except Exception:
        return False
    return count == (2 if path.endswith(".nbi") else 1)


def _kernel_prefix(name: str) -> str:
    """``astar_run-19.py311.nbi`` and ``astar_run-19.py311.1.nbc`` -> ``astar_run-19.py311.``."""
    stem = name[:-4]
    if name.endswith(".nbc"):
        stem = stem.rsplit(".", 1)[0]
    return stem + "."


def check_numba_cache(path: str) -> list[str]:
    """Delete bad numba cache files (and their kernel's other files) under ``path``; return what went.

    Examples
    --------
    >>> import tempfile, pickle
    >>> d = tempfile.mkdtemp()
    >>> open(os.path.join(d, "k-1.py311.nbi"), "wb").write(pickle.dumps(1)[:3])
    3
    >>> import warnings
    >>> with warnings.catch_warnings(record=True):
    ...     check_numba_cache(d)
    ['k-1.py311.nbi']
    """
    book = os.path.join(path, CHECKED_FILE)
    try:
        with open(book, encoding="utf-8") as fh:
            checked = json.load(fh)
        if not isinstance(checked, dict):
            checked = {}
    except (OSError, ValueError):
        checked = {}
    removed: list[str] = []
    seen: dict[str, list[int]] = {}
    for folder, _dirs, names in os.walk(path):
        bad_prefixes = set()
        for name in names:
            if not name.endswith((".nbi", ".nbc")):
                continue
            full = os.path.join(folder, name)
            rel = os.path.relpath(full, path)
            try:
                st = os.stat(full)
            except OSError:
                continue
            sig = [st.st_ino, st.st_size, st.st_mtime_ns]
            old = checked.get(rel)
            if old == sig:
                seen[rel] = sig
                continue
            changed_in_place = isinstance(old, list) and len(old) == 3 and old[0] == st.st_ino
            if changed_in_place or not _pickle_ok(full):
                bad_prefixes.add(_kernel_prefix(name))
            else:
                seen[rel] = sig
        for prefix in sorted(bad_prefixes):
            for name in sorted(n for n in names if n.startswith(prefix) and n.endswith((".nbi", ".nbc"))):
                try:
                    os.unlink(os.path.join(folder, name))
                except OSError:
                    pass
                seen.pop(os.path.relpath(os.path.join(folder, name), path), None)
                removed.append(name)
            warnings.warn(f"bad numba cache entry {os.path.join(folder, prefix)}* (truncated or altered): "
                          "deleted, compiling the kernel again", NumbaCacheWarning, stacklevel=2)
    if seen != checked:
        tmp = f"{book}.{os.getpid()}.part"
        try:
            with open(tmp, "w", encoding="utf-8") as fh:
                json.dump(seen, fh)
            os.replace(tmp, book)
        except OSError:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return removed


def configure_numba_cache() -> str | None:
    """Set ``NUMBA_CACHE_DIR`` unless the user did; return the directory in use.

    Returns ``None`` when no writable directory could be made; numba then falls back
    to its own default (next to the sources, or no caching at all).
    """
    if os.environ.get(CACHE_ENV):
        path = os.environ[CACHE_ENV]
        if os.path.isdir(path):
            check_numba_cache(path)
        return path
    path = default_cache_dir()
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return None
    if not os.access(path, os.W_OK):
        return None
    os.environ[CACHE_ENV] = path
    check_numba_cache(path)
    if "numba" in sys.modules:
        # numba read its configuration at import; make it see the new directory.
        from numba.core import config

        config.reload_config()
    return path


one_line_warnings()
CACHE_DIR = configure_numba_cache()
