"""A* on an 8-connected walkable mask."""

from __future__ import annotations

import math
import time
from typing import Any, NotRequired, TypedDict

import numpy as np

from ._astar_kernel import astar_run
from ._common import (
    as_walkable,
    check_cell,
    check_diagonal_cost,
    check_size,
    flat_index,
    heuristic_kind,
    limits,
    padded_flat,
    run_in_chunks,
    unflatten,
)
from ._grid8 import NEED_ROOM, OK, ROOM, STATUS_NAMES, TABLE, walk_back
from ._heap import grown, new_heaps
from .geodesic import geodesic_distance
from .result import SearchResult, path_length

_NO_MULTIPLIER = np.ones(1, dtype=np.float64)
_NO_TABLE = np.zeros(1, dtype=np.float64)


class _RunState(TypedDict):
    """What one A* run keeps between kernel calls (the kernel returns when it needs more room)."""

    heaps: np.ndarray
    size: int
    stack: np.ndarray
    depth: int
    expansions: NotRequired[int]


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
    heuristic : {"euclidean", "octile", "chebyshev", "zero", "geodesic"}
        Distance estimate in cells. "euclidean" is the bimnav paper's baseline;
        "octile" is the tightest straight-line one for these step costs; "chebyshev"
        suits ``diagonal_cost=1`` (pyastar2d's cost model); "zero" turns A* into
        Dijkstra; "geodesic" is the walking distance round walls
        (:func:`bimnav.search.geodesic_distance`, a linear-time transform first), still
        consistent, so the path stays optimal while the search expands little more than
        the path on floors of rooms.
    diagonal_cost : float
        Cost of a diagonal step (orthogonal steps cost 1), between 1 and 2.
    allow_corner_cutting : bool
        If False (default) a diagonal step needs both orthogonal neighbours it
        passes walkable, so paths never squeeze between two touching obstacles.
    max_expansions : int, optional
        Stop with ``status="max_expansions"`` after this many expansions.
    time_budget_s : float, optional
        Stop with ``status="time_budget"`` once the search has run this long. The
        kernel then runs in slices of 8192 expansions with a look at the clock in
        between; a first call's JIT compilation is not charged.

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
    heuristic_table: np.ndarray | None = None,
) -> SearchResult:
    """Validate, drive the A* kernel, and package the result.

    ``multiplier`` (already padded and flattened) scales the cost of a step into
    each cell; ``None`` for plain geometric costs. ``heuristic_table`` (with
    ``heuristic="geodesic"``) is :func:`geodesic_distance` of ``walkable`` from ``goal``,
    computed once for several searches to the same goal (2-D, or already padded by one
    ``inf`` cell and flattened as :func:`padded_flat` lays the grid out).
    """
    t0 = time.perf_counter()
    mask = as_walkable(walkable)
    check_size(mask)
    start_rc = check_cell(mask, start, "start")
    goal_rc = check_cell(mask, goal, "goal")
    geodesic = heuristic == "geodesic"
    kind = TABLE if geodesic else heuristic_kind(heuristic, extra=("geodesic",))
    diag = check_diagonal_cost(diagonal_cost, "octile" if geodesic else heuristic)
    cap, budget = limits(max_expansions, time_budget_s)
    if start_rc == goal_rc:
        return SearchResult(
            path=np.array([start_rc], dtype=np.int64), length=0.0, cost=0.0, expansions=0,
            bound=1.0, found=True, status="ok", time_s=time.perf_counter() - t0, planner=planner,
        )  # fmt: skip
    table = _NO_TABLE
    if geodesic and heuristic_table is not None:  # a walking distance to this goal computed once by the caller
        at_start = (heuristic_table[flat_index(start_rc, mask.shape[1] + 2)] if heuristic_table.ndim == 1
                    else heuristic_table[start_rc])
        if math.isinf(at_start):
            return SearchResult(
                path=np.zeros((0, 2), np.int64), length=math.inf, cost=math.inf, expansions=0, bound=1.0,
                found=False, status="no_path", time_s=time.perf_counter() - t0, planner=planner,
            )  # fmt: skip
        table = (heuristic_table if heuristic_table.ndim == 1  # already padded and flattened
                 else np.pad(heuristic_table, 1, constant_values=np.inf).ravel())
    elif geodesic:
        walk = geodesic_distance(mask, goal_rc, diagonal_cost=diag, allow_corner_cutting=bool(allow_corner_cutting))
        if math.isinf(walk[start_rc]):  # the walking distance already shows the goal out of reach
            return SearchResult(
                path=np.zeros((0, 2), np.int64), length=math.inf, cost=math.inf, expansions=0, bound=1.0,
                found=False, status="no_path", time_s=time.perf_counter() - t0, planner=planner,
            )  # fmt: skip
        table = np.pad(walk, 1, constant_values=np.inf).ravel()

    free = padded_flat(mask)
    width = mask.shape[1] + 2
    start_i, goal_i = flat_index(start_rc, width), flat_index(goal_rc, width)
    g = np.full(free.size, np.inf)
    parent = np.full(free.size, -1, dtype=np.int32)
    closed = np.zeros(free.size, dtype=bool)
    g[start_i] = 0.0
    mult = _NO_MULTIPLIER if multiplier is None else multiplier
    capacity = initial_capacity(free.size)
    state: _RunState = {"heaps": new_heaps(1, capacity), "size": 0, "stack": np.empty(capacity, np.int64), "depth": 1}
    state["stack"][0] = start_i  # the start is expanded first, like any equal-f state

    def step(stop_at: int) -> tuple[int, int]:
        while True:
            code, state["size"], state["depth"], expansions = astar_run(
                free, width, goal_i, diag, kind, table, bool(allow_corner_cutting), mult, multiplier is not None,
                g, parent, closed, state["heaps"], state["size"], state["stack"], state["depth"],
                state.setdefault("expansions", 0), stop_at,
            )  # fmt: skip
            state["expansions"] = expansions
            if code != NEED_ROOM:
                return code, expansions
            if state["size"] + ROOM > state["heaps"].shape[1]:
                state["heaps"] = grown(state["heaps"])
            if state["depth"] + ROOM > state["stack"].shape[0]:
                state["stack"] = np.concatenate([state["stack"], np.empty_like(state["stack"])])

    status, expansions = run_in_chunks(step, cap, budget)
    found = status == OK
    path = unflatten(walk_back(parent, start_i, goal_i), width) if found else np.zeros((0, 2), np.int64)
    return SearchResult(
        path=path,
        length=path_length(path, diag) if found else math.inf,
        cost=float(g[goal_i]) if found else math.inf,
        expansions=int(expansions),
        bound=1.0,
        found=found,
        status=STATUS_NAMES[status],
        time_s=time.perf_counter() - t0,
        planner=planner,
    )


def initial_capacity(cells: int) -> int:
    """First heap/stack capacity: small grids stay small, big ones skip early doublings."""
    return max(1024, min(cells // 64, 1 << 20))
