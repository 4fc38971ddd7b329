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

# The benchmark floors are drawn at 5 cm cells (rooms of 3-9 m, 0.9 m doors).
RESOLUTION_M = 0.05

Run = Callable[[], tuple[bool, float, int]]


@dataclass
class Inputs:
    """Per-case arrays shared by the planners (built once, untimed)."""

    heuristics: list[np.ndarray]  # the pipeline's two MHA* guides on this floor
    potential: np.ndarray
    w1: float = 1.5
    w2: float = 1.5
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
    _, potential = apf_heuristics(case.walkable, case.goal)
    heuristics, w1, w2 = pipeline_mha_inputs(case)
    return Inputs(heuristics, potential, w1, w2)


def pipeline_mha_inputs(case: Case) -> tuple[list[np.ndarray], float, float]:
    """The MHA* guides and weights ``bimnav.plan(planner="mha")`` would use on this floor.

    Timing MHA* with hand-made guides measures a search the product never runs, so
    the guides come from the pipeline's own code and defaults: every 4-connected
    blob of blocked cells is one object of the default danger (the uniform case,
    ``dangers=None``), its repulsive potential ``k_rep * c * exp(-D / 0.3 m)`` is
    smoothed with sigma 0.5 m (:func:`bimnav.fields.build_fields`), and
    :func:`bimnav.pipeline.mha_heuristics` turns the fields into the APF guide and
    the Euclidean + ``apf_weight`` x repulsion guide, in cells. ``w1`` and ``w2``
    are :class:`bimnav.pipeline.SearchParams`' defaults.
    """
    from scipy import ndimage

    from bimnav.fields import FieldParams, build_fields
    from bimnav.pipeline import SearchParams, mha_heuristics

    objects, count = ndimage.label(~case.walkable)
    labels = objects.astype(np.int64) - 1  # -1: free floor, 0..count-1: objects
    field_params, search_params = FieldParams(), SearchParams()
    coefficients = {i: field_params.default_danger for i in range(count)}
    fields = build_fields(labels, case.goal, coefficients, RESOLUTION_M, field_params)
    heuristics = mha_heuristics(fields, case.goal, RESOLUTION_M, search_params.apf_weight)
    return heuristics, search_params.w1, search_params.w2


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


@register("mhastar-shared", note="SMHA*, the pipeline's guides and weights (w1 = w2 = 1.5)")
def _mhastar_shared(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(mhastar(case.walkable, case.start, case.goal, inputs.heuristics, inputs.w1, inputs.w2))


@register("mhastar-independent", note="IMHA*, same guides and weights")
def _mhastar_independent(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(
        mhastar(case.walkable, case.start, case.goal, inputs.heuristics, inputs.w1, inputs.w2, variant="independent")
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
