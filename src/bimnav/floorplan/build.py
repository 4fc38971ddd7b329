"""Scene + storey + robot height band -> :class:`~bimnav.grid.Grid`.

What goes where:

* **floor area** — the storey's spaces (or its slabs where it has no space), plus the passage
  of every open door: the footprint of the opening the door fills (IFC) or the door's own
  footprint. Spaces stop at wall faces, so the door passage is what joins two rooms.
* **obstacles** — every obstacle, stair, window and closed door whose geometry lies inside the
  band ``floor + clearance .. floor + height``: the storey's own objects, objects without a
  storey, and objects of other storeys that reach into the band (a stair from the floor below,
  a double-height wall). A closed door blocks its whole opening.
* **labels** — the object in each occupied cell; open doors label their passage but stay walkable.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import shapely

from ..errors import InputError, StoreyError
from ..grid import NO_OBJECT, Grid
from ..scene import Scene, SceneObject
from ..geometry.rasterize import MAX_CELLS, grid_frame, rasterize
from .storey import floor_height, select_storey

BLOCKING_ROLES = ("obstacle", "stair", "window")
AREA_ROLES = ("space", "slab")
DOOR_STATES = ("open", "closed")


@dataclass(frozen=True)
class Band:
    """The robot's height band, relative to the storey floor, in metres.

    An element is an obstacle where its geometry lies between ``floor + clearance`` and
    ``floor + height``; things lower than ``clearance`` (thresholds, rugs) are driven over.

    Examples
    --------
    >>> Band(height=1.0, clearance=0.05).absolute(3.1)
    (3.15, 4.1)
    """

    height: float = 1.0
    clearance: float = 0.05

    def __post_init__(self) -> None:
        if not (np.isfinite(self.height) and np.isfinite(self.clearance)):
            raise InputError(f"robot height band must be finite numbers, got {self.height!r}, {self.clearance!r}")
        if self.clearance < 0 or self.height <= self.clearance:
            raise InputError(f"robot height {self.height} m must be above the floor clearance {self.clearance} m (>= 0)",
                             "e.g. --robot-height 1.0 --floor-clearance 0.05")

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
    keys = set()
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
    if with_mesh:
        cut = lambda mesh: band_footprint(mesh, z_lo, z_hi)  # noqa: E731
        meshes = [objects[i].mesh for i in with_mesh]
        from ..geometry.footprint_cache import cached_footprints

        geoms = cached_footprints(meshes, f"band {z_lo:.6f} {z_hi:.6f} {ALGORITHM_ID}", cut, cache=use_cache)
        for i, g in zip(with_mesh, geoms, strict=True):
            out[i] = g
    for i, o in enumerate(objects):
        if o.mesh is None:
            out[i] = _band_footprint(o, z_lo, z_hi)
    return out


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
    if not (np.isfinite(resolution) and resolution > 0):
        raise InputError(f"resolution must be a positive number of metres, got {resolution!r}")
    check_door_states(scene, door_states)
    chosen = select_storey(scene, storey)
    storey_name = chosen.name if chosen else None
    objects = scene.on_storey(storey_name)
    floor_z = floor_height(scene, chosen)
    z_lo, z_hi = band.absolute(floor_z)

    spaces = [o for o in objects if o.role == "space"]
    areas = spaces or [o for o in objects if o.role == "slab"]
    area_geoms = [g for g in (plan_area(o) for o in areas) if _valid(g)]
    if not area_geoms:
        where = f"storey {storey_name!r}" if chosen else "the scene"
        raise StoreyError(f"{where} has no walkable area (no spaces, slabs or floor polygons)",
                          "add IfcSpace/IfcSlab elements or floor polygons, or choose another storey")

    area_source = "spaces" if spaces else "slabs"
    if spaces:
        area_geoms, area_source = _on_supporting_slabs(scene, area_geoms, floor_z)

    doors = [o for o in objects if o.role == "door"]
    open_doors: list[tuple[SceneObject, object]] = []
    closed_ids: list[int] = []
    for o in doors:
        if door_state(o, door_states) == "open":
            geom = _door_passage(o, z_lo, z_hi, extra=max(resolution, 0.05))
            if _valid(geom):
                open_doors.append((o, geom))
        else:
            closed_ids.append(o.id)

    candidates = [o for o in _candidates(scene, storey_name, z_lo, z_hi)
                  if o.role in BLOCKING_ROLES or (o.role == "door" and o.id in closed_ids)]
    if progress:
        progress(f"cutting {len(candidates)} objects at {z_lo:.2f}..{z_hi:.2f} m")
    cut = _band_footprints(candidates, z_lo, z_hi, use_cache=cache)
    blocking: list[tuple[SceneObject, object]] = []
    for o, geom in zip(candidates, cut, strict=True):
        if o.role == "stair" and _valid(geom):
            geom = plan_area(o)  # a ground robot neither climbs a stair nor drives under it
        if o.role == "door" and o.mesh is not None and _valid(o.footprint):
            geom = shapely.union(geom, o.footprint) if _valid(geom) else o.footprint  # the whole opening
        if _valid(geom):
            blocking.append((o, geom))

    area = shapely.union_all(area_geoms + [g for _, g in open_doors])
    origin, shape = grid_frame(area.bounds, resolution, margin, max_cells)
    if progress:
        progress(f"rasterising {len(blocking)} obstacles on a {shape[0]} x {shape[1]} grid at {resolution} m")
    floor = rasterize(area, origin, shape, resolution)
    labels = np.full(shape, NO_OBJECT, dtype=np.int32)
    for o, geom in open_doors:
        labels[rasterize(geom, origin, shape, resolution)] = o.id
    occupied = np.zeros(shape, dtype=bool)
    for o, geom in blocking:
        cells = rasterize(geom, origin, shape, resolution, all_touched=True)
        labels[cells] = o.id
        occupied |= cells
    walkable = floor & ~occupied
    if not walkable.any():
        raise StoreyError("the floor plan has no walkable cell left after placing obstacles",
                          "check the robot height band and the resolution")
    blocking_ids = sorted({o.id for o, _ in blocking})
    return Grid(resolution=resolution, origin=origin, walkable=walkable, labels=labels,
                objects=scene.objects, storey=storey_name,
                metadata={"floor_z": floor_z, "band": [z_lo, z_hi], "floor_area_from": area_source,
                          "blocking_ids": blocking_ids,
                          "door_ids": [o.id for o in doors],
                          "open_door_ids": [o.id for o, _ in open_doors],
                          "closed_door_ids": closed_ids,
                          "stair_ids": [i for i in blocking_ids if scene.objects[i].role == "stair"],
                          "window_ids": [i for i in blocking_ids if scene.objects[i].role == "window"]})
