"""The least-exposure path within a detour budget: cost-aware A* with the weight of the danger term bisected.

For a weight ``w`` cost-aware A* returns a path minimising ``L + w * X`` (``L`` its length,
``X = sum(step_length * cost[entered cell])`` its exposure), optimally. Every such path is on
the lower convex hull of the (length, exposure) trade-off, and its length grows with ``w``.
:func:`budget_astar` looks for the largest ``w`` whose path still fits ``(1 + max_detour)``
times the shortest path. It brackets the budget between a feasible point (first the shortest
path, ``w = 0``) and an infeasible one (the first of ``w0, 10 w0, ...`` whose path is too long,
``w0`` making length and exposure equal on the shortest path) and searches at the weight where the
two cost the same (the slope of their chord; a bisection of the hull, which needs far fewer
searches than bisecting ``log w``): the search finds a hull point between them, which replaces
one end, or proves the chord an edge of the hull. The length bound holds for every result;
the exposure is optimal up to ``gap``: no path within the budget has less exposure than the
hull edge at the budget's length (or, if the search stopped first, than the infeasible end).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ._common import as_walkable, padded_values, per_cell_array
from .astar import astar, run_astar
from .costaware import cost_astar
from .geodesic import geodesic_distance
from .result import SearchResult

W_MIN = 1e-2
"""The smallest positive weight of the trade-off sweep."""
W_MAX = 1e4
"""The largest weight tried (above it length hardly counts)."""


def path_exposure(path: np.ndarray, cost: np.ndarray, diagonal_cost: float = math.sqrt(2)) -> float:
    """``sum(step_length * cost[entered cell])`` along a cell path, in cells (what cost-aware A* adds up).

    Examples
    --------
    >>> c = np.array([[0.0, 1.0, 2.0]])
    >>> path_exposure(np.array([[0, 0], [0, 1], [0, 2]]), c)
    3.0
    """
    p = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    if len(p) < 2:
        return 0.0
    step = np.abs(np.diff(p, axis=0))
    lengths = np.where((step[:, 0] == 1) & (step[:, 1] == 1), diagonal_cost, 1.0)
    return float((lengths * np.asarray(cost, dtype=np.float64)[p[1:, 0], p[1:, 1]]).sum())


@dataclass
class BudgetResult:
    """What :func:`budget_astar` found.

    Attributes
    ----------
    result
        The chosen search result (length within the budget).
    weight
        The weight of the danger term it was found with (0: the shortest path).
    shortest
        Length in cells of the shortest path (same walkable mask).
    exposure
        Its exposure (cells x cost).
    lower_bound
        No path within the budget has less exposure than this (the exposure of the bracketing
        infeasible weight's path; equal to ``exposure`` when the bisection closed or the
        least-exposure path fits).
    searches
        Searches run (the shortest path included).
    trace
        ``(weight, length, exposure)`` of every search, in order.
    """

    result: SearchResult
    weight: float
    shortest: float
    exposure: float
    lower_bound: float
    searches: int
    trace: list[tuple[float, float, float]] = field(default_factory=list)

    @property
    def gap(self) -> float:
        """``exposure - lower_bound``: how far from the least exposure within the budget it may be."""
        return max(0.0, self.exposure - self.lower_bound)


def budget_astar(walkable: Any, start: tuple[int, int], goal: tuple[int, int], cost: Any, max_detour: float, *,
                 iterations: int = 6, rel_tol: float = 0.02, heuristic: str = "geodesic",
                 allow_corner_cutting: bool = False, shortest: SearchResult | None = None,
                 max_expansions: int | None = None, time_budget_s: float | None = None) -> BudgetResult:
    """The least-exposure path whose length is at most ``(1 + max_detour)`` x the shortest.

    Parameters
    ----------
    walkable, start, goal
        As for :func:`bimnav.search.astar`.
    cost
        Per-cell exposure rate (>= 0), e.g. ``sum c_i exp(-d_i / lambda)``.
    max_detour
        The budget as a fraction (0.2: at most 20 % longer than the shortest path).
    iterations
        Chord steps after the two end points (at most ``1 + iterations`` searches besides the
        shortest path).
    rel_tol
        Stop early once the exposure is within this fraction of the lower bound.
    heuristic
        ``"geodesic"`` (default): the walking distance to the goal, computed once and shared by
        every search (a lower bound on every weighted cost, as the multiplier is >= 1); or a
        straight-line heuristic of :func:`bimnav.search.astar`.
    shortest
        The shortest path's result if already known (saves one search).

    Examples
    --------
    >>> free = np.ones((5, 9), bool)
    >>> danger = np.zeros((5, 9)); danger[2, 3:6] = 5.0; danger[1:4, 4] = 5.0
    >>> b = budget_astar(free, (2, 0), (2, 8), danger, 0.5)
    >>> b.result.length <= 1.5 * b.shortest, b.exposure < path_exposure(astar(free, (2, 0), (2, 8)).path, danger)
    (True, True)
    """
    f = float(max_detour)
    if not (math.isfinite(f) and f >= 0):
        raise InputError(f"max_detour must be a finite fraction >= 0, got {max_detour!r}")
    rate = np.asarray(cost, dtype=np.float64)
    common: dict[str, Any] = {"heuristic": heuristic, "allow_corner_cutting": allow_corner_cutting,
                              "max_expansions": max_expansions, "time_budget_s": time_budget_s}
    mask = as_walkable(walkable)
    table = None
    if heuristic == "geodesic":  # one walking-distance transform serves every search, padded once
        table = np.pad(geodesic_distance(mask, goal, allow_corner_cutting=allow_corner_cutting), 1,
                       constant_values=np.inf).ravel()
    penalty = padded_values(per_cell_array(rate, mask, "cost", nonnegative=True), np.float64, fill=0.0)
    if shortest is not None:
        base = shortest
    elif table is not None:
        base = run_astar(mask, start, goal, diagonal_cost=math.sqrt(2), multiplier=None, planner="astar",
                         heuristic_table=table, **common)
    else:
        base = astar(walkable, start, goal, **common)
    searches = 0 if shortest is not None else 1
    if not base.found:
        return BudgetResult(base, 0.0, math.inf, math.inf, math.inf, searches)
    limit = (1.0 + f) * base.length * (1 + 1e-12) + 1e-9
    trace = [(0.0, base.length, path_exposure(base.path, rate))]

    def run(w: float) -> tuple[SearchResult, float]:
        nonlocal searches
        searches += 1
        r = run_astar(mask, start, goal, diagonal_cost=math.sqrt(2), multiplier=1.0 + w * penalty,
                      planner="cost_astar", heuristic_table=table, **common)
        x = path_exposure(r.path, rate) if r.found else math.inf
        trace.append((w, r.length, x))
        return r, x

    lo = (base, trace[0][1], trace[0][2], 0.0)  # (result, length, exposure, weight): feasible
    # the first weight makes the two terms equal on the shortest path; raised tenfold while its
    # path still fits (low weights are cheap searches, W_MAX floods the floor)
    w = min(W_MAX, max(W_MIN, base.length / max(trace[0][2], 1e-12)))
    while True:
        r, x = run(w)
        if r.found and r.length <= limit:
            if x <= lo[2]:
                lo = (r, r.length, x, w)
            if w >= W_MAX:
                return BudgetResult(lo[0], lo[3], base.length, lo[2], lo[2], searches, trace)
            w = min(W_MAX, 10 * w)
        else:
            hi = (r, r.length, x, w)
            break
    edge = False
    for _ in range(iterations):
        if lo[2] - hi[2] <= rel_tol * max(lo[2], 1e-12):
            break
        # the weight at which lo and hi cost the same: a search there finds a hull point between
        # them, or proves the chord an edge of the lower convex hull (nothing better in between)
        w = (hi[1] - lo[1]) / (lo[2] - hi[2])
        r, x = run(w)
        if not r.found or r.length + w * x >= lo[1] + w * lo[2] - 1e-9 * (1 + lo[1]):
            edge = True
            break
        same_lo = abs(r.length - lo[1]) <= 1e-9 * (1 + lo[1]) and abs(x - lo[2]) <= 1e-9 * (1 + lo[2])
        same_hi = abs(r.length - hi[1]) <= 1e-9 * (1 + hi[1]) and abs(x - hi[2]) <= 1e-9 * (1 + hi[2])
        if same_lo or same_hi:  # an end point again (up to rounding): the chord is a hull edge
            edge = True
            break
        if r.length <= limit:
            lo = (r, r.length, x, w)
        else:
            hi = (r, r.length, x, w)
    bound = hi[2]
    if edge and hi[1] > lo[1]:  # below the hull edge at the budget's length, no path exists
        bound = max(bound, lo[2] - (limit - lo[1]) * (lo[2] - hi[2]) / (hi[1] - lo[1]))
    return BudgetResult(lo[0], lo[3], base.length, lo[2], min(bound, lo[2]), searches, trace)


def tradeoff_sweep(walkable: Any, start: tuple[int, int], goal: tuple[int, int], cost: Any, *,
                   weights: Any = None, heuristic: str = "euclidean",
                   allow_corner_cutting: bool = False) -> list[tuple[float, SearchResult, float]]:
    """``(weight, result, exposure)`` of cost-aware A* for each weight (default: 0 and 14 from 0.01 to 10^4).

    Each result is optimal for ``length + weight x exposure``: points of the lower convex hull of
    the length/exposure front.
    """
    rate = np.asarray(cost, dtype=np.float64)
    ws = [0.0, *np.geomspace(W_MIN, W_MAX, 14).tolist()] if weights is None else [float(w) for w in weights]
    out = []
    for w in ws:
        r = (astar(walkable, start, goal, heuristic=heuristic, allow_corner_cutting=allow_corner_cutting) if w == 0
             else cost_astar(walkable, start, goal, rate, alpha=w, heuristic=heuristic,
                             allow_corner_cutting=allow_corner_cutting))
        out.append((w, r, path_exposure(r.path, rate) if r.found else math.inf))
    return out
