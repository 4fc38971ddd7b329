"""The compiled A* loop shared by :func:`astar` and :func:`cost_astar`.

Besides the heap, the kernel keeps a LIFO stack of states whose f equals the f of
the state being expanded. With a consistent heuristic nothing open can have a
smaller f, so those states may be expanded straight away, skipping a heap push and
pop each; popping the deepest first is the larger-g tie-break. In pyastar2d's
integer cost model most successors qualify, which makes this the main speed-up
there.
"""

from __future__ import annotations

from numba import njit

from ._grid8 import NEED_ROOM, NO_PATH, OK, PAUSED, ROOM, TABLE, heuristic, neighbour_offsets
from ._heap import CELL_MASK, order_key, pop, push, tie_item


@njit(cache=True)
def astar_run(
    free,
    width,
    goal,
    diagonal_cost,
    heuristic_kind,
    h_table,
    allow_corner_cutting,
    multiplier,
    use_multiplier,
    g,
    parent,
    closed,
    heaps,
    size,
    stack,
    depth,
    expansions,
    stop_at,
):  # pragma: no cover - compiled
    """Run A* on prepared state until it ends or needs the driver.

    ``free`` is the padded, flattened walkable mask (width ``width``); ``g``,
    ``parent``, ``closed`` are per-cell state, ``heaps[0, :size]`` the open heap and
    ``stack[:depth]`` the equal-f stack (the start goes there first). A step into
    cell ``t`` costs 1 or ``diagonal_cost``, times ``multiplier[t]`` if
    ``use_multiplier``. With ``heuristic_kind == TABLE`` the heuristic of cell ``t`` is
    ``h_table[t]`` (a consistent per-cell distance, e.g. the walking distance).

    Returns ``(status, size, depth, expansions)``: ``OK`` (goal reached), ``NO_PATH``
    (open list empty), ``NEED_ROOM`` (grow ``heaps`` or ``stack`` and call again) or
    ``PAUSED`` (``expansions`` reached ``stop_at``; call again to go on).
    """
    step, vertical, horizontal, drow, dcol = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    heap_capacity = heaps.shape[1]
    stack_capacity = stack.shape[0]
    while size > 0 or depth > 0:
        if size + ROOM > heap_capacity or depth + ROOM > stack_capacity:
            return NEED_ROOM, size, depth, expansions
        if depth > 0:
            depth -= 1
            s = stack[depth]
        else:
            s = heaps[0, 0, 1] & CELL_MASK
            size = pop(heaps, 0, size)
        if closed[s]:
            continue
        if s == goal:
            return OK, size, depth, expansions
        if expansions >= stop_at:
            stack[depth] = s  # put it back on top: it is still the best open state
            return PAUSED, size, depth + 1, expansions
        closed[s] = True
        expansions += 1
        row = s // width
        col = s - row * width
        gs = g[s]
        if heuristic_kind == TABLE:
            fs = gs + h_table[s]
        else:
            fs = gs + heuristic(heuristic_kind, row, col, goal_row, goal_col, diagonal_cost)
        for k in range(8):
            t = s + step[k]
            if not free[t]:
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
                if heuristic_kind == TABLE:
                    f = candidate + h_table[t]
                else:
                    f = candidate + heuristic(heuristic_kind, row + drow[k], col + dcol[k], goal_row, goal_col,
                                              diagonal_cost)  # fmt: skip
                if f <= fs:
                    stack[depth] = t
                    depth += 1
                else:
                    size = push(heaps, 0, size, order_key(f), tie_item(candidate, t))
    return NO_PATH, size, depth, expansions
