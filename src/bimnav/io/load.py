"""``load(path)``: pick the reader by file type."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import InputError, UnsupportedFormatError
from ..scene import Scene

SUFFIXES = {
    ".json": "scene_json",
    ".yaml": "rosmap",
    ".yml": "rosmap",
    ".ifc": "ifc",
    ".gltf": "mesh",
    ".glb": "mesh",
    ".obj": "mesh",
}


def load(path: str | Path, **options: Any) -> Scene:
    """Load a building model into a :class:`~bimnav.scene.Scene`.

    Parameters
    ----------
    path
        ``.ifc`` (IFC2X3 / IFC4), ``.json`` (bimnav scene), ``.yaml`` (ROS map_server map),
        ``.gltf`` / ``.glb`` / ``.obj`` (meshes).
    **options
        Passed to the reader (e.g. ``progress=False`` or ``cache=False`` for IFC).
    """
    p = Path(path)
    if not p.exists():
        raise InputError(f"file not found: {p}", "check the path")
    if p.is_dir():
        raise InputError(f"{p} is a folder, not a model file")
    kind = SUFFIXES.get(p.suffix.lower())
    if kind is None:
        known = ", ".join(sorted(SUFFIXES))
        raise UnsupportedFormatError(f"unsupported file type {p.suffix or '(none)'!r} for {p.name}",
                                     f"bimnav reads {known}; convert FBX to glTF first (see README)")
    if kind == "scene_json":
        from .scene_json import load_scene_json

        return load_scene_json(p, **options)
    if kind == "rosmap":
        from .rosmap import load_rosmap

        return load_rosmap(p, **options)
    if kind == "ifc":
        from .ifc import load_ifc

        return load_ifc(p, **options)
    from .mesh import load_mesh

    return load_mesh(p, **options)
