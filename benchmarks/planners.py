"""What the benchmark times: one entry per planner, all on the same :class:`Case`.

Every entry is a function ``prepare(case, inputs) -> run`` returning a zero-argument
callable that plans once and returns ``(found, length, expansions)``. Preparation
(weights for pyastar2d, heuristic arrays, the scipy graph) is not timed.

Other modules can add cases with :func:`register` (e.g. field building, once
``bimnav.fields`` has a benchmark of its own).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .grids import Case, apf_heuristics

Run = Callable[[], tuple[bool, float, int]]


@dataclass
class Inputs:
    """Per-case arrays shared by the planners (built once, untimed)."""

    heuristics: list[np.ndarray]
    potential: np.ndarray
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Planner:
    name: str
    prepare: Callable[[Case, Inputs], Run | None]
    model: str  # "sqrt2": diagonal sqrt(2), no corner cutting; "unit": pyastar2d's diagonal 1 with cutting
    note: str = ""


PLANNERS: list[Planner] = []


def register(name: str, model: str = "sqrt2", note: str = "") -> Callable:
    """Decorator adding a planner (or any timed step) to the benchmark."""

    def wrap(prepare: Callable[[Case, Inputs], Run | None]) -> Callable:
        PLANNERS.append(Planner(name, prepare, model, note))
        return prepare

    return wrap


def inputs_for(case: Case) -> Inputs:
    heuristics, potential = apf_heuristics(case.walkable, case.goal)
    return Inputs(heuristics, potential)


def _result(r) -> tuple[bool, float, int]:
    return r.found, r.length, r.expansions


@register("astar", note="euclidean, sqrt(2) diagonals, no corner cutting (the paper's baseline)")
def _astar(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import astar

    return lambda: _result(astar(case.walkable, case.start, case.goal))


@register("astar-octile", note="octile heuristic, same costs")
def _astar_octile(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import astar

    return lambda: _result(astar(case.walkable, case.start, case.goal, heuristic="octile"))


@register("astar-unit", model="unit", note="pyastar2d's model: diagonal 1, chebyshev, corner cutting")
def _astar_unit(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import astar

    def run():
        return _result(
            astar(case.walkable, case.start, case.goal, heuristic="chebyshev", diagonal_cost=1.0,
                  allow_corner_cutting=True)
        )  # fmt: skip

    return run


@register("pyastar2d", model="unit", note="pyastar2d.astar_path(allow_diagonal=True), obstacles = inf weight")
def _pyastar2d(case: Case, inputs: Inputs) -> Run | None:
    try:
        import pyastar2d
    except ImportError:
        return None
    weights = np.where(case.walkable, 1.0, np.inf).astype(np.float32)

    def run():
        path = pyastar2d.astar_path(weights, case.start, case.goal, allow_diagonal=True)
        return path is not None, (len(path) - 1 if path is not None else math.inf), -1

    return run


@register("mhastar-shared", note="SMHA*, w1=2, w2=1.5, guides: APF and euclid + 0.5 * repulsion")
def _mhastar_shared(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(mhastar(case.walkable, case.start, case.goal, inputs.heuristics, 2.0, 1.5))


@register("mhastar-independent", note="IMHA*, same guides and weights")
def _mhastar_independent(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(
        mhastar(case.walkable, case.start, case.goal, inputs.heuristics, 2.0, 1.5, variant="independent")
    )


@register("cost_astar", note="step * (1 + 1.0 * potential), potential = exp(-clearance / 4)")
def _cost_astar(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import cost_astar

    return lambda: _result(cost_astar(case.walkable, case.start, case.goal, inputs.potential, 1.0))


def _dijkstra(case: Case, diagonal_cost: float, cutting: bool) -> Run:
    from scipy.sparse.csgraph import dijkstra

    graph = grid_graph(case.walkable, diagonal_cost, cutting)
    cols = case.walkable.shape[1]
    source = case.start[0] * cols + case.start[1]
    target = case.goal[0] * cols + case.goal[1]

    def run():
        dist = dijkstra(graph, directed=True, indices=source)
        return bool(np.isfinite(dist[target])), float(dist[target]), -1

    return run


@register("scipy-dijkstra", note="scipy.sparse.csgraph.dijkstra, same graph as astar (all distances from the start)")
def _dijkstra_sqrt2(case: Case, inputs: Inputs) -> Run | None:
    if case.size > inputs.extra.get("dijkstra_max", 1000):
        return None
    return _dijkstra(case, math.sqrt(2), False)


@register("scipy-dijkstra-unit", model="unit", note="same, pyastar2d's cost model")
def _dijkstra_unit(case: Case, inputs: Inputs) -> Run | None:
    if case.size > inputs.extra.get("dijkstra_max", 1000):
        return None
    return _dijkstra(case, 1.0, True)


def grid_graph(walkable: np.ndarray, diagonal_cost: float, cutting: bool):
    """The 8-connected grid as a scipy CSR matrix (independent of bimnav's kernels)."""
    from scipy.sparse import coo_matrix

    rows, cols = walkable.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    padded = np.pad(walkable, 1, constant_values=False)
    src, dst, weight = [], [], []
    for dr, dc in [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)]:
        ok = walkable & padded[1 + dr : 1 + dr + rows, 1 + dc : 1 + dc + cols]
        if dr and dc and not cutting:
            ok &= padded[1 + dr : 1 + dr + rows, 1 : 1 + cols] & padded[1 : 1 + rows, 1 + dc : 1 + dc + cols]
        r, c = np.nonzero(ok)
        src.append(index[r, c])
        dst.append(index[r + dr, c + dc])
        weight.append(np.full(len(r), diagonal_cost if dr and dc else 1.0))
    n = rows * cols
    return coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)).tocsr()


def bench_fields(case: Case) -> list[dict]:
    """Hook for field-build timing; a note and no numbers until it is wired up."""
    try:
        import bimnav.fields  # noqa: F401
    except ImportError:
        print("note: bimnav.fields is not importable yet - field-build timing skipped")
        return []
    print(
        "note: field-build timing is not wired in yet - register a step with "
        "benchmarks.planners.register (see benchmarks/README.md)"
    )
    return []
