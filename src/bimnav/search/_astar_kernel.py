"""The compiled A* loop shared by :func:`astar` and :func:`cost_astar`."""

from __future__ import annotations

import numpy as np
from numba import njit

from . import _heap
from ._grid8 import CLOCK_EVERY, MAX_EXPANSIONS, NO_PATH, OK, TIME_BUDGET, heuristic, neighbour_offsets, now, walk_back


@njit(cache=True)
def astar_kernel(
    free,
    width,
    start,
    goal,
    diagonal_cost,
    heuristic_kind,
    allow_corner_cutting,
    multiplier,
    use_multiplier,
    max_expansions,
    time_budget_s,
):  # pragma: no cover - compiled
    """A* over a padded, flattened walkable mask.

    The step into cell ``t`` costs 1 (orthogonal) or ``diagonal_cost``, times
    ``multiplier[t]`` when ``use_multiplier``. ``time_budget_s <= 0`` means no budget;
    the clock is read every ``CLOCK_EVERY`` expansions, starting when the kernel starts.

    Returns ``(status, cost, expansions, path)`` with the path as flat indices.
    """
    n = free.size
    g = np.full(n, np.inf)
    parent = np.full(n, -1, np.int32)
    closed = np.zeros(n, np.bool_)
    capacity = 4096
    keys = np.empty(capacity, np.float64)
    ties = np.empty(capacity, np.float32)
    items = np.empty(capacity, np.int32)
    step, vertical, horizontal = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    deadline = now() + time_budget_s if time_budget_s > 0 else np.inf

    g[start] = 0.0
    start_row = start // width
    h0 = heuristic(heuristic_kind, start_row, start - start_row * width, goal_row, goal_col, diagonal_cost)
    size = _heap.push(keys, ties, items, 0, h0, np.float32(0.0), np.int32(start))
    expansions = 0
    status = NO_PATH
    while size > 0:
        s = items[0]
        size = _heap.pop(keys, ties, items, size)
        if closed[s]:
            continue
        if s == goal:
            status = OK
            break
        if expansions >= max_expansions:
            status = MAX_EXPANSIONS
            break
        if deadline < np.inf and expansions % CLOCK_EVERY == 0 and now() > deadline:
            status = TIME_BUDGET
            break
        closed[s] = True
        expansions += 1
        row = s // width
        col = s - row * width
        gs = g[s]
        for k in range(8):
            t = s + step[k]
            if not free[t] or closed[t]:
                continue
            if k < 4:
                cost = 1.0
            else:
                if not allow_corner_cutting and not (free[s + vertical[k]] and free[s + horizontal[k]]):
                    continue
                cost = diagonal_cost
            if use_multiplier:
                cost *= multiplier[t]
            candidate = gs + cost
            if candidate < g[t]:
                g[t] = candidate
                parent[t] = s
                t_row = t // width
                h = heuristic(heuristic_kind, t_row, t - t_row * width, goal_row, goal_col, diagonal_cost)
                if size == keys.shape[0]:
                    keys = _heap.grown(keys, size)
                    ties = _heap.grown(ties, size)
                    items = _heap.grown(items, size)
                size = _heap.push(keys, ties, items, size, candidate + h, np.float32(-candidate), np.int32(t))
    if status == OK:
        return status, g[goal], expansions, walk_back(parent, start, goal)
    return status, np.inf, expansions, np.zeros(0, np.int64)
