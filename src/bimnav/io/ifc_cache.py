"""On-disk cache of tessellated IFC geometry, so a model is tessellated only once.

Entries live in the user cache folder (``platformdirs.user_cache_dir("bimnav")/ifc``, or
``$BIMNAV_CACHE_DIR/ifc``) and are keyed by the file's SHA-256, the geometry settings and the
bimnav and IfcOpenShell versions. Entries are written to a temporary file and renamed into
place, so a crash or a concurrent run never leaves a half-written entry, and each carries its
format version and checksum (:func:`bimnav._cache.read_entry`): a bad entry is reported once
as a warning, deleted and tessellated again.
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from .._cache import CACHE_ENV, cache_folder, read_entry, reject_entry, write_entry
from ..scene import Mesh

__all__ = ["CACHE_ENV", "cache_dir", "cache_key", "file_sha256", "load_meshes", "save_meshes"]

FORMAT_VERSION = 2


def cache_dir() -> Path:
    """The folder IFC geometry is cached in (not created)."""
    return cache_folder("ifc")


def file_sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def cache_key(sha256: str, settings: dict[str, Any]) -> str:
    """A stable key for a file content + geometry settings + software versions."""
    from importlib.metadata import PackageNotFoundError, version

    def _v(package: str) -> str:
        try:
            return version(package)
        except PackageNotFoundError:
            return "unknown"

    blob = json.dumps({"sha256": sha256, "settings": settings, "bimnav": _v("bimnav"),
                       "ifcopenshell": _v("ifcopenshell"), "format": FORMAT_VERSION}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:32]


def load_meshes(key: str) -> dict[int, Mesh] | None:
    """The cached meshes by STEP id, or None when there is no usable entry (a bad one is deleted)."""
    path = cache_dir() / f"{key}.npz"
    payload = read_entry(path, FORMAT_VERSION)
    if payload is None:
        return None
    try:
        with np.load(io.BytesIO(payload), allow_pickle=False) as data:
            ids, n_verts, n_faces = data["ids"], data["n_verts"], data["n_faces"]
            verts, faces = data["verts"], data["faces"]
        out = _unpack(ids, n_verts, n_faces, verts, faces)
    except (OSError, ValueError, KeyError, EOFError, TypeError, IndexError) as exc:
        reject_entry(path, f"unreadable arrays: {type(exc).__name__}")
        return None
    if isinstance(out, str):
        reject_entry(path, out)
        return None
    return out


def _unpack(ids: np.ndarray, n_verts: np.ndarray, n_faces: np.ndarray, verts: np.ndarray,
            faces: np.ndarray) -> dict[int, Mesh] | str:
    """The meshes of an entry, or what is wrong with it."""
    n = len(ids)
    if not (ids.ndim == n_verts.ndim == n_faces.ndim == 1 and len(n_verts) == n == len(n_faces)):
        return "inconsistent counts"
    if verts.ndim != 2 or verts.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        return "bad array shapes"
    if (n_verts < 0).any() or (n_faces < 0).any() or int(n_verts.sum()) != len(verts) \
            or int(n_faces.sum()) != len(faces):
        return "counts do not add up"
    if not np.isfinite(verts).all():
        return "non-finite vertices"
    v_end, f_end = np.cumsum(n_verts), np.cumsum(n_faces)
    out: dict[int, Mesh] = {}
    for i, step_id in enumerate(ids.tolist()):
        v0, f0 = int(v_end[i] - n_verts[i]), int(f_end[i] - n_faces[i])
        f = faces[f0:f_end[i]].astype(np.int64)
        if len(f) and (f.min() < 0 or f.max() >= n_verts[i]):
            return "face indices out of range"
        out[int(step_id)] = Mesh(verts[v0:v_end[i]].astype(np.float64), f)
    return out


def save_meshes(key: str, meshes: dict[int, Mesh]) -> Path | None:
    """Write the meshes atomically; returns the entry path, or None if the cache is not writable."""
    folder = cache_dir()
    ids = np.array(sorted(meshes), dtype=np.int64)
    parts = [meshes[int(i)] for i in ids]
    target = folder / f"{key}.npz"
    buffer = io.BytesIO()
    np.savez(
        buffer,
        ids=ids,
        n_verts=np.array([len(m.vertices) for m in parts], dtype=np.int64),
        n_faces=np.array([len(m.faces) for m in parts], dtype=np.int64),
        verts=np.concatenate([m.vertices for m in parts]) if parts else np.zeros((0, 3)),
        faces=(np.concatenate([m.faces for m in parts]) if parts else np.zeros((0, 3))).astype(np.int32),
    )
    return target if write_entry(target, buffer.getvalue(), FORMAT_VERSION) else None
