"""Multi-Heuristic A* (Aine, Swaminathan, Narayanan, Hwang, Likhachev, IJRR 2016)."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any, TypedDict

import numpy as np

from ..errors import InputError
from ._common import (
    as_walkable,
    check_cell,
    check_diagonal_cost,
    check_size,
    flat_index,
    heuristic_kind,
    limits,
    padded_flat,
    per_cell_array,
    run_in_chunks,
    unflatten,
)
from ._grid8 import NEED_ROOM, NO_PATH, OK, STATUS_NAMES, TABLE, heuristic, walk_back
from ._heap import grown, new_heaps, push_value
from ._mha_kernel import fill_guide, imhastar_run, smhastar_run
from .astar import initial_capacity
from .geodesic import geodesic_distance
from .result import SearchResult, path_length

VARIANTS = ("shared", "independent")
_FAST_DTYPES = (np.dtype(np.float32), np.dtype(np.float64))


class _RunState(TypedDict, total=False):
    """What one MHA* run keeps between kernel calls (``winner``: the IMHA* search that found the goal)."""

    heaps: np.ndarray
    sizes: np.ndarray
    turn: int
    expansions: int
    winner: int


def mhastar(
    walkable: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    heuristics: Sequence[Any],
    w1: float = 2.0,
    w2: float = 1.5,
    *,
    variant: str = "shared",
    anchor_heuristic: str = "euclidean",
    diagonal_cost: float = math.sqrt(2),
    allow_corner_cutting: bool = False,
    max_expansions: int | None = None,
    time_budget_s: float | None = None,
) -> SearchResult:
    """Multi-Heuristic A*: an admissible anchor search plus inadmissible guides.

    The anchor queue is keyed ``g + w1 * h0`` with a consistent distance h0 (cells):
    Euclidean by default, as in the paper, or the walking distance round walls
    (``anchor_heuristic="geodesic"``); each array in ``heuristics`` drives one more queue keyed
    ``g + w1 * h_i``. The inadmissible queues take turns (round-robin); a queue may
    expand only while its minimum key is within ``w2`` times the anchor's, otherwise
    the anchor expands. The search stops once ``g(goal) <= w2 * OPEN_0.MinKey()``.

    ``variant="shared"`` is SMHA*: one g / back-pointer table for all queues, each
    state expanded at most once by the anchor and at most once by the inadmissible
    side (CLOSED_anchor / CLOSED_inad), and a generated state joins queue i only if
    its key there is within ``w2`` of its anchor key. ``variant="independent"`` is
    IMHA*: every queue is its own weighted A* with its own g, back-pointers and
    CLOSED, the anchor bounding them all.

    The path cost is geometric length and is guaranteed ``<= w1 * w2`` times the
    optimum (``.bound``). The bimnav paper calls MHA* "optimal"; it is
    *bounded-suboptimal* - only ``w1 = w2 = 1`` guarantees a shortest path.

    Parameters
    ----------
    walkable : ndarray of bool, shape (rows, cols)
    start, goal : (row, col)
    heuristics : sequence of ndarray of float, each of shape (rows, cols)
        One or more inadmissible per-cell heuristics, already scaled to cell units
        (e.g. an APF potential). Values on blocked cells are ignored.
    w1 : float
        Inflation of every heuristic in the keys, >= 1.
    w2 : float
        How far the inadmissible queues may run ahead of the anchor, >= 1.
    variant : {"shared", "independent"}
    anchor_heuristic : {"euclidean", "octile", "chebyshev", "zero", "geodesic"}
        The consistent anchor heuristic; the paper uses Euclidean. ``"geodesic"`` is
        :func:`bimnav.search.geodesic.geodesic_distance` from the goal: still a lower bound,
        but one that knows the walls. The bound ``w1 * w2`` needs the anchor to prove it, and
        a straight-line anchor can only do so by exploring every room that points at the
        goal; on floors of rooms the geodesic anchor does it with a small fraction of the
        expansions (after a linear-time transform: about 0.15 s on a 2000 x 2000 floor).
    diagonal_cost, allow_corner_cutting, max_expansions, time_budget_s
        As for :func:`bimnav.search.astar`; expansions count over all queues.

    Returns
    -------
    SearchResult
        ``planner`` is ``"mhastar-shared"`` or ``"mhastar-independent"``.

    Raises
    ------
    InputError
        ``w1`` or ``w2`` below 1, no heuristics, a heuristic of the wrong shape or with
        NaN/inf on walkable cells, an unknown variant.
    MissionError
        Start or goal outside the grid or not walkable.

    Examples
    --------
    >>> free = np.ones((5, 5), bool); free[1:4, 2] = False
    >>> wall_fear = np.zeros((5, 5)); wall_fear[:, 1:4] = 3.0
    >>> r = mhastar(free, (2, 0), (2, 4), [wall_fear])
    >>> from bimnav.search import astar
    >>> r.found, r.bound, r.length <= r.bound * astar(free, (2, 0), (2, 4)).length
    (True, 3.0, True)
    """
    t0 = time.perf_counter()
    mask = as_walkable(walkable)
    check_size(mask)
    start_rc = check_cell(mask, start, "start")
    goal_rc = check_cell(mask, goal, "goal")
    w1f, w2f = _weight(w1, "w1"), _weight(w2, "w2")
    if variant not in VARIANTS:
        raise InputError(f"unknown MHA* variant {variant!r}", "choose 'shared' or 'independent'")
    geodesic_anchor = anchor_heuristic == "geodesic"
    kind = TABLE if geodesic_anchor else heuristic_kind(anchor_heuristic, extra=("geodesic",))
    diag = check_diagonal_cost(diagonal_cost, "octile" if geodesic_anchor else anchor_heuristic)
    cap, budget = limits(max_expansions, time_budget_s)
    if isinstance(heuristics, np.ndarray) and heuristics.ndim == 2:
        heuristics = [heuristics]
    if len(heuristics) == 0:
        raise InputError("mhastar needs at least one inadmissible heuristic", "use astar() for a single heuristic")
    planner = f"mhastar-{variant}"
    bound = w1f * w2f
    if start_rc == goal_rc:
        return SearchResult(
            path=np.array([start_rc], dtype=np.int64), length=0.0, cost=0.0, expansions=0,
            bound=bound, found=True, status="ok", time_s=time.perf_counter() - t0, planner=planner,
        )  # fmt: skip
    free = padded_flat(mask)
    width = mask.shape[1] + 2
    start_i, goal_i = flat_index(start_rc, width), flat_index(goal_rc, width)
    hs = _padded_guides(heuristics, mask)
    if geodesic_anchor:
        h0 = geodesic_distance(mask, goal_rc, diagonal_cost=diag, allow_corner_cutting=bool(allow_corner_cutting))
        h_start = float(h0[start_rc])
        h0 = np.pad(h0, 1, constant_values=np.inf).ravel()
    else:
        h0 = np.zeros(1)
        h_start = _anchor_value(start_rc, goal_rc, kind, diag)
    run = _shared if variant == "shared" else _independent
    if math.isinf(h_start):  # the walking distance already shows the goal out of reach
        status, expansions, parent = NO_PATH, 0, None
    else:
        status, expansions, _, parent = run(free, width, start_i, goal_i, diag, kind, h0, hs, w1f, w2f,
                                            bool(allow_corner_cutting), h_start, cap, budget)  # fmt: skip
    found = status == OK
    path = unflatten(walk_back(parent, start_i, goal_i), width) if found else np.zeros((0, 2), np.int64)
    # The back-pointer chain can be shorter than g(goal): ancestors may have improved
    # after the goal's g was set. The path's own length is the honest cost.
    length = path_length(path, diag) if found else math.inf
    return SearchResult(
        path=path,
        length=length,
        cost=length,
        expansions=int(expansions),
        bound=bound,
        found=found,
        status=STATUS_NAMES[status],
        time_s=time.perf_counter() - t0,
        planner=planner,
    )


def _weight(value: float, name: str) -> float:
    try:
        w = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number >= 1, got {value!r}") from None
    if not (w >= 1.0 and math.isfinite(w)):
        raise InputError(f"{name} must be a finite number >= 1, got {value!r}", "MHA*'s bound w1*w2 needs both >= 1")
    return w


def _padded_guides(heuristics: Sequence[Any], mask: np.ndarray) -> np.ndarray:
    """The checked guides as one ``(padded cells, len(heuristics))`` float64 array.

    All guides of a cell share one cache line. A float32/float64 array of the grid's
    shape is checked and copied in one compiled pass (:func:`fill_guide`); anything
    else, or a guide that fails the check, goes through :func:`per_cell_array`,
    which converts it or raises the precise error. The plain numpy route (convert,
    mask, check, pad, interleave) took ~50 ms on a 2000 x 2000 floor.
    """
    rows, cols = mask.shape
    hs = np.empty((rows + 2, cols + 2, len(heuristics)), dtype=np.float64)
    for i, h in enumerate(heuristics):
        arr = h if isinstance(h, np.ndarray) and h.dtype in _FAST_DTYPES and h.shape == mask.shape else None
        if arr is None or not fill_guide(hs, i, arr, mask):
            fill_guide(hs, i, per_cell_array(h, mask, f"heuristics[{i}]"), mask)
    return hs.reshape(-1, len(heuristics))


def _anchor_value(start: tuple[int, int], goal: tuple[int, int], kind: int, diagonal_cost: float) -> float:
    return float(heuristic(kind, start[0], start[1], goal[0], goal[1], diagonal_cost))


def _shared(free, width, start, goal, diag, kind, h0, hs, w1, w2, cutting, h_start, cap, budget):
    """Drive the SMHA* kernel; return (status, expansions, g(goal), parent)."""
    n = free.size
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int32)
    in_anchor = np.zeros(n, dtype=bool)
    closed_anchor = np.zeros(n, dtype=bool)
    closed_inad = np.zeros(n, dtype=bool)
    hs, turn_queue = _distinct_guides(hs)
    queues = hs.shape[1] + 1
    state: _RunState = {"heaps": new_heaps(queues, initial_capacity(n)), "sizes": np.zeros(queues, np.int64), "turn": 1,
                        "expansions": 0}
    g[start] = 0.0
    in_anchor[start] = True
    state["sizes"][0] = push_value(state["heaps"], 0, 0, w1 * h_start, 0.0, start)
    for q in range(1, queues):
        state["sizes"][q] = push_value(state["heaps"], q, 0, w1 * hs[start, q - 1], 0.0, start)

    def step(stop_at: int) -> tuple[int, int]:
        while True:
            code, state["turn"], state["expansions"] = smhastar_run(
                free, width, goal, diag, kind, h0, hs, turn_queue, w1, w2, cutting, g, parent, in_anchor, closed_anchor,
                closed_inad, state["heaps"], state["sizes"], state["turn"], state["expansions"], stop_at,
            )  # fmt: skip
            if code != NEED_ROOM:
                return code, state["expansions"]
            state["heaps"] = grown(state["heaps"])

    status, expansions = run_in_chunks(step, cap, budget)
    return status, expansions, g[goal], parent


def _distinct_guides(hs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct columns of ``hs`` and, per guide ``i`` (1-based; 0 is the anchor), its SMHA* queue.

    Guides equal on every cell share one queue (see :func:`smhastar_run`): the
    search expands the same states in the same order with half the heap traffic.
    (``np.array_equal`` treats -0.0 and 0.0 as equal; both give the same keys.)
    """
    columns: list[int] = []
    turn_queue = np.zeros(hs.shape[1] + 1, dtype=np.int64)
    for i in range(hs.shape[1]):
        same = next((q for q, c in enumerate(columns) if np.array_equal(hs[:, c], hs[:, i])), None)
        if same is None:
            columns.append(i)
            same = len(columns) - 1
        turn_queue[i + 1] = same + 1
    if len(columns) == hs.shape[1]:
        return hs, turn_queue
    return np.ascontiguousarray(hs[:, columns]), turn_queue


