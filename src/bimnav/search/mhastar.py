"""Multi-Heuristic A* (Aine, Swaminathan, Narayanan, Hwang, Likhachev, IJRR 2016)."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from ._common import (
    as_walkable,
    check_cell,
    check_diagonal_cost,
    flat_index,
    heuristic_kind,
    limits,
    padded_flat,
    per_cell_array,
    unflatten,
)
from ._grid8 import STATUS_NAMES
from ._mha_kernel import imhastar_kernel, smhastar_kernel
from .result import SearchResult, path_length

VARIANTS = {"shared": smhastar_kernel, "independent": imhastar_kernel}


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

    The anchor queue is keyed ``g + w1 * h0`` with the consistent Euclidean distance
    h0 (cells); each array in ``heuristics`` drives one more queue keyed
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
    anchor_heuristic : {"euclidean", "octile", "chebyshev", "zero"}
        The consistent anchor heuristic; the paper uses Euclidean.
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
    >>> r.found, r.length <= r.bound * 6.83, r.bound
    (True, True, 3.0)
    """
    t0 = time.perf_counter()
    mask = as_walkable(walkable)
    start_rc = check_cell(mask, start, "start")
    goal_rc = check_cell(mask, goal, "goal")
    w1f, w2f = _weight(w1, "w1"), _weight(w2, "w2")
    if variant not in VARIANTS:
        raise InputError(f"unknown MHA* variant {variant!r}", "choose 'shared' or 'independent'")
    kind = heuristic_kind(anchor_heuristic)
    diag = check_diagonal_cost(diagonal_cost, anchor_heuristic)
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
    width = mask.shape[1] + 2
    stacked = np.empty((len(heuristics), mask.size + 2 * width + 2 * mask.shape[0]), dtype=np.float64)
    for i, h in enumerate(heuristics):
        values = per_cell_array(h, mask, f"heuristics[{i}]")
        stacked[i] = np.pad(values, 1).ravel()
    status, cost, expansions, flat_path = VARIANTS[variant](
        padded_flat(mask),
        width,
        flat_index(start_rc, width),
        flat_index(goal_rc, width),
        diag,
        kind,
        stacked,
        w1f,
        w2f,
        bool(allow_corner_cutting),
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
