"""Configuration space: where the centre of a round robot may be, and the mission cells checked against it."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ..errors import MissionError, NoPathError
from ..grid import Grid


def clearance_map(walkable: np.ndarray, resolution: float) -> np.ndarray:
    """Distance in metres from each walkable cell centre to the nearest non-walkable cell centre.

    Non-walkable cells get 0. Cells outside the array count as non-walkable, so a map edge is a wall.

    Examples
    --------
    >>> clearance_map(np.ones((1, 5), bool), 1.0).tolist()
    [[1.0, 1.0, 1.0, 1.0, 1.0]]
    """
    padded = np.pad(walkable, 1, constant_values=False)
    dist = ndimage.distance_transform_edt(padded)[1:-1, 1:-1]
    return (dist * resolution).astype(np.float32)


def _nearest_free_hint(grid: Grid, traversable: np.ndarray, cell: tuple[int, int]) -> str:
    if not traversable.any():
        return "no cell is far enough from obstacles for this robot radius; try a smaller --robot-radius"
    _, (rows, cols) = ndimage.distance_transform_edt(~traversable, return_indices=True)
    near = (int(rows[cell]), int(cols[cell]))
    x, y = grid.cell_to_world(near)
    return f"the nearest free point is ({x:.2f}, {y:.2f})"


def _no_floor_reason(grid: Grid, xy: tuple[float, float]) -> str:
    """Why a point without an object is not floor: the void it lies in, else outside the floor area."""
    import shapely

    point = shapely.Point(float(xy[0]), float(xy[1]))
    for i in grid.metadata.get("void_ids", []):
        obj = grid.objects[i]
        geom = obj.footprint if obj.role == "void" else None
        if obj.role == "stair":
            from .build import plan_area

            geom = plan_area(obj)
        if geom is not None and geom.buffer(grid.resolution).contains(point):
            what = "stair well" if obj.role == "stair" else "opening in the floor"
            return f"over a {what}: {obj.name or obj.family!s}"
    return "outside the walkable floor"


def configuration_space(clearance: np.ndarray, robot_radius: float, walkable: np.ndarray) -> np.ndarray:
    """Cells where the centre of a round robot of ``robot_radius`` metres may be.

    An obstacle cell counts as its centre point, so a cell is traversable when its clearance
    (:func:`clearance_map`) is greater than the radius; with radius 0 it is ``walkable``.

    Examples
    --------
    >>> w = np.ones((5, 5), bool); w[2, 2] = False
    >>> configuration_space(clearance_map(w, 1.0), 1.2, w)[1:4, 1:4].astype(int).tolist()
    [[1, 0, 1], [0, 0, 0], [1, 0, 1]]
    >>> int(configuration_space(clearance_map(w, 1.0), 0.0, w).sum())
    24
    """
    return clearance > robot_radius if robot_radius > 0 else walkable.copy()


def mission_cells(grid: Grid, traversable: np.ndarray, start_xy: tuple[float, float],
                  goal_xy: tuple[float, float], allow_corner_cutting: bool = False
                  ) -> tuple[tuple[int, int], tuple[int, int]]:
    """Start and goal cells, checked: on the map, on free floor, reachable by the robot.

    Reachable as the planners move: without corner cutting a diagonal step needs both
    orthogonal cells free, so the floor is 4-connected; with it, 8-connected.
    """
    cells = []
    for what, xy in (("start", start_xy), ("goal", goal_xy)):
        rc = grid.cell_of(xy, what)
        if not grid.walkable[rc]:
            obj = grid.object_at(rc)
            inside = f"inside {obj.family!r}" if obj is not None else f"not floor ({_no_floor_reason(grid, xy)})"
            raise MissionError(f"{what} ({xy[0]:.2f}, {xy[1]:.2f}) is {inside}", _nearest_free_hint(grid, traversable, rc))
        if not traversable[rc]:
            raise MissionError(f"{what} ({xy[0]:.2f}, {xy[1]:.2f}) is closer to an obstacle than the robot radius",
                               _nearest_free_hint(grid, traversable, rc))
        cells.append(rc)
    if cells[0] == cells[1]:
        # A zero-length "path" has no length ratio, ADO gain or bound to report: refuse it
        # before anything is written, as a mistake in the mission, not a plan.
        apart = float(np.hypot(goal_xy[0] - start_xy[0], goal_xy[1] - start_xy[1]))
        raise MissionError(f"start and goal are the same cell ({apart:.3f} m apart, cells of {grid.resolution:g} m): "
                           "there is nothing to plan", "choose a goal at least one cell away from the start")
    structure = np.ones((3, 3), bool) if allow_corner_cutting else None  # None: 4-connected
    components, _ = ndimage.label(traversable, structure=structure)
    if components[cells[0]] != components[cells[1]]:
        raise NoPathError(f"the goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f}) cannot be reached from the start",
                          "they lie in separate areas: check closed doors, the storey and the robot radius")
    return cells[0], cells[1]
