"""Scene + storey + robot height band -> :class:`~bimnav.grid.Grid`.

What goes where (which role does what is :data:`bimnav.scene.ROLE_POLICY`):

* **floor area** — the storey's spaces (or its slabs where it has no space), cut to the slabs
  that carry them, plus the passage of every open door (the footprint of the opening the door
  fills, or the door's own footprint) and of every unfilled opening whose bottom is at most
  ``band.step_height`` above the floor. Spaces stop at wall faces, so passages join rooms.
  Whether a passage is wide enough for the robot is decided by the configuration space
  (:func:`bimnav.floorplan.configuration_space`), as for doors.
* **not floor** — voids: openings in slabs near the floor, the plan of stairs coming up from
  the storey below (the stair well), spaces whose floor is not at this level. Their cells are
  unlabelled and not walkable; a start or goal there is "not floor".
* **obstacles** — every element whose role blocks (obstacles, stairs, windows, curtain walls,
  railings, coverings, roofs) and every closed door, where its geometry lies inside the band
  ``floor + clearance .. floor + height``: the storey's own objects, objects without a storey,
  and objects of other storeys that reach into the band (a stair from the floor below, a
  double-height wall, a sloping roof, a low ceiling or duct: headroom). Roofs and coverings at
  or under the floor (a roof terrace's slab) do not block. A closed door blocks its whole opening.
* **labels** — the object in each occupied cell; open doors label their passage but stay walkable.
* **audit** — ``metadata["audit"]``: counts by class of what blocks, repels, opens a passage,
  is not floor, and what was skipped and why (:func:`floor_audit`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from ..errors import InputError, StoreyError
from ..geometry.rasterize import MAX_CELLS, grid_frame, rasterize, rasterize_objects
from ..grid import NO_OBJECT, Grid
from ..scene import ROLE_POLICY, Scene, SceneObject, roles_where
from .storey import floor_height, select_storey

#: Roles that block where their body is inside the band (from :data:`bimnav.scene.ROLE_POLICY`).
BLOCKING_ROLES: tuple[str, ...] = roles_where(blocks=True)
#: Roles that are floor area.
AREA_ROLES: tuple[str, ...] = roles_where(passable="floor")
#: Roofs and ceilings hang over the floor: they block where their underside is inside the band
#: (:func:`underside_footprint`), so a flat roof that is a roof storey's floor does not.
OVERHEAD_ROLES = ("roof",)
OVERHEAD_COVERINGS = ("CEILING", "ROOFING")
DOOR_STATES = ("open", "closed")
#: Default height of a sill or step the robot drives over, metres.
DEFAULT_STEP_HEIGHT = 0.03


@dataclass(frozen=True)
class Band:
    """The robot's height band, relative to the storey floor, in metres.

    An element is an obstacle where its geometry lies between ``floor + clearance`` and
    ``floor + height``; things lower than ``clearance`` (thresholds, rugs) are driven over.

    Examples
    --------
    ``step_height`` is the highest sill or step the robot drives over: an unfilled opening in a
    wall is a passage when its bottom is at most this far above the floor.

    >>> Band(height=1.0, clearance=0.05).absolute(3.1)
    (3.15, 4.1)
    """

    height: float = 1.0
    clearance: float = 0.05
    step_height: float = DEFAULT_STEP_HEIGHT

    def __post_init__(self) -> None:
        if not (np.isfinite(self.height) and np.isfinite(self.clearance) and np.isfinite(self.step_height)):
            raise InputError(f"robot height band must be finite numbers, got {self.height!r}, {self.clearance!r}, "
                             f"{self.step_height!r}")
        if self.clearance < 0 or self.height <= self.clearance:
            raise InputError(f"robot height {self.height} m must be above the floor clearance {self.clearance} m (>= 0)",
                             "e.g. --robot-height 1.0 --floor-clearance 0.05")
        if not 0 <= self.step_height < self.height:
            raise InputError(f"step height {self.step_height} m must be >= 0 and below the robot height {self.height} m",
                             "e.g. --step-height 0.03")

    def absolute(self, floor_z: float) -> tuple[float, float]:
        return round(floor_z + self.clearance, 9), round(floor_z + self.height, 9)


def door_state(obj: SceneObject, door_states: Mapping[str, str] | None) -> str:
    """``open`` or ``closed`` for a door: by GlobalId, name or family in ``door_states``, else ``"*"``, else its own."""
    if door_states:
        for key in (obj.global_id, obj.name, obj.family, "*"):
            if key and key in door_states:
                state = str(door_states[key]).strip().lower()
                if state not in DOOR_STATES:
                    raise InputError(f"door state for {key!r} must be 'open' or 'closed', got {state!r}")
                return state
    return (obj.state or "open").lower()


def check_door_states(scene: Scene, door_states: Mapping[str, str] | None) -> None:
    """Raise :class:`InputError` for a door key that matches no door (a typo would silently do nothing)."""
    if not door_states:
        return
    keys: set[str] = set()
    for o in scene.objects:
        if o.role == "door":
            keys.update(k for k in (o.global_id, o.name, o.family) if k)
    unknown = [k for k in door_states if k != "*" and k not in keys]
    if unknown:
        names = sorted({o.name or o.family for o in scene.objects if o.role == "door"})
        shown = ", ".join(repr(n) for n in names[:8]) + (" ..." if len(names) > 8 else "")
        raise InputError(f"no door matches {unknown[0]!r}",
                         f"use a door GlobalId, name or family; doors: {shown or 'none'}")


def _mesh_z_range(obj: SceneObject) -> tuple[float, float] | None:
    if obj.mesh is not None:
        return obj.mesh.z_range
    return obj.z_range


def _band_footprint(obj: SceneObject, z_lo: float, z_hi: float):
    """The part of an object's plan that lies inside the height band (None if none)."""
    if obj.mesh is not None:
        from ..geometry.section import band_footprint

        return band_footprint(obj.mesh, z_lo, z_hi)
    if obj.footprint is None:
        return None
    if obj.z_range is not None and (obj.z_range[1] < z_lo or obj.z_range[0] > z_hi):
        return None
    return obj.footprint


