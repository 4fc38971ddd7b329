"""``load(path)``: pick the reader by file type."""

from __future__ import annotations

from collections.abc import Callable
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
        Passed to the reader (e.g. ``progress=False`` or ``cache=False``); every reader takes
        ``progress`` and ``cache``, meshes also ``up`` and ``scale``.

    Raises
    ------
    InputError
        A missing file, or an option the reader does not take (misspelt options never pass
        silently).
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
    reader = _reader(kind)
    _check_options(reader, options, p)
    return reader(p, **options)


def _reader(kind: str) -> Callable[..., Scene]:
    if kind == "scene_json":
        from .scene_json import load_scene_json

        return load_scene_json
    if kind == "rosmap":
        from .rosmap import load_rosmap

        return load_rosmap
    if kind == "ifc":
        from .ifc import load_ifc

        return load_ifc
    from .mesh import load_mesh

    return load_mesh


def _check_options(reader: Callable[..., Scene], options: dict[str, Any], path: Path) -> None:
    """Refuse options the reader does not take (a misspelt ``cahce=False`` must not be ignored)."""
    import inspect

    params = inspect.signature(reader).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values()):
        return
    known = sorted(n for n, p in params.items() if p.kind is inspect.Parameter.KEYWORD_ONLY
                   or (p.kind is inspect.Parameter.POSITIONAL_OR_KEYWORD and n != "path"))
    unknown = sorted(set(options) - set(known))
    if unknown:
        raise InputError(f"unknown load option(s) {', '.join(map(repr, unknown))} for {path.suffix} files",
                         f"{path.suffix} takes {', '.join(known) or 'no options'}")
