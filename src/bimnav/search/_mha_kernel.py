"""The compiled Multi-Heuristic A* loops (shared and independent), after Aine et al. 2016.

Queue 0 is the anchor (key ``g + w1 * h0`` with the consistent geometric h0); queues
1..n use the inadmissible per-cell heuristics ``hs[i - 1]`` (key ``g + w1 * h_i``).
One pass of the outer loop visits the inadmissible queues round-robin; for each it
expands from that queue if its minimum key is within ``w2`` times the anchor's,
else from the anchor. The search stops with the goal as soon as
``g(goal) <= w2 * OPEN_0.MinKey()``, which with the anchor's
``OPEN_0.MinKey() <= w1 * g*`` gives ``g(goal) <= w1 * w2 * g*``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import _heap
from ._grid8 import CLOCK_EVERY, MAX_EXPANSIONS, NO_PATH, OK, TIME_BUDGET, heuristic, neighbour_offsets, now, walk_back

_VERSION_SHIFT = 32
_INDEX_MASK = (1 << 32) - 1


@njit(cache=True)
def _queues(n_queues, capacity):  # pragma: no cover - compiled
    keys = np.empty((n_queues, capacity), np.float64)
    ties = np.empty((n_queues, capacity), np.float32)
    items = np.empty((n_queues, capacity), np.int64)
    sizes = np.zeros(n_queues, np.int64)
    return keys, ties, items, sizes


@njit(cache=True)
def smhastar_kernel(
    free,
    width,
    start,
    goal,
    diagonal_cost,
    anchor_kind,
    hs,
    w1,
    w2,
    allow_corner_cutting,
    max_expansions,
    time_budget_s,
):  # pragma: no cover - compiled
    """Shared MHA* (SMHA*): one g and back-pointer for all queues.

    A state leaves every queue when expanded; it is expanded at most once by the
    anchor (CLOSED_anchor) and at most once by any inadmissible queue (CLOSED_inad).
    Lazy deletion uses a per-state version, bumped whenever the state's g changes or
    it is expanded; a queue entry is live only while its version is current.

    Returns ``(status, cost, expansions, path)``.
    """
    n = free.size
    n_inad = hs.shape[0]
    g = np.full(n, np.inf)
    parent = np.full(n, -1, np.int32)
    version = np.zeros(n, np.int64)
    closed_anchor = np.zeros(n, np.bool_)
    closed_inad = np.zeros(n, np.bool_)
    keys, ties, items, sizes = _queues(n_inad + 1, 4096)
    step, vertical, horizontal = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    deadline = now() + time_budget_s if time_budget_s > 0 else np.inf

    g[start] = 0.0
    start_row = start // width
    h_start = heuristic(anchor_kind, start_row, start - start_row * width, goal_row, goal_col, diagonal_cost)
    sizes[0] = _heap.push(keys[0], ties[0], items[0], 0, w1 * h_start, np.float32(0.0), np.int64(start))
    for i in range(1, n_inad + 1):
        sizes[i] = _heap.push(keys[i], ties[i], items[i], 0, w1 * hs[i - 1, start], np.float32(0.0), np.int64(start))

    expansions = 0
    status = NO_PATH
    running = True
    while running:
        for i in range(1, n_inad + 1):
            min_anchor = _min_key(keys, ties, items, sizes, 0, version)
            if min_anchor == np.inf:
                # the anchor has nothing left: every reachable state was expanded
                status = OK if g[goal] < np.inf else NO_PATH
                running = False
                break
            if g[goal] <= w2 * min_anchor:
                status = OK
                running = False
                break
            if expansions >= max_expansions:
                status = MAX_EXPANSIONS
                running = False
                break
            if deadline < np.inf and expansions % CLOCK_EVERY == 0 and now() > deadline:
                status = TIME_BUDGET
                running = False
                break
            queue = i if _min_key(keys, ties, items, sizes, i, version) <= w2 * min_anchor else 0
            s = np.int64(items[queue, 0] & _INDEX_MASK)
            if queue == 0:
                closed_anchor[s] = True
            else:
                closed_inad[s] = True
            version[s] += 1  # leaves every queue
            expansions += 1
            gs = g[s]
            for k in range(8):
                t = s + step[k]
                if not free[t] or closed_anchor[t]:
                    continue
                if k < 4:
                    cost = 1.0
                else:
                    if not allow_corner_cutting and not (free[s + vertical[k]] and free[s + horizontal[k]]):
                        continue
                    cost = diagonal_cost
                candidate = gs + cost
                if candidate < g[t]:
                    g[t] = candidate
                    parent[t] = s
                    version[t] += 1
                    item = (version[t] << _VERSION_SHIFT) | t
                    t_row = t // width
                    key0 = candidate + w1 * heuristic(
                        anchor_kind, t_row, t - t_row * width, goal_row, goal_col, diagonal_cost
                    )
                    if sizes.max() == keys.shape[1]:
                        keys = _heap.grown_rows(keys)
                        ties = _heap.grown_rows(ties)
                        items = _heap.grown_rows(items)
                    tie = np.float32(-candidate)
                    sizes[0] = _heap.push(keys[0], ties[0], items[0], sizes[0], key0, tie, item)
                    if not closed_inad[t]:
                        for j in range(1, n_inad + 1):
                            key_j = candidate + w1 * hs[j - 1, t]
                            if key_j <= w2 * key0:
                                sizes[j] = _heap.push(keys[j], ties[j], items[j], sizes[j], key_j, tie, item)
    if status == OK:
        return status, g[goal], expansions, walk_back(parent, start, goal)
    return status, np.inf, expansions, np.zeros(0, np.int64)


@njit(cache=True)
def _min_key(keys, ties, items, sizes, queue, version):  # pragma: no cover - compiled
    """Drop dead entries from the top of ``queue``; its minimum key (inf if empty)."""
    while sizes[queue] > 0:
        item = items[queue, 0]
        if (item >> _VERSION_SHIFT) == version[item & _INDEX_MASK]:
            return keys[queue, 0]
        sizes[queue] = _heap.pop(keys[queue], ties[queue], items[queue], sizes[queue])
    return np.inf


@njit(cache=True)
def imhastar_kernel(
    free,
    width,
    start,
    goal,
    diagonal_cost,
    anchor_kind,
    hs,
    w1,
    w2,
    allow_corner_cutting,
    max_expansions,
    time_budget_s,
):  # pragma: no cover - compiled
    """Independent MHA* (IMHA*): every queue runs its own search with its own g, back-pointers, CLOSED.

    Search i terminates the whole run when ``g_i(goal) <= w2 * OPEN_0.MinKey()`` at its
    turn, returning its own path. Lazy deletion: an entry is live while its state is
    not closed in that search and its key equals the state's current key there.

    Returns ``(status, cost, expansions, path)``.
    """
    n = free.size
    n_queues = hs.shape[0] + 1
    g = np.full((n_queues, n), np.inf)
    parent = np.full((n_queues, n), -1, np.int32)
    closed = np.zeros((n_queues, n), np.bool_)
    keys, ties, items, sizes = _queues(n_queues, 4096)
    step, vertical, horizontal = neighbour_offsets(width)
    goal_row = goal // width
    goal_col = goal - goal_row * width
    deadline = now() + time_budget_s if time_budget_s > 0 else np.inf

    for q in range(n_queues):
        g[q, start] = 0.0
        key = _imha_key(q, start, 0.0, w1, hs, anchor_kind, width, goal_row, goal_col, diagonal_cost)
        sizes[q] = _heap.push(keys[q], ties[q], items[q], 0, key, np.float32(0.0), np.int64(start))

    expansions = 0
    status = NO_PATH
    winner = 0
    running = True
    while running:
        for i in range(1, n_queues):
            min_anchor = _imha_min_key(keys, ties, items, sizes, 0, g, closed, w1, hs,
                                       anchor_kind, width, goal_row, goal_col, diagonal_cost)  # fmt: skip
            if min_anchor == np.inf:
                status = NO_PATH  # the anchor alone is a complete search
                running = False
                break
            min_i = _imha_min_key(keys, ties, items, sizes, i, g, closed, w1, hs,
                                  anchor_kind, width, goal_row, goal_col, diagonal_cost)  # fmt: skip
            queue = i if min_i <= w2 * min_anchor else 0
            if g[queue, goal] <= w2 * min_anchor:
                status = OK
                winner = queue
                running = False
                break
            if expansions >= max_expansions:
                status = MAX_EXPANSIONS
                running = False
                break
            if deadline < np.inf and expansions % CLOCK_EVERY == 0 and now() > deadline:
                status = TIME_BUDGET
                running = False
                break
            s = items[queue, 0]
            sizes[queue] = _heap.pop(keys[queue], ties[queue], items[queue], sizes[queue])
            closed[queue, s] = True
            expansions += 1
            gs = g[queue, s]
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
                        key = _imha_key(queue, t, candidate, w1, hs, anchor_kind, width,
                                        goal_row, goal_col, diagonal_cost)  # fmt: skip
                        if sizes[queue] == keys.shape[1]:
                            keys = _heap.grown_rows(keys)
                            ties = _heap.grown_rows(ties)
                            items = _heap.grown_rows(items)
                        sizes[queue] = _heap.push(
                            keys[queue], ties[queue], items[queue], sizes[queue], key, np.float32(-candidate), t
                        )
    if status == OK:
        return status, g[winner, goal], expansions, walk_back(parent[winner], start, goal)
    return status, np.inf, expansions, np.zeros(0, np.int64)


@njit(cache=True, inline="always")
def _imha_key(queue, s, gs, w1, hs, anchor_kind, width, goal_row, goal_col, diagonal_cost):  # pragma: no cover
    if queue > 0:
        return gs + w1 * hs[queue - 1, s]
    row = s // width
    return gs + w1 * heuristic(anchor_kind, row, s - row * width, goal_row, goal_col, diagonal_cost)


@njit(cache=True)
def _imha_min_key(keys, ties, items, sizes, queue, g, closed, w1, hs,
                  anchor_kind, width, goal_row, goal_col, diagonal_cost):  # fmt: skip  # pragma: no cover
    """Drop dead entries from the top of ``queue`` (closed there, or superseded); its minimum key."""
    while sizes[queue] > 0:
        s = items[queue, 0]
        if not closed[queue, s]:
            key = _imha_key(queue, s, g[queue, s], w1, hs, anchor_kind, width,
                            goal_row, goal_col, diagonal_cost)  # fmt: skip
            if key == keys[queue, 0]:
                return key
        sizes[queue] = _heap.pop(keys[queue], ties[queue], items[queue], sizes[queue])
    return np.inf