def _band_footprints(objects: list[SceneObject], z_lo: float, z_hi: float, use_cache: bool = True) -> list:
    """:func:`_band_footprint` of each object; mesh cuts go through the on-disk footprint cache."""
    from ..geometry.section import ALGORITHM_ID, band_footprint

    out: list = [None] * len(objects)
    with_mesh = [i for i, o in enumerate(objects) if o.mesh is not None and _overlaps(o.mesh.z_range, z_lo, z_hi)]
    overhead = [i for i in with_mesh if _overhead(objects[i])]
    for i in overhead:
        out[i] = underside_footprint(objects[i].mesh, z_lo, z_hi)
    with_mesh = [i for i in with_mesh if i not in set(overhead)]
    if with_mesh:
        cut = lambda mesh: band_footprint(mesh, z_lo, z_hi)  # noqa: E731
        meshes = [m for i in with_mesh if (m := objects[i].mesh) is not None]  # all of them: with_mesh has a mesh
        from ..geometry.footprint_cache import cached_footprints

        geoms = cached_footprints(meshes, f"band {z_lo:.6f} {z_hi:.6f} {ALGORITHM_ID}", cut, cache=use_cache)
        for i, g in zip(with_mesh, geoms, strict=True):
            out[i] = g
    for i, o in enumerate(objects):
        if o.mesh is None:
            out[i] = _band_footprint(o, z_lo, z_hi)
    return out


def _overhead(obj: SceneObject) -> bool:
    return obj.role in OVERHEAD_ROLES or (obj.role == "covering" and obj.predefined_type in OVERHEAD_COVERINGS)


