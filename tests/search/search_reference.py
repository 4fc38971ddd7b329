"""Independent references for the search tests: scipy's Dijkstra on the same grid graph.

The 8-connected graph is built with numpy / scipy.sparse, not with any bimnav code.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

ORTHOGONAL = [(-1, 0), (1, 0), (0, -1), (0, 1)]
DIAGONAL = [(-1, -1), (-1, 1), (1, -1), (1, 1)]


def _shifted(mask: np.ndarray, dr: int, dc: int) -> np.ndarray:
    """out[r, c] = mask[r + dr, c + dc], False outside."""
    rows, cols = mask.shape
    out = np.zeros_like(mask)
    r0, r1 = max(0, -dr), min(rows, rows - dr)
    c0, c1 = max(0, -dc), min(cols, cols - dc)
    out[r0:r1, c0:c1] = mask[r0 + dr : r1 + dr, c0 + dc : c1 + dc]
    return out


def grid_graph(walkable, diagonal_cost=math.sqrt(2), allow_corner_cutting=False, multiplier=None):
    """Sparse directed graph of the grid; edge u->v weighs step * multiplier[v]."""
    walkable = np.asarray(walkable, bool)
    rows, cols = walkable.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    mult = np.ones(walkable.shape) if multiplier is None else np.asarray(multiplier, float)
    src, dst, weight = [], [], []
    for (dr, dc), step in [(d, 1.0) for d in ORTHOGONAL] + [(d, diagonal_cost) for d in DIAGONAL]:
        ok = walkable & _shifted(walkable, dr, dc)
        if dr and dc and not allow_corner_cutting:
            ok &= _shifted(walkable, dr, 0) & _shifted(walkable, 0, dc)
        r, c = np.nonzero(ok)
        src.append(index[r, c])
        dst.append(index[r + dr, c + dc])
        weight.append(step * mult[r + dr, c + dc])
    n = rows * cols
    return coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)).tocsr()


def reference_cost(walkable, start, goal, **kwargs) -> float:
    """Optimal path cost from start to goal (inf if unreachable)."""
    graph = grid_graph(walkable, **kwargs)
    cols = np.asarray(walkable).shape[1]
    dist = dijkstra(graph, directed=True, indices=start[0] * cols + start[1])
    return float(dist[goal[0] * cols + goal[1]])


def assert_valid_path(path, walkable, start, goal, allow_corner_cutting=False):
    """Each step 8-adjacent, every cell walkable, no corner cutting, right endpoints."""
    walkable = np.asarray(walkable, bool)
    path = np.asarray(path)
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 1
    assert tuple(path[0]) == tuple(start) and tuple(path[-1]) == tuple(goal)
    assert walkable[path[:, 0], path[:, 1]].all(), "path crosses a blocked cell"
    steps = np.diff(path, axis=0)
    assert (np.abs(steps).max(axis=1) == 1).all(), "a step is not to an 8-neighbour"
    if not allow_corner_cutting:
        for (r, c), (dr, dc) in zip(path[:-1], steps):
            if dr and dc:
                assert walkable[r + dr, c] and walkable[r, c + dc], f"corner cut at {(r, c)} -> {(r + dr, c + dc)}"


def geometric_length(path, diagonal_cost=math.sqrt(2)) -> float:
    steps = np.abs(np.diff(np.asarray(path), axis=0))
    diag = int(((steps[:, 0] == 1) & (steps[:, 1] == 1)).sum())
    return (len(steps) - diag) + diag * diagonal_cost


def random_mission(draw, st, max_side=18):
    """(walkable, start, goal) drawn by hypothesis: random obstacles, free endpoints."""
    rows = draw(st.integers(1, max_side))
    cols = draw(st.integers(1, max_side))
    density = draw(st.sampled_from([0.0, 0.1, 0.25, 0.4, 0.55]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    walkable = rng.random((rows, cols)) >= density
    start = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    goal = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    walkable[start] = True
    walkable[goal] = True
    return walkable, start, goal, rng
