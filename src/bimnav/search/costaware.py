"""Cost-aware A*: geometric steps weighted by a per-cell cost, as Nav2's Smac 2D planner does."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InputError
from ._common import as_walkable, padded_values, per_cell_array
from .astar import run_astar
from .result import SearchResult


def cost_astar(
    walkable: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    cost: Any,
    alpha: float = 1.0,
    *,
    heuristic: str = "euclidean",
    diagonal_cost: float = math.sqrt(2),
    allow_corner_cutting: bool = False,
    max_expansions: int | None = None,
    time_budget_s: float | None = None,
    heuristic_table: np.ndarray | None = None,
) -> SearchResult:
    """Path minimising ``sum(step_length * (1 + alpha * cost[next_cell]))``.

    Stepping into cell ``b`` costs its geometric length (1 or ``diagonal_cost``)
    times ``1 + alpha * cost[b]``, like the travel cost of Nav2's Smac 2D planner
    with a normalised costmap. Because the multiplier is >= 1, the geometric
    heuristics stay admissible and the result is optimal for the weighted cost
    (``bound == 1`` refers to ``.cost``, not to ``.length``).

    Parameters
    ----------
    walkable : ndarray of bool, shape (rows, cols)
    start, goal : (row, col)
    cost : ndarray of float, shape (rows, cols)
        Non-negative per-cell penalty, e.g. a potential normalised to [0, 1]. Values
        on blocked cells are ignored (may be inf).
    alpha : float
        Weight of the penalty, >= 0; ``alpha=0`` is plain A*.
    heuristic, diagonal_cost, allow_corner_cutting, max_expansions, time_budget_s
        As for :func:`bimnav.search.astar`.
    heuristic_table : ndarray, optional
        With ``heuristic="geodesic"``: the walking distance to ``goal`` already computed
        (:func:`bimnav.search.geodesic_distance`), for several searches to one goal. The
        multiplier is >= 1, so it stays a lower bound on the weighted cost.

    Returns
    -------
    SearchResult
        ``.cost`` is the weighted cost; ``.length`` the geometric length in cells.

    Examples
    --------
    >>> free = np.ones((2, 5), bool)
    >>> penalty = np.zeros((2, 5)); penalty[1, :] = 5.0   # a "dangerous" bottom row
    >>> r = cost_astar(free, (1, 0), (1, 4), penalty, alpha=1.0)
    >>> r.path[:, 0].tolist(), round(r.length, 3), round(r.cost, 3)
    ([1, 0, 0, 0, 0, 1], 5.414, 10.414)
    """
    mask = as_walkable(walkable)
    a = float(alpha)
    if not (a >= 0 and math.isfinite(a)):
        raise InputError(f"alpha must be a finite number >= 0, got {alpha!r}")
    penalty = per_cell_array(cost, mask, "cost", nonnegative=True)
    multiplier = padded_values(1.0 + a * penalty, np.float64, fill=1.0)
    return run_astar(
        mask,
        start,
        goal,
        heuristic=heuristic,
        diagonal_cost=diagonal_cost,
        allow_corner_cutting=allow_corner_cutting,
        max_expansions=max_expansions,
        time_budget_s=time_budget_s,
        multiplier=multiplier,
        planner="cost_astar",
        heuristic_table=heuristic_table,
    )
