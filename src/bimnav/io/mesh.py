"""Triangle-mesh models (glTF / GLB, OBJ) to a :class:`~bimnav.scene.Scene` through trimesh.

A mesh file has geometry and names but no building semantics, so bimnav reads what it can:

* **objects** — one :class:`~bimnav.scene.SceneObject` per scene-graph node with geometry
  (OBJ: per group), with the node's world transform applied. The node name is the object name;
  the family is the name without copy suffixes (``Chair.001`` -> ``Chair``) and, for
  Revit-style ``Family:Type:Id`` names, ``Family:Type``.
* **roles** — from words in the name: ``floor``/``slab``/``ground`` -> ``slab``, ``door`` ->
  ``door``, ``window`` -> ``window``, ``stair``/``step``/``ramp`` -> ``stair``,
  ``roof`` -> ``roof`` and ``ceiling`` -> ``covering`` (both block where their underside comes
  into the robot's band), ``space`` -> ``space``; everything else is an obstacle.
* **walkable area** — the nodes named as floors. Without any, the lowest upward-facing
  horizontal faces of the whole model (an extra object ``floor (derived)``); when those cover
  less than a quarter of the model's plan (no floor modelled at all), the convex hull of the
  model's plan at its lowest point.
* **axes** — bimnav is z-up. glTF is y-up by its specification and is converted
  (``(x, y, z) -> (x, -z, y)``). OBJ has no convention (Blender writes y-up, IfcConvert z-up):
  ``up="auto"`` picks the axis with the most horizontal area at its low end (the floor).
* **units** — glTF is in metres; OBJ is taken as metres unless ``scale`` says otherwise.

Meshes have no storeys: the floor plan is cut at the lowest floor.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Literal

import numpy as np
import shapely

from ..errors import InputError, UnsupportedFormatError
from ..scene import Mesh, Role, Scene, SceneObject
from .ifc_roles import split_revit_name, strip_ids

UpAxis = Literal["auto", "y", "z"]

ROLE_WORDS: tuple[tuple[Role, tuple[str, ...]], ...] = (
    ("stair", ("stair", "step", "ramp", "escalator")),
    ("door", ("door",)),
    ("window", ("window",)),
    ("roof", ("roof",)),
    ("covering", ("ceiling",)),
    ("slab", ("floor", "slab", "ground")),
    ("space", ("space", "ifcspace")),
)
_Y_UP_TO_Z_UP = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])  # (x, y, z) -> (x, -z, y)
_COPY_SUFFIX = re.compile(r"([._-](\d+|[0-9a-f]{6}))+$")
_MIN_FLOOR_SHARE = 0.25


def load_mesh(path: str | Path, *, up: UpAxis = "auto", scale: float = 1.0, progress: Any = None,
              cache: Any = None) -> Scene:
    """Read a glTF / GLB / OBJ file into a scene of meshes in world metres, z up.

    Parameters
    ----------
    path
        ``.gltf``, ``.glb`` or ``.obj``.
    up
        The file's up axis: ``"y"``, ``"z"`` or ``"auto"`` (glTF: always y, by its specification;
        OBJ: detected, see the module notes).
    scale
        Metres per file unit (OBJ files in millimetres: 0.001).
    progress, cache
        Accepted for symmetry with :func:`bimnav.io.ifc.load_ifc`; meshes load in one step.

    Raises
    ------
    InputError, UnsupportedFormatError
        Missing, empty or unreadable files, files without triangles, a bad ``up`` or ``scale``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gltf", ".glb", ".obj"):
        raise UnsupportedFormatError(f"{path.name} is not a glTF, GLB or OBJ file",
                                     "convert other mesh formats (FBX, DAE) to glTF first; see docs/ifc.md")
    if up not in ("auto", "y", "z"):
        raise InputError(f"up axis must be 'auto', 'y' or 'z', got {up!r}")
    if not (np.isfinite(scale) and scale > 0):
        raise InputError(f"scale must be a positive number of metres per unit, got {scale!r}")
    if not path.is_file():
        raise InputError(f"file not found: {path}", "check the path")
    if path.stat().st_size == 0:
        raise InputError(f"{path.name} is empty", "export the model again")
    parts = _read_parts(path)
    is_gltf = suffix in (".gltf", ".glb")
    axis = "y" if is_gltf and up == "auto" else (up if up != "auto" else detect_up_axis([v for _, v, _ in parts]))
    objects: list[SceneObject] = []
    for name, vertices, faces in parts:
        v = vertices @ _Y_UP_TO_Z_UP.T if axis == "y" else vertices
        v = v * scale
        role = role_from_name(name)
        objects.append(SceneObject(
            id=len(objects), family=family_from_name(name), role=role, name=name,
            mesh=Mesh(np.ascontiguousarray(v, dtype=np.float64), np.ascontiguousarray(faces, dtype=np.int64)),
            tags=("stair",) if role == "stair" else (),
            predefined_type="CEILING" if role == "covering" else None,
        ))
    floor_source = "named floors"
    if not any(o.role in ("slab", "space") for o in objects):
        footprint, z, floor_source = derived_floor([o.mesh for o in objects if o.role != "ignore" and o.mesh is not None])
        objects.append(SceneObject(id=len(objects), family="floor (derived)", role="slab", name="floor (derived)",
                                   description=floor_source, footprint=footprint, z_range=(z, z)))
    return Scene(objects=objects, storeys=[], source=str(path), format="mesh", schema=suffix.lstrip("."),
                 metadata={"up_axis": axis, "scale": scale, "floor": floor_source})