def underside_footprint(mesh, z_lo: float, z_hi: float):
    """The plan of the downward-facing part of a mesh whose height lies in ``z_lo .. z_hi``:
    where a roof or ceiling (flat or sloped) comes down into the robot's band. None if nowhere.

    Examples
    --------
    >>> import trimesh
    >>> from bimnav.scene import Mesh
    >>> slab = trimesh.creation.box(extents=(2, 1, 0.2), transform=trimesh.transformations.translation_matrix((0, 0, 0.9)))
    >>> round(underside_footprint(Mesh(slab.vertices, slab.faces), 0.05, 1.0).area, 6)  # underside at 0.8 m
    2.0
    >>> underside_footprint(Mesh(slab.vertices, slab.faces), 0.85, 2.0) is None  # the robot stands on it
    True
    """
    import trimesh

    v = np.asarray(mesh.vertices, dtype=float)
    f = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3)
    if not len(f):
        return None
    tri = v[f]
    normal_z = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 2]
    f = f[normal_z < -1e-12]
    if not len(f):
        return None
    if v[f][:, :, 2].min() < z_lo:
        v, f = trimesh.intersections.slice_faces_plane(v, f, plane_normal=[0.0, 0.0, 1.0], plane_origin=[0, 0, z_lo])[:2]
    if len(f) and np.asarray(v)[np.asarray(f)][:, :, 2].max() > z_hi:
        v, f = trimesh.intersections.slice_faces_plane(v, f, plane_normal=[0.0, 0.0, -1.0], plane_origin=[0, 0, z_hi])[:2]
    f = np.asarray(f, dtype=np.int64).reshape(-1, 3)
    if not len(f):
        return None
    rings = np.asarray(v, dtype=float)[f][:, :, :2]
    rings = np.concatenate([rings, rings[:, :1]], axis=1)
    polys = shapely.polygons(rings)
    polys = polys[shapely.area(polys) > 1e-9]
    if not len(polys):
        return None
    geom = shapely.make_valid(shapely.union_all(polys))
    return None if shapely.is_empty(geom) or geom.area <= 1e-9 else geom


def _overlaps(z_range: tuple[float, float], z_lo: float, z_hi: float) -> bool:
    return z_range[1] >= z_lo and z_range[0] <= z_hi


def plan_area(obj: SceneObject):
    """The whole plan area of an object (spaces, slabs, door passages)."""
    if obj.footprint is not None:
        return obj.footprint
    if obj.mesh is not None:
        from ..geometry.section import plan_footprint

        return plan_footprint(obj.mesh)
    return None


def widen_through_wall(geom, extra: float):
    """The geometry plus its oriented bounding box lengthened by ``extra`` at both ends of its short axis.

    A door opening is a thin box through the wall; the rooms' spaces stop at the wall faces.
    Lengthening the box across the wall makes the passage overlap both rooms by ``extra``, so
    it stays connected at any resolution, without widening the passage along the wall.

    Examples
    --------
    >>> from shapely.geometry import box
    >>> [round(b, 6) for b in widen_through_wall(box(0, 0, 0.9, 0.1), 0.05).bounds]
    [0.0, -0.05, 0.9, 0.15]
    """
    rect = shapely.oriented_envelope(geom)
    if rect.geom_type != "Polygon":
        return geom
    c = np.asarray(rect.exterior.coords)[:4]
    e1, e2 = c[1] - c[0], c[2] - c[1]
    long_edge, short_edge = (e1, e2) if np.hypot(*e1) >= np.hypot(*e2) else (e2, e1)
    depth = float(np.hypot(*short_edge))
    if depth == 0:
        return geom
    across = short_edge / depth
    centre = c.mean(axis=0)
    half_long, half_short = 0.5 * long_edge, (0.5 * depth + extra) * across
    corners = [centre - half_long - half_short, centre + half_long - half_short,
               centre + half_long + half_short, centre - half_long + half_short]
    return shapely.union(geom, shapely.Polygon(corners))


def _door_passage(obj: SceneObject, z_lo: float, z_hi: float, extra: float):
    """Where an open door lets the robot through: its opening (footprint), else its own plan,
    lengthened across the wall by ``extra`` metres."""
    geom = plan_area(obj) if obj.footprint is not None else _band_footprint(obj, z_lo, z_hi) or plan_area(obj)
    return widen_through_wall(geom, extra) if _valid(geom) else geom


def _candidates(scene: Scene, storey_name: str | None, z_lo: float, z_hi: float) -> list[SceneObject]:
    """Objects that may block on this storey: its own, storey-less ones, and others reaching the band."""
    out = []
    for o in scene.objects:
        if storey_name is None or o.storey in (storey_name, None):
            out.append(o)
            continue
        zr = _mesh_z_range(o)
        if zr is not None and zr[1] >= z_lo and zr[0] <= z_hi:
            out.append(o)
    return out


