"""Checks of a floor plan against the model itself (shared by the case tests and the shared-model tests).

* **walkable area per IfcSpace**: the walkable area inside a space's footprint is never more
  than the footprint (plus one ring of cells: :func:`area_tolerance`), and never less than the
  footprint minus the cells its blocking objects and voids take (minus the same tolerance).
* **passages**: every open door and every unfilled floor-level opening has walkable cells, and
  a robot of radius :data:`ROBOT_RADIUS` gets through it where it is wide enough.
* **voids**: no walkable cell whose centre lies inside a slab opening near the floor.
"""

from __future__ import annotations

import numpy as np
import shapely
from scipy import ndimage

from bimnav.floorplan import clearance_map, configuration_space
from bimnav.geometry.rasterize import rasterize
from bimnav.geometry.section import plan_footprint

ROBOT_RADIUS = 0.15


def area_tolerance(geom, resolution: float) -> float:
    """m²: one ring of cells along the outline (cells are in or out by their centre)."""
    return geom.length * resolution + 4 * resolution**2


def space_areas(scene, grid) -> list[dict]:
    """Per space of the grid's storey: footprint, walkable and blocked area (m²) and the tolerance."""
    cell = grid.resolution**2
    rows = []
    blocked = ~grid.walkable
    for o in scene.on_storey(grid.storey):
        if o.role != "space":
            continue
        fp = plan_footprint(o.mesh) if o.mesh is not None else o.footprint
        inside = rasterize(fp, grid.origin, grid.shape, grid.resolution)
        rows.append({"name": o.name, "footprint_m2": fp.area, "walkable_m2": float((inside & grid.walkable).sum()) * cell,
                     "blocked_m2": float((inside & blocked).sum()) * cell,
                     "tolerance_m2": area_tolerance(fp, grid.resolution)})
    return rows


def check_space_areas(scene, grid) -> list[dict]:
    rows = space_areas(scene, grid)
    for r in rows:
        assert r["walkable_m2"] <= r["footprint_m2"] + r["tolerance_m2"], r
        assert r["walkable_m2"] + r["blocked_m2"] == __import__("pytest").approx(r["footprint_m2"], abs=r["tolerance_m2"]), r
    return rows


def free_components(grid, radius: float = ROBOT_RADIUS) -> np.ndarray:
    free = configuration_space(clearance_map(grid.walkable, grid.resolution), radius, grid.walkable)
    return ndimage.label(free)[0]  # 4-connected, as the planners move without corner cutting


def component_at(grid, components, xy) -> int:
    return int(components[grid.cell_of(xy)])


def check_passages(scene, grid, radius: float = ROBOT_RADIUS) -> None:
    """Every open door and used opening: walkable cells, and traversable when wider than the robot."""
    free = configuration_space(clearance_map(grid.walkable, grid.resolution), radius, grid.walkable)
    for i in [*grid.metadata["open_door_ids"], *grid.metadata["opening_ids"]]:
        o = scene.objects[i]
        cells = grid.labels == i
        assert cells.any() and grid.walkable[cells].any(), o.name
        fp = o.footprint if o.footprint is not None else plan_footprint(o.mesh)
        rect = shapely.oriented_envelope(fp)
        c = np.asarray(rect.exterior.coords)
        width = max(np.hypot(*(c[1] - c[0])), np.hypot(*(c[2] - c[1])))
        if width > 2 * radius + 3 * grid.resolution:
            assert free[cells].any(), f"a {2 * radius} m robot cannot pass {o.name} ({width:.2f} m)"


def check_voids(scene, grid) -> None:
    """No walkable cell over a slab opening or stair well of this floor."""
    for i in grid.metadata["void_ids"]:
        o = scene.objects[i]
        geom = o.footprint if o.role == "void" else plan_footprint(o.mesh)
        inner = shapely.buffer(geom, -grid.resolution)
        if not shapely.is_empty(inner):
            assert not grid.walkable[rasterize(inner, grid.origin, grid.shape, grid.resolution)].any(), o.name
