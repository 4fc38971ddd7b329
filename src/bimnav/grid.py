"""The occupancy grid the planners search, in metres.

Conventions (the same as ROS map_server / Nav2):

* ``origin`` is the world (x, y) of the **lower-left corner** of the grid, in metres.
* Row 0 is the **top** row (largest y), as in an image; column 0 is the left column (smallest x).
* The centre of cell ``(row, col)`` is at
  ``x = origin_x + (col + 0.5) * resolution`` and
  ``y = origin_y + (rows - row - 0.5) * resolution``.
* Cells are ``(row, col)`` int tuples or ``(N, 2)`` int arrays; points are ``(x, y)`` floats.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import InputError, MissionError

NO_OBJECT = -1


@dataclass
class Grid:
    """A floor plan raster.

    Attributes
    ----------
    resolution : float
        Cell size in metres.
    origin : tuple of float
        World (x, y) of the lower-left corner of the grid.
    walkable : ndarray of bool, shape (rows, cols)
        Floor the robot could stand on, before inflation by its radius: inside the walkable
        area and not occupied by any obstacle.
    labels : ndarray of int32, shape (rows, cols)
        Id of the object occupying each cell (index into ``objects``), -1 for none.
        Doors that are open carry their label but stay walkable.
    objects : list
        The :class:`bimnav.scene.SceneObject` list the labels index.
    """

    resolution: float
    origin: tuple[float, float]
    walkable: np.ndarray
    labels: np.ndarray
    objects: list[Any] = field(default_factory=list)
    storey: str | None = None
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.resolution) and self.resolution > 0):
            raise InputError(f"resolution must be a positive number of metres, got {self.resolution!r}")
        self.walkable = np.ascontiguousarray(self.walkable, dtype=bool)
        self.labels = np.ascontiguousarray(self.labels, dtype=np.int32)
        if self.walkable.ndim != 2 or self.walkable.shape != self.labels.shape:
            raise InputError("walkable and labels must be 2-D arrays of the same shape")
        self.origin = (float(self.origin[0]), float(self.origin[1]))

    @property
    def shape(self) -> tuple[int, int]:
        return self.walkable.shape

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) in metres, for ``matplotlib.imshow(extent=...)``."""
        rows, cols = self.shape
        x0, y0 = self.origin
        return x0, x0 + cols * self.resolution, y0, y0 + rows * self.resolution

    @property
    def obstacle(self) -> np.ndarray:
        """Cells that are not walkable (real obstacles and outside the floor)."""
        return ~self.walkable

    def world_to_cell(self, xy: Any) -> np.ndarray:
        """Map world points to (row, col) cells (vectorised; no bounds check).

        Examples
        --------
        >>> g = Grid(0.5, (0.0, 0.0), np.ones((4, 6), bool), np.full((4, 6), -1))
        >>> g.world_to_cell([(0.1, 0.1), (2.9, 1.9)]).tolist()
        [[3, 0], [0, 5]]
        """
        p = np.asarray(xy, dtype=float)
        col = np.floor((p[..., 0] - self.origin[0]) / self.resolution).astype(np.int64)
        row = self.shape[0] - 1 - np.floor((p[..., 1] - self.origin[1]) / self.resolution).astype(np.int64)
        return np.stack([row, col], axis=-1)

    def cell_to_world(self, rc: Any) -> np.ndarray:
        """Map (row, col) cells to the world (x, y) of their centres (vectorised).

        Examples
        --------
        >>> g = Grid(0.5, (1.0, 2.0), np.ones((4, 6), bool), np.full((4, 6), -1))
        >>> g.cell_to_world([(3, 0)]).tolist()
        [[1.25, 2.25]]
        """
        c = np.asarray(rc, dtype=float)
        x = self.origin[0] + (c[..., 1] + 0.5) * self.resolution
        y = self.origin[1] + (self.shape[0] - c[..., 0] - 0.5) * self.resolution
        return np.stack([x, y], axis=-1)

    def in_bounds(self, rc: Any) -> np.ndarray:
        c = np.asarray(rc)
        return (c[..., 0] >= 0) & (c[..., 0] < self.shape[0]) & (c[..., 1] >= 0) & (c[..., 1] < self.shape[1])

    def cell_of(self, xy: tuple[float, float], what: str = "point") -> tuple[int, int]:
        """The cell of one world point, or a :class:`MissionError` if it is off the map."""
        x, y = (float(v) for v in xy)
        if not (np.isfinite(x) and np.isfinite(y)):
            raise MissionError(f"{what} ({x}, {y}) is not a finite point")
        rc = self.world_to_cell((x, y))
        if not bool(self.in_bounds(rc)):
            x0, x1, y0, y1 = self.extent
            raise MissionError(
                f"{what} ({x:.2f}, {y:.2f}) is off the map",
                f"the map covers x {x0:.2f}..{x1:.2f} m, y {y0:.2f}..{y1:.2f} m",
            )
        return int(rc[0]), int(rc[1])

    def object_at(self, rc: tuple[int, int]) -> Any | None:
        label = int(self.labels[rc])
        return self.objects[label] if 0 <= label < len(self.objects) else None
