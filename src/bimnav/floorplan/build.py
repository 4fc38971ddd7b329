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
from .rasterize import MAX_CELLS, grid_frame, rasterize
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
        from .section import band_footprint

        return band_footprint(obj.mesh, z_lo, z_hi)
    if obj.footprint is None:
        return None
    if obj.z_range is not None and (obj.z_range[1] < z_lo or obj.z_range[0] > z_hi):
        return None
    return obj.footprint


def _plan(obj: SceneObject):
    """The whole plan area of an object (spaces, slabs, door passages)."""
    if obj.footprint is not None:
        return obj.footprint
    if obj.mesh is not None:
        from .section import plan_footprint

        return plan_footprint(obj.mesh)
    return None


def _door_passage(obj: SceneObject, z_lo: float, z_hi: float):
    """Where an open door lets the robot through: its opening (footprint), else its own plan."""
    return _plan(obj) if obj.footprint is not None else _band_footprint(obj, z_lo, z_hi) or _plan(obj)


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


def floorplan(scene: Scene, *, storey: str | float | None = None, resolution: float = 0.05,
              band: Band = Band(), door_states: Mapping[str, str] | None = None,
              margin: float = 0.25, max_cells: int = MAX_CELLS,
              progress: Callable[[str], None] | None = None) -> Grid:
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
    area_geoms = [g for g in (_plan(o) for o in areas) if _valid(g)]
    if not area_geoms:
        where = f"storey {storey_name!r}" if chosen else "the scene"
        raise StoreyError(f"{where} has no walkable area (no spaces, slabs or floor polygons)",
                          "add IfcSpace/IfcSlab elements or floor polygons, or choose another storey")

    doors = [o for o in objects if o.role == "door"]
    open_doors: list[tuple[SceneObject, object]] = []
    closed_ids: list[int] = []
    for o in doors:
        if door_state(o, door_states) == "open":
            geom = _door_passage(o, z_lo, z_hi)
            if _valid(geom):
                open_doors.append((o, geom))
        else:
            closed_ids.append(o.id)

    candidates = _candidates(scene, storey_name, z_lo, z_hi)
    if progress:
        progress(f"cutting {len(candidates)} objects at {z_lo:.2f}..{z_hi:.2f} m")
    blocking: list[tuple[SceneObject, object]] = []
    for o in candidates:
        closed = o.role == "door" and o.id in closed_ids
        if o.role in BLOCKING_ROLES or closed:
            geom = _band_footprint(o, z_lo, z_hi)
            if closed and o.footprint is not None and o.mesh is not None:
                geom = shapely.union_all([g for g in (geom, o.footprint) if _valid(g)]) if _valid(geom) else o.footprint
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
                metadata={"floor_z": floor_z, "band": [z_lo, z_hi],
                          "blocking_ids": blocking_ids,
                          "door_ids": [o.id for o in doors],
                          "open_door_ids": [o.id for o, _ in open_doors],
                          "closed_door_ids": closed_ids,
                          "stair_ids": [i for i in blocking_ids if scene.objects[i].role == "stair"],
                          "window_ids": [i for i in blocking_ids if scene.objects[i].role == "window"]})
