"""The compiled walking-distance transform: Dial's bucket Dijkstra with integer step costs.

Integer step costs let the open set be a ring of ``largest step + 1`` buckets (every pending
distance lies within one step of the current one) instead of a binary heap, so a cell costs
O(1). Each bucket is a FIFO list of entries in one append-only pool; an entry whose cell has
since been reached more cheaply is skipped when it comes up (lazy deletion).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ._grid8 import neighbour_offsets

UNREACHED = np.iinfo(np.int64).max
POOL_FULL = -1


@njit(cache=True)
def chamfer_dijkstra(free, width, source, orthogonal, diagonal, density, weighted, allow_corner_cutting,
                     dist, walked, pool):  # fmt: skip  # pragma: no cover - compiled
    """Integer 8-connected distances from ``source`` over the padded flat mask ``free``.

    A step between cells ``a`` and ``b`` costs ``orthogonal`` or ``diagonal`` units, times
    ``(density[a] + density[b]) / 2`` (rounded) when ``weighted``. Diagonal steps obey the
    searches' corner rule. ``dist`` (int64, one per padded cell) must hold ``UNREACHED``; on
    return it holds the distance of every cell reachable from ``source``. ``pool`` (int32) holds
    the queue entries. When ``weighted``, ``walked`` (int64, one per padded cell) receives the
    unweighted length, in the same units, of each cell's cheapest walk. Returns the number of
    cells reached, or ``POOL_FULL`` if the pool ran out
    (the caller retries with a larger pool; a cell is queued once per improvement, at most
    eight times).
    """
    largest = diagonal
    if weighted:
        top = 1.0
        for i in range(free.size):
            if free[i] and density[i] > top:
                top = density[i]
        largest = np.int64(diagonal * np.float64(top) + 1.0)
    buckets = largest + 1
    head = np.full(buckets, -1, dtype=np.int32)
    tail = np.full(buckets, -1, dtype=np.int32)
    nxt = np.empty(pool.size, dtype=np.int32)
    step, vertical, horizontal, _, _ = neighbour_offsets(width)
    dist[source] = 0
    if weighted:
        walked[source] = 0
    pool[0] = source
    nxt[0] = -1
    head[0] = 0
    tail[0] = 0
    used = 1
    pending = 1
    reached = 0
    current = 0
    b = 0
    while pending > 0:
        e = head[b]
        if e == -1:
            current += 1
            b = b + 1 if b + 1 < buckets else 0
            continue
        head[b] = nxt[e]
        if nxt[e] == -1:
            tail[b] = -1
        pending -= 1
        s = pool[e]
        if dist[s] != current:
            continue  # reached more cheaply since this entry was queued
        reached += 1
        half_s = 0.5 * np.float64(density[s]) if weighted else 0.0
        for k in range(8):
            t = s + step[k]
            if not free[t]:
                continue
            if k < 4:
                w = orthogonal
            else:
                if not allow_corner_cutting and not (free[s + vertical[k]] and free[s + horizontal[k]]):
                    continue
                w = diagonal
            length = w
            if weighted:
                w = np.int64(w * (half_s + 0.5 * np.float64(density[t])) + 0.5)
            nd = current + w
            if nd >= dist[t]:
                continue
            if used == pool.size:
                return POOL_FULL
            dist[t] = nd
            if weighted:
                walked[t] = walked[s] + length
            pool[used] = t
            nxt[used] = -1
            nb = nd % buckets
            if tail[nb] == -1:
                head[nb] = used
            else:
                nxt[tail[nb]] = used
            tail[nb] = used
            used += 1
            pending += 1
    return reached


@njit(cache=True)
def fill_density(values, walkable, out, top):  # pragma: no cover - compiled
    """Copy ``values`` into the padded flat ``out`` (1 off the floor).

    Returns False if a walkable cell's value is NaN or outside ``[1, top]``.
    """
    rows, cols = walkable.shape
    width = cols + 2
    ok = True
    for i in range(out.size):
        out[i] = 1.0
    for r in range(rows):
        for c in range(cols):
            if walkable[r, c]:
                v = np.float64(values[r, c])
                ok &= 1.0 <= v <= top  # False for NaN too
                out[(r + 1) * width + c + 1] = v
    return ok


@njit(cache=True)
def units_to_cells(units, rows, cols, per_cell, out):  # pragma: no cover - compiled
    """Unpad the flat integer ``units`` into ``out`` (rows, cols): ``units / per_cell``, inf if unreached."""
    width = cols + 2
    for r in range(rows):
        for c in range(cols):
            u = units[(r + 1) * width + c + 1]
            out[r, c] = np.inf if u == UNREACHED else u / per_cell
