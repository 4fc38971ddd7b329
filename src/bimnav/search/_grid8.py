"""Shared compiled pieces of the 8-connected grid searches.

The kernels work on the walkable mask padded with one ring of blocked cells and
flattened (C order), so a neighbour is ``index + offset`` with no bounds checks.
Neighbours 0-3 are the orthogonal ones, 4-7 the diagonal ones; a diagonal step
``(dr, dc)`` cuts a corner unless both ``(dr, 0)`` and ``(0, dc)`` are walkable.

Each kernel writes that step rule out in its own neighbour loop on purpose: moving it into a
shared inlined function that takes the arrays makes numba add reference counting on every step
(measured: A* on the 1000x1000 office floor went from 110 ms to 300 ms).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jit  # noqa: F401  (numba cache directory, before any @njit)

# heuristic kinds, as the kernels see them
EUCLIDEAN, OCTILE, CHEBYSHEV, ZERO = 0, 1, 2, 3
HEURISTICS = {"euclidean": EUCLIDEAN, "octile": OCTILE, "chebyshev": CHEBYSHEV, "zero": ZERO}
# a heuristic read from a per-cell table instead of a formula (MHA*'s geodesic anchor)
TABLE = 4

# outcomes, as SearchResult.status names them (index = code)
OK, NO_PATH, MAX_EXPANSIONS, TIME_BUDGET = 0, 1, 2, 3
STATUS_NAMES = ("ok", "no_path", "max_expansions", "time_budget")
# a kernel returning one of these wants the driver to act and call it again
NEED_ROOM, PAUSED = 10, 11
# free heap/stack slots a kernel needs before it expands a state (one per neighbour)
ROOM = 9


@njit(cache=True)
def neighbour_offsets(width):  # pragma: no cover - compiled
    """Flat offsets of the 8 neighbours, of their vertical and horizontal parts, and their row/col steps."""
    dr = np.array([-1, 1, 0, 0, -1, -1, 1, 1], dtype=np.int64)
    dc = np.array([0, 0, -1, 1, -1, 1, -1, 1], dtype=np.int64)
    step = dr * width + dc
    vertical = dr * width
    horizontal = dc
    return step, vertical, horizontal, dr, dc


@njit(cache=True, inline="always")
def heuristic(kind, row, col, goal_row, goal_col, diagonal_cost):  # pragma: no cover - compiled
    """Distance estimate from (row, col) to the goal, in cells."""
    dr = float(abs(row - goal_row))
    dc = float(abs(col - goal_col))
    if kind == EUCLIDEAN:
        return math.sqrt(dr * dr + dc * dc)
    if kind == OCTILE:
        return max(dr, dc) + (diagonal_cost - 1.0) * min(dr, dc)
    if kind == CHEBYSHEV:
        return max(dr, dc)
    return 0.0


@njit(cache=True)
def walk_back(parent, start, goal):  # pragma: no cover - compiled
    """Flat indices from ``start`` to ``goal`` following ``parent`` links back from the goal."""
    n = 1
    node = goal
    while node != start:
        node = parent[node]
        n += 1
    path = np.empty(n, np.int64)
    node = goal
    for i in range(n - 1, -1, -1):
        path[i] = node
        node = parent[node]
    return path