def _valid(geom) -> bool:
    return geom is not None and not shapely.is_empty(geom)


#: A slab supports a storey's floor when its top lies this far (metres) below .. above the floor.
SUPPORT_BELOW, SUPPORT_ABOVE = 0.5, 0.3
#: Use the slabs to cut holes (stair wells, voids) only when they carry most of the spaces.
MIN_SUPPORT_COVERAGE = 0.5


def _on_supporting_slabs(scene: Scene, space_geoms: list, floor_z: float) -> tuple[list, str]:
    """Spaces cut to the slabs that carry the floor, so a void in the slab (a stair well under a
    gallery) is not floor even where a space spans it.

    Slabs of any storey count when their top lies near the floor. Where the slabs carry less than
    half of the spaces (a model with missing slabs), the spaces are used as they are.
    """
    support = []
    for o in scene.objects:
        if o.role != "slab":
            continue
        zr = _mesh_z_range(o)
        if zr is not None and floor_z - SUPPORT_BELOW <= zr[1] <= floor_z + SUPPORT_ABOVE:
            geom = plan_area(o)
            if _valid(geom):
                support.append(geom)
    if not support:
        return space_geoms, "spaces"
    spaces = shapely.union_all(space_geoms)
    carried = shapely.intersection(spaces, shapely.buffer(shapely.union_all(support), 0.02, join_style="mitre"))
    if spaces.area <= 0 or carried.area < MIN_SUPPORT_COVERAGE * spaces.area:
        return space_geoms, "spaces"
    return [carried], "spaces on slabs"


@dataclass
class FloorLayers:
    """What a floor plan is rasterised from, before rasterising: the frame and the geometry layers.

    :func:`floorplan` rasterises it in one go; :class:`bimnav.mission.LiveMap` keeps it to
    re-rasterise only the cells a scene change touches. ``open_doors``, ``passages`` (unfilled
    openings at floor level), ``voids`` and ``blocking`` are ``(object, plan geometry)`` pairs in
    scene order (later objects win a shared cell); ``area_geoms`` are the floor areas without
    the door passages.
    """

    storey_name: str | None
    floor_z: float
    z_lo: float
    z_hi: float
    step_height: float
    area_source: str
    area_geoms: list
    areas: list
    open_doors: list
    passages: list
    voids: list
    blocking: list
    skipped: list
    door_ids: list[int]
    closed_ids: list[int]
    origin: tuple[float, float]
    shape: tuple[int, int]
    resolution: float

    @property
    def area(self):
        """The walkable floor area: spaces or slabs plus door passages and openings, minus voids."""
        area = shapely.union_all(self.area_geoms + [g for _, g in self.open_doors] + [g for _, g in self.passages])
        if self.voids:
            area = shapely.difference(area, shapely.union_all([g for _, g in self.voids]))
        return area


