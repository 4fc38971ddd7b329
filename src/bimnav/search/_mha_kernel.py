"""The compiled Multi-Heuristic A* loops (shared and independent), after Aine et al. 2016.

Queue 0 is the anchor, keyed ``g + w1 * h0`` with a consistent h0: a geometric
distance (``anchor_kind``) or a per-cell table (``TABLE``, e.g. the walking distance);
queue i >= 1 is keyed ``g + w1 * hs[:, i - 1]`` with an inadmissible per-cell
heuristic. Each turn of the round-robin over i = 1..n:

1. stop with the goal if ``g(goal) <= w2 * OPEN_0.MinKey()`` (then
   ``g(goal) <= w1 * w2 * g*``, because ``OPEN_0.MinKey() <= w1 * g*``);
2. expand the top of queue i if ``OPEN_i.MinKey() <= w2 * OPEN_0.MinKey()``,
   else the top of the anchor.

The search has no path once the anchor queue is empty.

Lazy deletion: a queue entry is live only if its key still equals the state's
current key in that queue (the key is recomputed bit-for-bit from g) and the state
may still be in that queue. Like the A* kernel these return ``NEED_ROOM`` /
``PAUSED`` to their Python driver instead of growing arrays or reading clocks.

Performance note: in SMHA* the loops that drop dead entries from a queue top
run a few times per expansion, so they are written out in the kernel (and the
liveness test in the compaction loop) instead of living in ``inline="always"``
helpers that take the arrays. Numba inlines such helpers at the IR level and then
cannot prune the reference-count updates of their array arguments across the
helper's loop: every turn of the loop did about a dozen atomic NRT_incref /
NRT_decref calls, half of SMHA*'s run time on the benchmark floors. (An
``inline="always"`` helper with branches, called inside a loop, had the same
cost; ``push``/``pop`` and helpers taking one array inline cleanly.)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._grid8 import NEED_ROOM, NO_PATH, OK, PAUSED, ROOM, TABLE, heuristic, neighbour_offsets
from ._heap import CELL_MASK, heapify, order_key, pop, push, tie_item

# compact a queue once it holds this many times more entries than there are open states
_DEAD_RATIO = 4
_COMPACT_MIN = 4096


@njit(cache=True)
def fill_guide(hs, i, values, walkable):  # pragma: no cover - compiled
    """Write guide ``values`` into ``hs[:, :, i]`` (padded: a ring of zeros), 0 on blocked cells.

    Returns False if a walkable cell holds NaN or inf (the caller then raises the
    error of :func:`bimnav.search._common.per_cell_array`).
    """
    rows, cols = walkable.shape
    ok = True
    for c in range(cols + 2):
        hs[0, c, i] = 0.0
        hs[rows + 1, c, i] = 0.0
    for r in range(rows):
        hs[r + 1, 0, i] = 0.0
        hs[r + 1, cols + 1, i] = 0.0
        for c in range(cols):
            v = np.float64(values[r, c]) if walkable[r, c] else 0.0
            ok &= np.isfinite(v)
            hs[r + 1, c + 1, i] = v
    return ok


@njit(cache=True, inline="always")
def _anchor_h(s, h0, width, anchor_kind, goal_row, goal_col, diagonal_cost):  # pragma: no cover - compiled
    """h0 of state ``s``: from the table ``h0`` (``anchor_kind == TABLE``) or the geometric formula."""
    if anchor_kind == TABLE:
        return h0[s]
    row = s // width
    return heuristic(anchor_kind, row, s - row * width, goal_row, goal_col, diagonal_cost)


@njit(cache=True, inline="always")
def _smha_anchor_key(s, g, h0, w1, width, anchor_kind, goal_row, goal_col, diagonal_cost):  # pragma: no cover - compiled
    """The anchor key ``g + w1 * h0`` of state ``s``."""
    return g[s] + w1 * _anchor_h(s, h0, width, anchor_kind, goal_row, goal_col, diagonal_cost)


@njit(cache=True)
def _smha_compact(heaps, sizes, q, g, h0, hs, w1, in_anchor, closed_anchor, closed_inad, width,
                  anchor_kind, goal_row, goal_col, diagonal_cost):  # fmt: skip  # pragma: no cover - compiled
    """Drop every dead entry of SMHA* queue ``q`` and re-heapify.

    States expanded by one queue stay as dead entries in the others; when the
    anchor rarely expands, its heap would otherwise fill with them (millions on a
    2000x2000 floor) and every push and pop would touch a huge array.
    """
    kept = 0
    for i in range(sizes[q]):  # the liveness test of the kernel's top-dropping loops, written out likewise
        s = heaps[q, i, 1] & CELL_MASK
        if q == 0:
            live = in_anchor[s]
            key = _smha_anchor_key(s, g, h0, w1, width, anchor_kind, goal_row, goal_col, diagonal_cost)
        else:
            live = not (closed_inad[s] or closed_anchor[s])
            key = g[s] + w1 * hs[s, q - 1]
        if live and order_key(key) == heaps[q, i, 0]:
            heaps[q, kept, 0] = heaps[q, i, 0]
            heaps[q, kept, 1] = heaps[q, i, 1]
            kept += 1
    sizes[q] = kept
    heapify(heaps, q, kept)


@njit(cache=True, inline="always")
def _largest(sizes):  # pragma: no cover - compiled
    """``sizes.max()`` without a call into numba's array reductions (which cost two NRT calls a turn)."""
    biggest = sizes[0]
    for q in range(1, sizes.size):
        biggest = max(biggest, sizes[q])
    return biggest


