"""Configuration space: where the centre of a round robot may be."""

from __future__ import annotations

import numpy as np
from scipy import ndimage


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


def inflate(walkable: np.ndarray, resolution: float, robot_radius: float) -> np.ndarray:
    """Cells where a disc of ``robot_radius`` metres centred on the cell hits no obstacle.

    An obstacle cell is treated as its centre point, so a cell is traversable when its
    clearance is greater than the radius (with ``robot_radius=0`` this is ``walkable``).

    Examples
    --------
    >>> w = np.ones((5, 5), bool); w[2, 2] = False
    >>> inflate(w, 1.0, 1.2)[1:4, 1:4].astype(int).tolist()
    [[1, 0, 1], [0, 0, 0], [1, 0, 1]]
    >>> int(inflate(w, 1.0, 0.5).sum())
    24
    """
    if robot_radius <= 0:
        return walkable.copy()
    return clearance_map(walkable, resolution) > robot_radius