def floor_layers(scene: Scene, *, storey: str | float | None = None, resolution: float = 0.05,
                 band: Band = Band(), door_states: Mapping[str, str] | None = None,
                 margin: float = 0.25, max_cells: int = MAX_CELLS,
                 progress: Callable[[str], None] | None = None, cache: bool = True) -> FloorLayers:
    """The layers :func:`floorplan` rasterises (same parameters; not for pre-rasterised scenes)."""
    if not (np.isfinite(resolution) and resolution > 0):
        raise InputError(f"resolution must be a positive number of metres, got {resolution!r}")
    check_door_states(scene, door_states)
    chosen = select_storey(scene, storey)
    storey_name = chosen.name if chosen else None
    objects = scene.on_storey(storey_name)
    floor_z = floor_height(scene, chosen)
    z_lo, z_hi = band.absolute(floor_z)

    skipped: list[tuple[SceneObject, str]] = []
    spaces = []
    for o in objects:
        if o.role != "space":
            continue
        zr = _mesh_z_range(o)
        if zr is not None and not (floor_z - SUPPORT_BELOW <= zr[0] <= floor_z + SUPPORT_ABOVE):
            skipped.append((o, "space without floor at this level"))
        else:
            spaces.append(o)
    if not spaces and skipped:  # no space at the floor level at all: a storey height off, not voids
        spaces, skipped = [o for o, _ in skipped], []
    areas = spaces or [o for o in objects if o.role == "slab"]
    area_geoms = [g for g in (plan_area(o) for o in areas) if _valid(g)]
    if not area_geoms:
        where = f"storey {storey_name!r}" if chosen else "the scene"
        raise StoreyError(f"{where} has no walkable area (no spaces, slabs or floor polygons)",
                          "add IfcSpace/IfcSlab elements or floor polygons, or choose another storey")

    area_source = "spaces" if spaces else "slabs"
    if spaces:
        area_geoms, area_source = _on_supporting_slabs(scene, area_geoms, floor_z)

    extra = max(resolution, 0.05)
    doors = [o for o in objects if o.role == "door"]
    open_doors: list[tuple[SceneObject, object]] = []
    closed_ids: list[int] = []
    for o in doors:
        if door_state(o, door_states) == "open":
            geom = door_passage(o, z_lo, z_hi, resolution)
            if _valid(geom):
                open_doors.append((o, geom))
        else:
            closed_ids.append(o.id)
    passages: list[tuple[SceneObject, object]] = []
    for o in objects:
        if o.role != "opening" or not _valid(o.footprint):
            continue
        bottom = o.z_range[0] if o.z_range is not None else floor_z
        if bottom <= floor_z + band.step_height + 1e-6:
            passages.append((o, widen_through_wall(o.footprint, extra)))
        else:
            skipped.append((o, "opening sill above the step height"))

    voids = _voids(scene, storey_name, floor_z, z_lo)

    candidates = [o for o in _candidates(scene, storey_name, z_lo, z_hi)
                  if o.role in BLOCKING_ROLES or (o.role == "door" and o.id in closed_ids)]
    if progress:
        progress(f"cutting {len(candidates)} objects at {z_lo:.2f}..{z_hi:.2f} m")
    cut = _band_footprints(candidates, z_lo, z_hi, use_cache=cache)
    climbable: dict[str, list[object]] = {}  # host GlobalId -> the passages through it (a low sill is driven over)
    for o, geom in passages:
        host = o.properties.get("Host.GlobalId")
        if host:
            climbable.setdefault(host, []).append(geom)
    blocking: list[tuple[SceneObject, object]] = []
    for o, geom in zip(candidates, cut, strict=True):
        geom = blocking_geometry(o, geom, climbable.get(o.global_id) if o.global_id else None)
        if geom is not None:
            blocking.append((o, geom))
        elif o.storey == storey_name or o.storey is None:
            skipped.append((o, "outside the height band"))

    layers = FloorLayers(storey_name=storey_name, floor_z=floor_z, z_lo=z_lo, z_hi=z_hi,
                         step_height=band.step_height, area_source=area_source, area_geoms=area_geoms, areas=areas,
                         open_doors=open_doors, passages=passages, voids=voids, blocking=blocking, skipped=skipped,
                         door_ids=[o.id for o in doors], closed_ids=closed_ids, origin=(0.0, 0.0), shape=(0, 0),
                         resolution=resolution)
    area = layers.area
    if shapely.is_empty(area):
        raise StoreyError(f"storey {storey_name!r} is all void (openings, stair wells)", "choose another storey")
    layers.origin, layers.shape = grid_frame(area.bounds, resolution, margin, max_cells)
    return layers


def door_passage(obj: SceneObject, z_lo: float, z_hi: float, resolution: float):
    """The passage an open door leaves at ``resolution`` (see :func:`_door_passage`)."""
    return _door_passage(obj, z_lo, z_hi, extra=max(resolution, 0.05))