@njit(cache=True)
def smhastar_run(
    free,
    width,
    goal,
    diagonal_cost,
    anchor_kind,
    h0,
    hs,
    turn_queue,
    w1,
    w2,
    allow_corner_cutting,
    g,
    parent,
    in_anchor,
    closed_anchor,
    closed_inad,
    heaps,
    sizes,
    turn,
    expansions,
    stop_at,
):  # pragma: no cover - compiled
    """Shared MHA* (SMHA*): one g / back-pointer table for all queues.

    Expanding a state takes it out of every queue (``in_anchor`` false, and the
    CLOSED flag of the side that expanded it); it is expanded at most once by the
    anchor (CLOSED_anchor) and at most once by the inadmissible queues together
    (CLOSED_inad). A successor whose g improves gets the new g and back-pointer even
    if closed; unless CLOSED_anchor it re-enters the anchor, and unless also
    CLOSED_inad it enters each queue i whose key is within ``w2`` of its anchor key.

    ``hs`` holds one column per *distinct* guide and queue ``q >= 1`` is keyed by
    column ``q - 1``; the round-robin runs over the caller's guides, turn ``i``
    (1..n) using queue ``turn_queue[i]``. Two equal guides would keep two queues
    with the same live entries in the same order, so sharing one queue
    expands exactly the same states and halves the heap work (the pipeline's two
    default guides coincide).

    Returns ``(status, turn, expansions)``; ``turn`` is the guide whose turn it is
    (1..n), to resume the round-robin.
    """
    n_inad = hs.shape[1]  # distinct guides = inadmissible queues
    n_turns = turn_queue.size - 1
    step, vertical, horizontal, drow, dcol = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    capacity = heaps.shape[1]
    n_open = 0  # states with in_anchor set: an upper bound on the live entries of any queue
    for i in range(in_anchor.size):
        n_open += in_anchor[i]
    while True:
        limit = _DEAD_RATIO * n_open + _COMPACT_MIN
        for q in range(n_inad + 1):
            if sizes[q] > limit:
                _smha_compact(heaps, sizes, q, g, h0, hs, w1, in_anchor, closed_anchor, closed_inad, width,
                              anchor_kind, goal_row, goal_col, diagonal_cost)  # fmt: skip
        # OPEN_0.MinKey(): drop dead anchor tops (written out here: see the module note)
        min_anchor = np.inf
        while sizes[0] > 0:
            s = heaps[0, 0, 1] & CELL_MASK
            if in_anchor[s]:
                key = _smha_anchor_key(s, g, h0, w1, width, anchor_kind, goal_row, goal_col, diagonal_cost)
                if order_key(key) == heaps[0, 0, 0]:
                    min_anchor = key
                    break
            sizes[0] = pop(heaps, 0, sizes[0])
        if g[goal] <= w2 * min_anchor:  # also when the anchor is empty (inf) and the goal was reached
            return (OK if g[goal] < np.inf else NO_PATH), turn, expansions
        if _largest(sizes) + ROOM > capacity:
            return NEED_ROOM, turn, expansions
        if expansions >= stop_at:
            return PAUSED, turn, expansions
        # OPEN_turn.MinKey(), the same way
        inad = turn_queue[turn]
        min_turn = np.inf
        while sizes[inad] > 0:
            s = heaps[inad, 0, 1] & CELL_MASK
            if not (closed_inad[s] or closed_anchor[s]):
                key = g[s] + w1 * hs[s, inad - 1]
                if order_key(key) == heaps[inad, 0, 0]:
                    min_turn = key
                    break
            sizes[inad] = pop(heaps, inad, sizes[inad])
        queue = inad if min_turn <= w2 * min_anchor else 0
        turn = turn + 1 if turn < n_turns else 1
        s = heaps[queue, 0, 1] & CELL_MASK
        sizes[queue] = pop(heaps, queue, sizes[queue])
        if queue == 0:
            closed_anchor[s] = True
        else:
            closed_inad[s] = True
        if in_anchor[s]:
            n_open -= 1
        in_anchor[s] = False  # out of every queue; the top entries die lazily
        expansions += 1
        gs = g[s]
        row = s // width
        col = s - row * width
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
            candidate = gs + cost
            if candidate < g[t] and not closed_anchor[t]:
                g[t] = candidate
                parent[t] = s
                if anchor_kind == TABLE:
                    key0 = candidate + w1 * h0[t]
                else:
                    key0 = candidate + w1 * heuristic(
                        anchor_kind, row + drow[k], col + dcol[k], goal_row, goal_col, diagonal_cost
                    )
                item = tie_item(candidate, t)
                sizes[0] = push(heaps, 0, sizes[0], order_key(key0), item)
                if not in_anchor[t]:
                    n_open += 1
                in_anchor[t] = True
                if not closed_inad[t]:
                    for j in range(1, n_inad + 1):
                        key_j = candidate + w1 * hs[t, j - 1]
                        if key_j <= w2 * key0:
                            sizes[j] = push(heaps, j, sizes[j], order_key(key_j), item)
            elif candidate < g[t]:
                g[t] = candidate  # CLOSED_anchor: better g and back-pointer, no re-insertion
                parent[t] = s


