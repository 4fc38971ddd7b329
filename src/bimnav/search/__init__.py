"""Grid search: A*, Multi-Heuristic A*, cost-aware A* and walking distances on 8-connected walkable masks.

All planners take a 2-D bool ``walkable`` array and ``(row, col)`` start/goal cells
and return a :class:`SearchResult`; an unreachable goal is a result with
``found=False``, not an exception. The loops are numba-compiled (cached on disk, see
:mod:`bimnav._jit`), so the first call in a fresh environment pays a compile.
"""

from __future__ import annotations

from .. import _jit  # noqa: F401  (numba cache directory, before numba is imported)
from .astar import astar
from .budget import BudgetResult, budget_astar, path_exposure, tradeoff_sweep
from .costaware import cost_astar
from .geodesic import geodesic_distance
from .mhastar import mhastar
from .result import SearchResult, path_length

__all__ = ["BudgetResult", "SearchResult", "budget_astar", "path_exposure", "tradeoff_sweep", "astar", "cost_astar", "geodesic_distance", "mhastar", "path_length"]