def blocking_geometry(obj: SceneObject, geom, climbable: list | None = None):
    """What a blocking object occupies given its cut at the band (None: nothing).

    A stair blocks its whole plan (a ground robot neither climbs it nor drives under it); a
    closed door its whole opening; a wall's low sill under a floor-level opening
    (``climbable``) is driven over.
    """
    if obj.role == "stair" and _valid(geom):
        geom = plan_area(obj)
    if obj.role == "door" and obj.mesh is not None and _valid(obj.footprint):
        geom = shapely.union(geom, obj.footprint) if _valid(geom) else obj.footprint
    if _valid(geom) and climbable:
        geom = shapely.difference(geom, shapely.union_all(climbable))
    return geom if _valid(geom) and shapely.area(geom) > 0 else None


def layers_metadata(layers: FloorLayers, scene: Scene) -> dict:
    """The :attr:`Grid.metadata` of a floor plan rasterised from ``layers``."""
    blocking_ids = sorted({o.id for o, _ in layers.blocking})
    metadata = {"floor_z": layers.floor_z, "band": [layers.z_lo, layers.z_hi], "step_height": layers.step_height,
                "floor_area_from": layers.area_source,
                "blocking_ids": blocking_ids,
                "door_ids": list(layers.door_ids),
                "open_door_ids": [o.id for o, _ in layers.open_doors],
                "closed_door_ids": list(layers.closed_ids),
                "opening_ids": [o.id for o, _ in layers.passages],
                "void_ids": [o.id for o, _ in layers.voids],
                "stair_ids": [i for i in blocking_ids if scene.objects[i].role == "stair"],
                "window_ids": [i for i in blocking_ids if ROLE_POLICY[scene.objects[i].role].draw == "window"]}
    metadata["audit"] = floor_audit(scene, layers.storey_name, layers.blocking,
                                    [*layers.open_doors, *layers.passages], layers.voids, layers.skipped, layers.areas)
    return metadata


def floorplan(scene: Scene, *, storey: str | float | None = None, resolution: float = 0.05,
              band: Band = Band(), door_states: Mapping[str, str] | None = None,
              margin: float = 0.25, max_cells: int = MAX_CELLS,
              progress: Callable[[str], None] | None = None, cache: bool = True) -> Grid:
    """Rasterise one storey of a scene into a walkable mask and an object-label grid.

    Parameters
    ----------
    scene
        A loaded model (see :func:`bimnav.load`).
    storey
        Storey name or elevation in metres; None picks the lowest storey with walkable space.
    resolution
        Cell size in metres.
    band
        The robot's height band above the floor.
    door_states
        ``{GlobalId | name | family | "*": "open" | "closed"}``; doors are open by default.
    margin
        Metres of border around the floor area.
    progress
        Called with one-line messages about the work being done.
    cache
        Read band cuts from the on-disk footprint cache; False cuts afresh and replaces the
        entry (``--no-cache``, ``FloorConfig.cache``).

    Returns
    -------
    Grid
        ``walkable`` is floor area (spaces, or slabs where a storey has no spaces, plus open
        door passages) minus every obstacle inside the band; ``labels`` names the object in
        each occupied cell (open doors included, though they stay walkable). ``metadata`` has
        ``floor_z``, ``band`` (absolute z), ``blocking_ids``, ``door_ids``, ``open_door_ids``,
        ``closed_door_ids``, ``stair_ids`` and ``window_ids``.
    """
    if scene.raster is not None:
        return scene.raster
    layers = floor_layers(scene, storey=storey, resolution=resolution, band=band, door_states=door_states,
                          margin=margin, max_cells=max_cells, progress=progress, cache=cache)
    if progress:
        progress(f"rasterising {len(layers.blocking)} obstacles on a {layers.shape[0]} x {layers.shape[1]} grid "
                 f"at {resolution} m")
    return layers_grid(layers, scene)[0]


