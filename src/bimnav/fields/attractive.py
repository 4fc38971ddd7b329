"""The attractive potential 0.5 * k_att * D_goal."""

from __future__ import annotations

import numpy as np


def goal_distance(shape: tuple[int, int], goal: tuple[int, int], resolution: float) -> np.ndarray:
    """Euclidean distance in metres from every cell centre to the goal cell centre (float32)."""
    rows = np.arange(shape[0], dtype=np.float32)[:, None] - goal[0]
    cols = np.arange(shape[1], dtype=np.float32)[None, :] - goal[1]
    return (np.hypot(rows, cols) * np.float32(resolution)).astype(np.float32)


def attractive_field(shape: tuple[int, int], goal: tuple[int, int], resolution: float,
                     k_att: float = 1.0) -> np.ndarray:
    """``0.5 * k_att * D_goal`` with D_goal the Euclidean distance to the goal in metres.

    Examples
    --------
    >>> attractive_field((1, 3), (0, 0), 1.0, k_att=2.0).tolist()
    [[0.0, 1.0, 2.0]]
    """
    return (np.float32(0.5 * k_att) * goal_distance(shape, goal, resolution)).astype(np.float32)
