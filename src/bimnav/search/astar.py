"""A* on an 8-connected walkable mask."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ._astar_kernel import astar_kernel
from ._common import (
    as_walkable,
    check_cell,
    check_diagonal_cost,
    flat_index,
    heuristic_kind,
    limits,
    padded_flat,
    unflatten,
)
from ._grid8 import STATUS_NAMES
from .result import SearchResult, path_length

_NO_MULTIPLIER = np.ones(1, dtype=np.float64)


def astar(
    walkable: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    heuristic: str = "euclidean",
    diagonal_cost: float = math.sqrt(2),
    allow_corner_cutting: bool = False,
    max_expansions: int | None = None,
    time_budget_s: float | None = None,
) -> SearchResult:
    """Shortest 8-connected path between two cells (optimal: ``bound == 1``).

    Parameters
    ----------
    walkable : ndarray of bool, shape (rows, cols)
        True where the robot may stand.
    start, goal : (row, col)
        Cells to connect; both must be inside the grid and walkable.
    heuristic : {"euclidean", "octile", "chebyshev", "zero"}
        Distance estimate in cells. "euclidean" is the bimnav paper's baseline;
        "octile" is the tightest for these step costs; "chebyshev" suits
        ``diagonal_cost=1`` (pyastar2d's cost model); "zero" turns A* into Dijkstra.
    diagonal_cost : float
        Cost of a diagonal step (orthogonal steps cost 1), between 1 and 2.
    allow_corner_cutting : bool
        If False (default) a diagonal step needs both orthogonal neighbours it
        passes walkable, so paths never squeeze between two touching obstacles.
    max_expansions : int, optional
        Stop with ``status="max_expansions"`` after this many expansions.
    time_budget_s : float, optional
        Stop with ``status="time_budget"`` once the search has run this long. The
        clock starts inside the compiled kernel (a first call's JIT compilation is
        not charged) and is read every 1024 expansions.

    Returns
    -------
    SearchResult
        ``found=False`` with ``status="no_path"`` when the goal is unreachable.

    Raises
    ------
    MissionError
        Start or goal outside the grid or not walkable.
    InputError
        Unknown heuristic, inadmissible heuristic/diagonal cost pair, bad limits.

    Examples
    --------
    >>> free = np.ones((3, 4), bool); free[1, 1:3] = False
    >>> r = astar(free, (0, 0), (2, 3))
    >>> r.found, r.path.tolist()[0], r.path.tolist()[-1], round(r.length, 3)
    (True, [0, 0], [2, 3], 5.0)
    """
    return run_astar(
        walkable,
        start,
        goal,
        heuristic=heuristic,
        diagonal_cost=diagonal_cost,
        allow_corner_cutting=allow_corner_cutting,
        max_expansions=max_expansions,
        time_budget_s=time_budget_s,
        multiplier=None,
        planner="astar",
    )


def run_astar(
    walkable: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    heuristic: str,
    diagonal_cost: float,
    allow_corner_cutting: bool,
    max_expansions: int | None,
    time_budget_s: float | None,
    multiplier: np.ndarray | None,
    planner: str,
) -> SearchResult:
    """Validate, run the A* kernel, and package the result.

    ``multiplier`` (already padded and flattened) scales the cost of a step into
    each cell; ``None`` for plain geometric costs.
    """
    t0 = time.perf_counter()
    mask = as_walkable(walkable)
    start_rc = check_cell(mask, start, "start")
    goal_rc = check_cell(mask, goal, "goal")
    kind = heuristic_kind(heuristic)
    diag = check_diagonal_cost(diagonal_cost, heuristic)
    cap, budget = limits(max_expansions, time_budget_s)
    width = mask.shape[1] + 2
    if start_rc == goal_rc:
        return SearchResult(
            path=np.array([start_rc], dtype=np.int64), length=0.0, cost=0.0, expansions=0,
            bound=1.0, found=True, status="ok", time_s=time.perf_counter() - t0, planner=planner,
        )  # fmt: skip
    status, cost, expansions, flat_path = astar_kernel(
        padded_flat(mask),
        width,
        flat_index(start_rc, width),
        flat_index(goal_rc, width),
        diag,
        kind,
        bool(allow_corner_cutting),
        _NO_MULTIPLIER if multiplier is None else multiplier,
        multiplier is not None,
        cap,
        budget,
    )
    path = unflatten(flat_path, width)
    found = status == 0
    return SearchResult(
        path=path,
        length=path_length(path, diag) if found else math.inf,
        cost=float(cost),
        expansions=int(expansions),
        bound=1.0,
        found=found,
        status=STATUS_NAMES[status],
        time_s=time.perf_counter() - t0,
        planner=planner,
    )