@njit(cache=True, inline="always")
def _imha_min_key(heaps, sizes, q, g, h0, hs, w1, closed, width, anchor_kind, goal_row, goal_col,
                  diagonal_cost):  # fmt: skip  # pragma: no cover - compiled
    """Drop dead entries from the top of IMHA* queue ``q``; return its minimum key (inf if empty)."""
    while sizes[q] > 0:
        s = heaps[q, 0, 1] & CELL_MASK
        if not closed[q, s]:
            if q == 0:
                key = g[0, s] + w1 * _anchor_h(s, h0, width, anchor_kind, goal_row, goal_col, diagonal_cost)
            else:
                key = g[q, s] + w1 * hs[s, q - 1]
            if order_key(key) == heaps[q, 0, 0]:
                return key
        sizes[q] = pop(heaps, q, sizes[q])
    return np.inf


@njit(cache=True)
def imhastar_run(
    free,
    width,
    goal,
    diagonal_cost,
    anchor_kind,
    h0,
    hs,
    w1,
    w2,
    allow_corner_cutting,
    g,
    parent,
    closed,
    heaps,
    sizes,
    turn,
    expansions,
    stop_at,
):  # pragma: no cover - compiled
    """Independent MHA* (IMHA*): queue q is its own weighted A* with ``g[q]``, ``parent[q]``, ``closed[q]``.

    At its turn, search q (the inadmissible one or the anchor, as the ``w2`` test
    picks) ends the run if ``g_q(goal) <= w2 * OPEN_0.MinKey()``; its own
    back-pointers then give the path.

    Returns ``(status, turn, expansions, winner)`` with ``winner`` the search whose
    path reached the goal.
    """
    n_inad = hs.shape[1]
    step, vertical, horizontal, drow, dcol = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    capacity = heaps.shape[1]
    while True:
        min_anchor = _imha_min_key(heaps, sizes, 0, g, h0, hs, w1, closed, width, anchor_kind, goal_row, goal_col,
                                   diagonal_cost)  # fmt: skip
        if min_anchor == np.inf:
            return NO_PATH, turn, expansions, 0  # the anchor alone is a complete search
        min_turn = _imha_min_key(heaps, sizes, turn, g, h0, hs, w1, closed, width, anchor_kind, goal_row, goal_col,
                                 diagonal_cost)  # fmt: skip
        queue = turn if min_turn <= w2 * min_anchor else 0
        if g[queue, goal] <= w2 * min_anchor:
            return OK, turn, expansions, queue
        if sizes[queue] + ROOM > capacity:
            return NEED_ROOM, turn, expansions, 0
        if expansions >= stop_at:
            return PAUSED, turn, expansions, 0
        turn = turn + 1 if turn < n_inad else 1
        s = heaps[queue, 0, 1] & CELL_MASK
        sizes[queue] = pop(heaps, queue, sizes[queue])
        closed[queue, s] = True
        expansions += 1
        gs = g[queue, s]
        row = s // width
        col = s - row * width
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
            candidate = gs + cost
            if candidate < g[queue, t]:
                g[queue, t] = candidate
                parent[queue, t] = s
                if not closed[queue, t]:
                    if queue == 0 and anchor_kind == TABLE:
                        key = candidate + w1 * h0[t]
                    elif queue == 0:
                        key = candidate + w1 * heuristic(
                            anchor_kind, row + drow[k], col + dcol[k], goal_row, goal_col, diagonal_cost
                        )
                    else:
                        key = candidate + w1 * hs[t, queue - 1]
                    sizes[queue] = push(heaps, queue, sizes[queue], order_key(key), tie_item(candidate, t))
