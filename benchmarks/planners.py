"""What the benchmark times: one entry per planner, all on the same :class:`Case`.

Every entry is a function ``prepare(case, inputs) -> run`` returning a zero-argument
callable that plans once and returns ``(found, length, expansions)``. Preparation
(weights for pyastar2d, heuristic arrays, the scipy graph) is not timed.

Other modules can add entries with :func:`register`; field steps that are not planners are
timed in :mod:`benchmarks.fields`.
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
    anchor: str = "geodesic"  # the pipeline's MHA* anchor
    paper_heuristics: list[np.ndarray] = field(default_factory=list)  # the same guides with straight-line D_goal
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
    heuristics, w1, w2, anchor = pipeline_mha_inputs(case)
    paper, *_ = pipeline_mha_inputs(case, attraction="euclidean")
    return Inputs(heuristics, potential, w1, w2, anchor, paper)


def pipeline_mha_inputs(case: Case, attraction: str | None = None) -> tuple[list[np.ndarray], float, float, str]:
    """The MHA* guides, weights and anchor ``bimnav.plan(planner="mha")`` would use on this floor.

    Timing MHA* with hand-made guides measures a search the product never runs, so
    the guides come from the pipeline's own code and defaults: on an office floor every
    4-connected blob of blocked cells is one object of the default danger (the uniform case,
    ``dangers=None``; the random grid's obstacles are one object, as a ROS map's are), its
    repulsive potential ``k_rep * c * exp(-D / 0.3 m)`` is smoothed with sigma 0.5 m and the
    attraction measures the danger-weighted walking
    distance (:func:`bimnav.fields.build_fields`), and
    :func:`bimnav.fields.mha_guides` turns the fields into the APF guide and
    the D_goal + ``apf_weight`` x repulsion guide, in cells. ``w1``, ``w2`` and the anchor
    are :class:`bimnav.mission.SearchParams`' defaults. ``attraction="euclidean"`` gives
    the paper's straight-line guides instead.
    """
    from bimnav.fields import mha_guides
    from bimnav.mission import SearchParams

    fields = _pipeline_fields(case, attraction)
    search_params = SearchParams()
    heuristics = mha_guides(fields, case.start, RESOLUTION_M, search_params.apf_weight)
    return heuristics, search_params.w1, search_params.w2, search_params.anchor


def _pipeline_fields(case: Case, attraction: str | None = None):
    """``bimnav.fields.build_fields`` on the case, with the object labelling described above."""
    from scipy import ndimage

    from bimnav.fields import FieldParams, build_fields

    if case.name.startswith("random"):  # a map-like grid is one obstacle object, as bimnav.io.rosmap reads a map
        labels, count = np.where(case.walkable, -1, 0).astype(np.int64), 1
    else:
        objects, count = ndimage.label(~case.walkable)
        labels = objects.astype(np.int64) - 1  # -1: free floor, 0..count-1: objects
    field_params = FieldParams() if attraction is None else FieldParams(attraction=attraction)
    coefficients = {i: field_params.default_danger for i in range(count)}
    return build_fields(labels, case.goal, coefficients, RESOLUTION_M, field_params, walkable=case.walkable)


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


@register("astar-geodesic", note="walking-distance heuristic (its transform timed too), same costs")
def _astar_geodesic(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import astar

    return lambda: _result(astar(case.walkable, case.start, case.goal, heuristic="geodesic"))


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


@register("mhastar-shared", note="SMHA*, the pipeline's guides, weights (w1 = w2 = 1.5) and walking-distance anchor")
def _mhastar_shared(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(mhastar(case.walkable, case.start, case.goal, inputs.heuristics, inputs.w1, inputs.w2,
                                   anchor_heuristic=inputs.anchor))  # fmt: skip


@register("mhastar-independent", note="IMHA*, same guides, weights and anchor")
def _mhastar_independent(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(mhastar(case.walkable, case.start, case.goal, inputs.heuristics, inputs.w1, inputs.w2,
                                   variant="independent", anchor_heuristic=inputs.anchor))  # fmt: skip


@register("mhastar-paper", note="SMHA* with the paper's straight lines: Euclidean anchor and attraction")
def _mhastar_paper(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    return lambda: _result(mhastar(case.walkable, case.start, case.goal, inputs.paper_heuristics, inputs.w1,
                                   inputs.w2, anchor_heuristic="euclidean"))  # fmt: skip


@register("mission-mha", note="what plan(planner='mha') searches with: fields + guides + SMHA*, all timed")
def _mission_mha(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import mhastar

    def run():
        heuristics, w1, w2, anchor = pipeline_mha_inputs(case)
        return _result(mhastar(case.walkable, case.start, case.goal, heuristics, w1, w2, anchor_heuristic=anchor))

    return run


@register("walking-distance", note="bimnav.search.geodesic.geodesic_distance from the goal alone (the anchor's table)")
def _walking_distance(case: Case, inputs: Inputs) -> Run:
    from bimnav.search.geodesic import geodesic_distance

    def run():
        d = geodesic_distance(case.walkable, case.goal)
        return bool(np.isfinite(d[case.start])), float(d[case.start]), -1

    return run


@register("cost_astar", note="step * (1 + 1.0 * potential), potential = exp(-clearance / 4)")
def _cost_astar(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import cost_astar

    return lambda: _result(cost_astar(case.walkable, case.start, case.goal, inputs.potential, 1.0))


@register("cost_astar-geodesic", note="same cost, walking-distance heuristic (transform timed too)")
def _cost_astar_geodesic(case: Case, inputs: Inputs) -> Run:
    from bimnav.search import cost_astar

    return lambda: _result(cost_astar(case.walkable, case.start, case.goal, inputs.potential, 1.0,
                                      heuristic="geodesic"))  # fmt: skip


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