def layers_grid(layers: FloorLayers, scene: Scene) -> tuple[Grid, np.ndarray]:
    """Rasterise ``layers``: the floor plan and its floor-area mask (before obstacles)."""
    origin, shape, resolution = layers.origin, layers.shape, layers.resolution
    floor = rasterize(layers.area, origin, shape, resolution)
    labels = np.full(shape, NO_OBJECT, dtype=np.int32)
    passing = [*layers.open_doors, *layers.passages]
    rasterize_objects([g for _, g in passing], [o.id for o, _ in passing], origin, shape, resolution, labels)
    labels[~floor] = NO_OBJECT  # a passage labels only the floor it opens
    occupied = np.zeros(shape, dtype=bool)
    rasterize_objects([g for _, g in layers.blocking], [o.id for o, _ in layers.blocking], origin, shape, resolution,
                      labels, all_touched=True, covered=occupied)
    walkable = floor & ~occupied
    if not walkable.any():
        raise StoreyError("the floor plan has no walkable cell left after placing obstacles",
                          "check the robot height band and the resolution")
    grid = Grid(resolution=resolution, origin=origin, walkable=walkable, labels=labels,
                objects=scene.objects, storey=layers.storey_name, metadata=layers_metadata(layers, scene))
    return grid, floor


def band_cut(obj: SceneObject, z_lo: float, z_hi: float, use_cache: bool = True):
    """What one blocking object occupies on a floor cut at ``z_lo .. z_hi`` (None: nothing)."""
    return blocking_geometry(obj, _band_footprints([obj], z_lo, z_hi, use_cache)[0])


def _voids(scene: Scene, storey_name: str | None, floor_z: float, z_lo: float) -> list[tuple[SceneObject, object]]:
    """Holes in this floor: slab openings near the floor level (any storey's slab) and the plan
    of stairs that come up from below and end under the band (the stair well)."""
    out = []
    for o in scene.objects:
        zr = _mesh_z_range(o)
        if zr is None:
            continue
        near_floor = zr[1] >= floor_z - SUPPORT_BELOW and zr[0] <= floor_z + SUPPORT_ABOVE
        from_below = zr[0] < floor_z - SUPPORT_BELOW and floor_z - SUPPORT_BELOW <= zr[1] < z_lo
        if o.role == "void" and near_floor and _valid(o.footprint):
            out.append((o, o.footprint))
        elif o.role == "stair" and o.storey != storey_name and from_below:
            geom = plan_area(o)
            if _valid(geom):
                out.append((o, geom))
    return out


def _count(objects) -> dict[str, int]:
    counts: dict[str, int] = {}
    for o in objects:
        key = o.ifc_class or o.role
        counts[key] = counts.get(key, 0) + 1
    return dict(sorted(counts.items()))


def floor_audit(scene: Scene, storey_name: str | None, blocking: list, passages: list, voids: list,
                skipped: list[tuple[SceneObject, str]], areas: list[SceneObject]) -> dict:
    """What the floor plan made of the model: counts by class (or role) of the elements that
    ``block``, ``repel`` (blocking ones whose role emits), open a ``passage``, are floor
    (``floor``), take floor away (``not_floor``), and were ``skipped`` (by reason); plus the
    load-health counts of elements that gave no geometry."""
    used = {o.id for o, _ in blocking} | {o.id for o, _ in passages} | {o.id for o, _ in voids}
    used |= {o.id for o in areas} | {o.id for o, _ in skipped}
    reasons: dict[str, list[SceneObject]] = {}
    for o, why in skipped:
        reasons.setdefault(why, []).append(o)
    for o in scene.on_storey(storey_name):
        if o.id in used:
            continue
        if o.role == "ignore":
            reasons.setdefault("kept for identity only (role ignore)", []).append(o)
        elif o.role == "door":
            reasons.setdefault("door without a passage", []).append(o)
        elif o.role in AREA_ROLES:
            reasons.setdefault("not used as floor (spaces give the floor)", []).append(o)
        else:
            reasons.setdefault("not used on this floor", []).append(o)
    audit: dict[str, Any] = {
        "block": _count(o for o, _ in blocking),
        "repel": _count(o for o, _ in blocking if ROLE_POLICY[o.role].emits),
        "passage": _count(o for o, _ in passages),
        "floor": _count(areas),
        "not_floor": _count(o for o, _ in voids),
        "skipped": {why: _count(objs) for why, objs in sorted(reasons.items())},
    }
    health = scene.metadata.get("load_health")
    if health:
        for kind, why in (("failed", "geometry failed to load, whole model"), ("no_geometry", "no body geometry, whole model")):
            if health.get(kind):
                audit["skipped"][why] = dict(health[kind])
    return audit