def _independent(free, width, start, goal, diag, kind, h0, hs, w1, w2, cutting, h_start, cap, budget):
    """Drive the IMHA* kernel; return (status, expansions, g(goal), parent) of the winning search."""
    n = free.size
    queues = hs.shape[1] + 1
    g = np.full((queues, n), np.inf)
    parent = np.full((queues, n), -1, dtype=np.int32)
    closed = np.zeros((queues, n), dtype=bool)
    state: _RunState = {"heaps": new_heaps(queues, initial_capacity(n)), "sizes": np.zeros(queues, np.int64),
                        "turn": 1, "expansions": 0, "winner": 0}  # fmt: skip
    g[:, start] = 0.0
    state["sizes"][0] = push_value(state["heaps"], 0, 0, w1 * h_start, 0.0, start)
    for q in range(1, queues):
        state["sizes"][q] = push_value(state["heaps"], q, 0, w1 * hs[start, q - 1], 0.0, start)

    def step(stop_at: int) -> tuple[int, int]:
        while True:
            code, state["turn"], state["expansions"], state["winner"] = imhastar_run(
                free, width, goal, diag, kind, h0, hs, w1, w2, cutting, g, parent, closed,
                state["heaps"], state["sizes"], state["turn"], state["expansions"], stop_at,
            )  # fmt: skip
            if code != NEED_ROOM:
                return code, state["expansions"]
            state["heaps"] = grown(state["heaps"])

    status, expansions = run_in_chunks(step, cap, budget)
    winner = state["winner"]
    return status, expansions, g[winner, goal], parent[winner]
