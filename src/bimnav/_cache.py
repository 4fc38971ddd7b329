"""Where bimnav keeps its on-disk caches, and how it writes them (atomically, never fatally).

Every cache lives in one folder per kind under ``$BIMNAV_CACHE_DIR`` when that variable is set,
else under the platform's user cache folder (``platformdirs.user_cache_dir("bimnav")``):
``ifc`` (tessellated geometry), ``footprints`` (band cuts), ``assess`` (danger answers),
``numba`` (compiled kernels).

Entries are written with :func:`write_entry` and read with :func:`read_entry`: each carries
a format version and a SHA-256 of its bytes, so a truncated, bit-flipped or replaced entry
is noticed, reported once as a :class:`CacheWarning`, deleted and rebuilt.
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


def write_atomic(path: Path, write: Callable[[IO[bytes]], object]) -> bool:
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


# --- checked entries --------------------------------------------------------------------------

#: First bytes of every checked cache entry.
ENTRY_MAGIC = b"BIMNAVC\x01"
_HEADER = len(ENTRY_MAGIC) + 4 + 32 + 8  # magic, format version (u32), SHA-256 of the payload, length (u64)


class CacheWarning(UserWarning):
    """A cache entry was bad (truncated, altered, another format): it was deleted and is rebuilt."""


def pack_entry(payload: bytes, version: int) -> bytes:
    """``payload`` framed with the magic, ``version``, its SHA-256 and its length.

    Examples
    --------
    >>> unpack_entry(pack_entry(b"abc", 3), 3)
    b'abc'
    >>> unpack_entry(pack_entry(b"abc", 3), 4) is None
    True
    """
    import hashlib

    return (ENTRY_MAGIC + int(version).to_bytes(4, "little") + hashlib.sha256(payload).digest()
            + len(payload).to_bytes(8, "little") + payload)


def unpack_entry(blob: bytes, version: int) -> bytes | None:
    """The payload of a framed entry, or None when the frame, version, length or checksum is wrong."""
    import hashlib

    if len(blob) < _HEADER or not blob.startswith(ENTRY_MAGIC):
        return None
    at = len(ENTRY_MAGIC)
    if int.from_bytes(blob[at:at + 4], "little") != version:
        return None
    digest = blob[at + 4:at + 36]
    length = int.from_bytes(blob[at + 36:at + 44], "little")
    payload = blob[_HEADER:]
    if length != len(payload) or hashlib.sha256(payload).digest() != digest:
        return None
    return payload


def reject_entry(path: Path, why: str) -> None:
    """Warn once that the entry at ``path`` is bad, and delete it so that it is rebuilt."""
    import warnings

    warnings.warn(f"bad cache entry {path} ({why}): deleted, rebuilding it", CacheWarning, stacklevel=3)
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass


#: Largest cache entry read (bytes); a bigger file is treated as bad.
MAX_ENTRY_BYTES = 4 << 30


def read_entry(path: Path, version: int) -> bytes | None:
    """The checked payload stored at ``path``; None when there is none.

    A bad entry (truncated, bit-flipped, replaced, an older format) is reported once as a
    :class:`CacheWarning`, deleted, and None is returned, so the caller rebuilds it.
    """
    import stat

    try:
        st = os.stat(path)
    except OSError:
        return None
    if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_ENTRY_BYTES:
        reject_entry(path, "not a regular file of a sane size")
        return None
    try:
        with open(path, "rb") as fh:
            blob = fh.read()
    except OSError:
        return None
    payload = unpack_entry(blob, version)
    if payload is None:
        reject_entry(path, "checksum, length or format version does not match")
    return payload


def write_entry(path: Path, payload: bytes, version: int) -> bool:
    """Store ``payload`` checked (see :func:`read_entry`) and atomically; False if the folder is not writable."""
    blob = pack_entry(payload, version)
    return write_atomic(path, lambda fh: fh.write(blob))
