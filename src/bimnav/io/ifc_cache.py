"""On-disk cache of tessellated IFC geometry, so a model is tessellated only once.

Entries live in the user cache folder (``platformdirs.user_cache_dir("bimnav")/ifc``, or
``$BIMNAV_CACHE_DIR/ifc``) and are keyed by the file's SHA-256, the geometry settings and the
bimnav and IfcOpenShell versions. Entries are written to a temporary file and renamed into
place, so a crash or a concurrent run never leaves a half-written entry.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from .._cache import CACHE_ENV, cache_folder, write_atomic
from ..scene import Mesh

__all__ = ["CACHE_ENV", "cache_dir", "cache_key", "file_sha256", "load_meshes", "save_meshes"]

FORMAT_VERSION = 1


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
    """The cached meshes by STEP id, or None when there is no usable entry."""
    path = cache_dir() / f"{key}.npz"
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            ids = data["ids"]
            n_verts = data["n_verts"]
            n_faces = data["n_faces"]
            verts = data["verts"]
            faces = data["faces"]
    except (OSError, ValueError, KeyError, EOFError):
        return None  # unreadable entry: tessellate again (and overwrite it)
    v_end = np.cumsum(n_verts)
    f_end = np.cumsum(n_faces)
    if len(v_end) and (v_end[-1] != len(verts) or f_end[-1] != len(faces)):
        return None
    out: dict[int, Mesh] = {}
    for i, step_id in enumerate(ids.tolist()):
        v0 = v_end[i] - n_verts[i]
        f0 = f_end[i] - n_faces[i]
        out[int(step_id)] = Mesh(verts[v0:v_end[i]].astype(np.float64),
                                 faces[f0:f_end[i]].astype(np.int64))
    return out


def save_meshes(key: str, meshes: dict[int, Mesh]) -> Path | None:
    """Write the meshes atomically; returns the entry path, or None if the cache is not writable."""
    folder = cache_dir()
    ids = np.array(sorted(meshes), dtype=np.int64)
    parts = [meshes[int(i)] for i in ids]
    arrays = {
        "ids": ids,
        "n_verts": np.array([len(m.vertices) for m in parts], dtype=np.int64),
        "n_faces": np.array([len(m.faces) for m in parts], dtype=np.int64),
        "verts": np.concatenate([m.vertices for m in parts]) if parts else np.zeros((0, 3)),
        "faces": (np.concatenate([m.faces for m in parts]) if parts else np.zeros((0, 3))).astype(np.int32),
    }
    target = folder / f"{key}.npz"
    return target if write_atomic(target, lambda fh: np.savez(fh, **arrays)) else None
