"""What every planner returns, and the geometric length of a grid path."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

STATUSES = ("ok", "no_path", "max_expansions", "time_budget")


def path_length(path: np.ndarray, diagonal_cost: float = math.sqrt(2)) -> float:
    """Geometric length of an 8-connected cell path, in cells.

    Orthogonal steps count 1, diagonal steps ``diagonal_cost``.

    Examples
    --------
    >>> path_length(np.array([[0, 0], [0, 1], [1, 2]]))
    2.414213562373095
    >>> path_length(np.zeros((0, 2), int))
    0.0
    """
    p = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    if len(p) < 2:
        return 0.0
    step = np.abs(np.diff(p, axis=0))
    n_diagonal = int(np.count_nonzero((step[:, 0] == 1) & (step[:, 1] == 1)))
    return float((len(step) - n_diagonal) + n_diagonal * diagonal_cost)


def _empty_path() -> np.ndarray:
    return np.zeros((0, 2), dtype=np.int64)


@dataclass
class SearchResult:
    """The outcome of one grid search.

    Attributes
    ----------
    path : ndarray of int, shape (N, 2)
        (row, col) cells from start to goal; shape (0, 2) when nothing was found.
    length : float
        Geometric length of ``path`` in cells (orthogonal step 1, diagonal step
        ``diagonal_cost``); ``inf`` when nothing was found.
    cost : float
        The objective the search minimised (equal to ``length`` for plain A* and
        MHA*, the weighted cost for cost-aware A*); ``inf`` when nothing was found.
    expansions : int
        States expanded (successors generated), over all queues.
    bound : float
        Guaranteed suboptimality factor on ``cost``: 1.0 for A*, ``w1 * w2`` for MHA*.
    found : bool
        Whether ``path`` reaches the goal.
    status : str
        ``"ok"``, ``"no_path"`` (the goal is unreachable), ``"max_expansions"`` or
        ``"time_budget"`` (a limit stopped the search first).
    time_s : float
        Wall time of the call, in seconds.
    planner : str
        Which search produced this, e.g. ``"astar"``, ``"mhastar-shared"``.
    """

    path: np.ndarray = field(default_factory=_empty_path)
    length: float = math.inf
    cost: float = math.inf
    expansions: int = 0
    bound: float = 1.0
    found: bool = False
    status: str = "no_path"
    time_s: float = 0.0
    planner: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"unknown search status {self.status!r}")
