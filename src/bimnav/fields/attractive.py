"""The attractive potential 0.5 * k_att * D_goal, with D_goal straight-line or walking distance."""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np

Attraction = Literal["geodesic", "euclidean"]


class Walk(NamedTuple):
    """The result of :func:`walking_distance` (float32 metres, and where the walk reaches)."""

    distance: np.ndarray
    length: np.ndarray
    reached: np.ndarray


def goal_distance(shape: tuple[int, int], goal: tuple[int, int], resolution: float) -> np.ndarray:
    """Euclidean distance in metres from every cell centre to the goal cell centre (float32)."""
    rows = np.arange(shape[0], dtype=np.float32)[:, None] - goal[0]
    cols = np.arange(shape[1], dtype=np.float32)[None, :] - goal[1]
    return (np.hypot(rows, cols) * np.float32(resolution)).astype(np.float32)


def walking_distance(walkable: np.ndarray, goal: tuple[int, int], resolution: float, *,
                     cost: np.ndarray | None = None,
                     allow_corner_cutting: bool = False) -> Walk:
    """Metres of the shortest 8-connected walk from every cell to the goal, and its length (float32).

    Round walls and through doors, as the planners move
    (:func:`bimnav.search.geodesic.geodesic_distance`); with ``cost`` (per metre, >= 1) the
    first array is the cheapest walk's cost and the second its length (without ``cost`` the
    two are equal). Cells the goal cannot be walked to
    from (obstacles, closed-off rooms; ``reached`` False) get the longest walking distance plus
    their straight-line distance, so the field stays finite and rises away from the reachable floor.

    Examples
    --------
    >>> free = np.ones((3, 5), bool); free[:2, 2] = False
    >>> d = walking_distance(free, (0, 4), 1.0).distance
    >>> round(float(d[0, 0]), 2), round(float(goal_distance((3, 5), (0, 4), 1.0)[0, 0]), 2)
    (6.83, 4.0)
    """
    from ..search.geodesic import geodesic_distance

    if cost is None:  # the walk's cost is its length: one array serves as both
        cells = geodesic_distance(walkable, goal, allow_corner_cutting=allow_corner_cutting, dtype=np.float32)
        length = None
    else:
        cells, length = geodesic_distance(walkable, goal, cost=cost, allow_corner_cutting=allow_corner_cutting,
                                          return_length=True, dtype=np.float32)
    reached = np.isfinite(cells)
    unreached = np.nonzero(~reached)

    def metres(out: np.ndarray) -> np.ndarray:  # in place
        if unreached[0].size:
            out[unreached] = 0.0
            far = float(out.max())
            out[unreached] = far + np.hypot(unreached[0] - goal[0], unreached[1] - goal[1])
        out *= np.float32(resolution)
        return out

    distance = metres(cells)
    return Walk(distance, distance if length is None else metres(length), reached)


def attractive_field(shape: tuple[int, int], goal: tuple[int, int], resolution: float,
                     k_att: float = 1.0, *, distance: np.ndarray | None = None) -> np.ndarray:
    """``0.5 * k_att * D_goal``; D_goal is ``distance`` (metres) if given, else the Euclidean distance.

    Examples
    --------
    >>> attractive_field((1, 3), (0, 0), 1.0, k_att=2.0).tolist()
    [[0.0, 1.0, 2.0]]
    """
    d = goal_distance(shape, goal, resolution) if distance is None else distance
    return (np.float32(0.5 * k_att) * d).astype(np.float32)