def _read_parts(path: Path) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, world vertices in file axes, faces) per node with triangles."""
    import trimesh

    try:
        if path.suffix.lower() == ".obj":
            loaded = trimesh.load(str(path), force="scene", split_groups=True, group_material=False)
        else:
            loaded = trimesh.load(str(path), force="scene")
    except Exception as exc:
        reason = str(exc).split("\n")[0][:120] or type(exc).__name__
        raise InputError(f"{path.name} is not a readable mesh file ({reason})",
                         "export it again as glTF 2.0 (.glb)") from None
    assert isinstance(loaded, trimesh.Scene)  # force="scene" always gives a Scene
    parts = []
    for node in loaded.graph.nodes_geometry:
        transform, geometry_name = loaded.graph[node]
        geometry = loaded.geometry.get(geometry_name)
        faces = getattr(geometry, "faces", None)
        if geometry is None or faces is None or len(faces) == 0:
            continue  # points, lines
        vertices = np.asarray(geometry.vertices, dtype=np.float64)
        vertices = vertices @ np.asarray(transform[:3, :3]).T + np.asarray(transform[:3, 3])
        name = str(node)
        parts.append((name, vertices, np.asarray(faces, dtype=np.int64)))
    if not parts:
        raise InputError(f"{path.name} has no triangle meshes", "export the model's surfaces as triangles")
    return parts


def role_from_name(name: str) -> Role:
    """The floor-plan role a mesh's name suggests (see the module notes).

    Examples
    --------
    >>> [role_from_name(n) for n in ("Floor:Simple floor:1", "Doors_IntSgl", "FloorLamp", "Chair.001")]
    ['slab', 'door', 'obstacle', 'obstacle']
    """
    lowered = name.lower()
    for role, words in ROLE_WORDS:
        if any(re.search(rf"(?<![a-z]){w}s?(?![a-z])", lowered) for w in words):
            return role
    return "obstacle"


def family_from_name(name: str) -> str:
    """The family of a mesh node: its name without copy suffixes, Revit names as ``Family:Type``.

    Examples
    --------
    >>> family_from_name("Chair.001"), family_from_name("Furniture_Piano:1370x600x1170mm:293961_0908ae")
    ('Chair', 'Furniture_Piano:1370x600x1170mm')
    >>> family_from_name("M_Toilet Paper Holder:9184:9184:247606"), family_from_name("Stool (2)")
    ('M_Toilet Paper Holder', 'Stool')
    """
    base = _COPY_SUFFIX.sub("", name.strip()) or name.strip() or "mesh"
    revit = split_revit_name(base) or split_revit_name(name)
    return revit[0] if revit else (strip_ids(base) or base)


def detect_up_axis(vertex_sets: list[np.ndarray]) -> str:
    """``"y"`` or ``"z"``: the axis whose low end carries more axis-facing area (the floor)."""
    scores = {}
    for axis, k in (("y", 1), ("z", 2)):
        lo = min(float(v[:, k].min()) for v in vertex_sets)
        hi = max(float(v[:, k].max()) for v in vertex_sets)
        others = [i for i in range(3) if i != k]
        low_points = np.concatenate([v[v[:, k] <= lo + 0.05 * max(hi - lo, 1e-9)][:, others] for v in vertex_sets])
        # the plan hull of the model's low slice along this axis: a floor is wide, a wall face is not
        scores[axis] = shapely.convex_hull(shapely.multipoints(low_points)).area if len(low_points) >= 3 else 0.0
    return "y" if scores["y"] > scores["z"] else "z"


def derived_floor(meshes: list[Mesh]) -> tuple[Any, float, str]:
    """A floor for a model without named floors: (footprint, height, how it was found)."""
    all_v = np.concatenate([m.vertices for m in meshes])
    hull = shapely.convex_hull(shapely.multipoints(all_v[:, :2]))
    tris = np.concatenate([m.vertices[m.faces] for m in meshes])  # (M, 3, 3)
    normal = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    length = np.linalg.norm(normal, axis=1)
    up = (length > 0) & (normal[:, 2] > 0.95 * np.where(length > 0, length, 1))
    if up.any():
        z = tris[up][:, :, 2].mean(axis=1)
        low = up.copy()
        low[up] = z <= z.min() + 0.05
        rings = tris[low][:, :, :2]
        floor = shapely.union_all(shapely.polygons(np.concatenate([rings, rings[:, :1]], axis=1)))
        if not floor.is_empty and hull.area > 0 and floor.area >= _MIN_FLOOR_SHARE * hull.area:
            return floor, float(z.min()), "lowest horizontal faces"
    return hull, float(all_v[:, 2].min()), "convex hull of the model"
