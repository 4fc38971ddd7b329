"""On-disk cache of band footprints, so cutting the same meshes at the same height is done once.

Cutting detailed furniture meshes at robot height takes a good part of a floor plan's time,
and every CLI run starts afresh. Entries are keyed by the SHA-256 of the meshes' bytes and the
band, stored as WKB beside the IFC geometry cache (``.../bimnav/footprints``, or
``$BIMNAV_CACHE_DIR/footprints``) and written atomically, each with its format version and
checksum (:func:`bimnav._cache.read_entry`): a bad entry is reported once as a warning,
deleted and cut again.
"""

from __future__ import annotations

import hashlib
import io
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import shapely

from .._cache import cache_folder, read_entry, reject_entry, write_entry
from ..scene import Mesh

FORMAT_VERSION = 2


def footprint_dir() -> Path:
    return cache_folder("footprints")


def _key(meshes: Sequence[Mesh], tag: str) -> str:
    digest = hashlib.sha256(f"{FORMAT_VERSION}|{tag}|".encode())
    for m in meshes:
        digest.update(np.ascontiguousarray(m.vertices, dtype=np.float64).tobytes())
        digest.update(np.ascontiguousarray(m.faces, dtype=np.int64).tobytes())
        digest.update(b"|")
    return digest.hexdigest()[:32]


def cached_footprints(meshes: Sequence[Mesh], tag: str, compute: Callable[[Mesh], object], *,
                      cache: bool = True) -> list:
    """``[compute(m) for m in meshes]``, read from / written to the cache under ``tag`` (e.g. the band).

    With ``cache=False`` the entry is computed afresh and replaces whatever was stored (it is
    never read).
    """
    if not meshes:
        return []
    path = footprint_dir() / f"{_key(meshes, tag)}.npz"
    found = _read(path, len(meshes)) if cache else None
    if found is not None:
        return found
    out = [compute(m) for m in meshes]
    _write(path, out)
    return out


def _read(path: Path, count: int) -> list | None:
    payload = read_entry(path, FORMAT_VERSION)
    if payload is None:
        return None
    try:
        with np.load(io.BytesIO(payload), allow_pickle=False) as data:
            buffer, ends = data["wkb"], data["ends"]
    except (OSError, ValueError, KeyError, EOFError) as exc:
        reject_entry(path, f"unreadable arrays: {type(exc).__name__}")
        return None
    if buffer.ndim != 1 or ends.ndim != 1 or len(ends) != count or (count and ends[-1] != len(buffer)) \
            or (len(ends) and (ends.min() < 0 or (np.diff(ends) < 0).any())):
        reject_entry(path, "offsets do not match the meshes")
        return None
    starts = np.concatenate([[0], ends[:-1]])
    raw = buffer.tobytes()
    try:
        return [shapely.from_wkb(raw[a:b]) if b > a else None for a, b in zip(starts, ends, strict=True)]
    except (shapely.errors.GEOSException, ValueError, TypeError):
        reject_entry(path, "undecodable geometry")
        return None


def _write(path: Path, geoms: list) -> None:
    blobs = [shapely.to_wkb(g) if g is not None else b"" for g in geoms]
    ends = np.cumsum([len(b) for b in blobs]).astype(np.int64)
    buffer = np.frombuffer(b"".join(blobs), dtype=np.uint8)
    out = io.BytesIO()
    np.savez(out, wkb=buffer, ends=ends)
    write_entry(path, out.getvalue(), FORMAT_VERSION)
