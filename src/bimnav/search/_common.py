"""Checks and conversions every planner front-end shares (plain Python, no numba)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import InputError, MissionError, ResourceLimitError
from ._grid8 import HEURISTICS, MAX_EXPANSIONS, PAUSED, TIME_BUDGET

NO_LIMIT = np.iinfo(np.int64).max
# expansions per kernel call under a time budget: ~1 ms of search between looks at the clock
BUDGET_CHUNK = 8192
# the heap packs a flat cell index into 32 bits
MAX_CELLS = 2**31 - 1


def as_walkable(walkable: Any) -> np.ndarray:
    """The walkable mask as a 2-D bool array, or an :class:`InputError`."""
    mask = np.asarray(walkable)
    if mask.ndim != 2 or mask.size == 0:
        raise InputError(f"walkable must be a non-empty 2-D array, got shape {mask.shape}")
    if mask.dtype != np.bool_:
        if not (np.issubdtype(mask.dtype, np.number) and np.isin(mask, (0, 1)).all()):
            raise InputError("walkable must be a bool array (or 0/1 numbers)")
        mask = mask.astype(bool)
    return mask


def check_size(mask: np.ndarray) -> None:
    """Refuse grids whose padded cell count does not fit the kernels' 31-bit cell indices."""
    rows, cols = mask.shape
    if (rows + 2) * (cols + 2) > MAX_CELLS:
        raise ResourceLimitError(
            f"a {rows}x{cols} grid is too large to search (more than 2**31 cells)",
            "use a coarser resolution or crop the map",
        )


def check_cell(walkable: np.ndarray, cell: Any, what: str) -> tuple[int, int]:
    """``cell`` as an in-bounds, walkable ``(row, col)``, or a :class:`MissionError`."""
    try:
        row, col = (int(v) for v in cell)
        if (row, col) != tuple(cell):
            raise ValueError
    except (TypeError, ValueError):
        raise MissionError(f"{what} must be a (row, col) pair of integers, got {cell!r}") from None
    rows, cols = walkable.shape
    if not (0 <= row < rows and 0 <= col < cols):
        raise MissionError(
            f"{what} cell ({row}, {col}) is outside the {rows}x{cols} grid",
            "rows and columns count from 0",
        )
    if not walkable[row, col]:
        raise MissionError(f"{what} cell ({row}, {col}) is not walkable", "pick a free cell or inflate less")
    return row, col


def check_diagonal_cost(diagonal_cost: float, heuristic: str) -> float:
    """Validate the diagonal step cost against the heuristic's admissibility."""
    d = float(diagonal_cost)
    if not (1.0 <= d <= 2.0):
        raise InputError(
            f"diagonal_cost must be between 1 and 2, got {diagonal_cost!r}",
            "above 2 a diagonal step is never worth taking; below 1 no heuristic here is admissible",
        )
    if heuristic == "euclidean" and d < math.sqrt(2) - 1e-12:
        raise InputError(
            f"the euclidean heuristic overestimates when diagonal_cost ({d:g}) is below sqrt(2)",
            "use heuristic='octile' or 'chebyshev'",
        )
    return d


def heuristic_kind(heuristic: str, extra: tuple[str, ...] = ()) -> int:
    """The kernel code of a heuristic name, or an :class:`InputError` listing it and ``extra`` names."""
    try:
        return HEURISTICS[heuristic]
    except (KeyError, TypeError):
        raise InputError(
            f"unknown heuristic {heuristic!r}", f"choose one of {', '.join(sorted([*HEURISTICS, *extra]))}"
        ) from None


def limits(max_expansions: int | None, time_budget_s: float | None) -> tuple[int, float]:
    """Kernel-ready limits: an expansion cap (huge if none) and a budget (0 if none)."""
    if max_expansions is None:
        cap = NO_LIMIT
    else:
        if isinstance(max_expansions, bool) or int(max_expansions) != max_expansions or max_expansions < 0:
            raise InputError(f"max_expansions must be a whole number >= 0, got {max_expansions!r}")
        cap = int(max_expansions)
    if time_budget_s is None:
        budget = 0.0
    else:
        budget = float(time_budget_s)
        if not (budget > 0 and math.isfinite(budget)):
            raise InputError(f"time_budget_s must be a positive number of seconds, got {time_budget_s!r}")
    return cap, budget


def padded_flat(mask: np.ndarray) -> np.ndarray:
    """``mask`` with a one-cell ring of False around it, flattened (C order)."""
    return np.pad(mask, 1, constant_values=False).ravel()


def padded_values(values: np.ndarray, dtype: Any, fill: float = 0.0) -> np.ndarray:
    """Per-cell values padded like :func:`padded_flat` and flattened."""
    return np.pad(np.asarray(values, dtype=dtype), 1, constant_values=fill).ravel()


def flat_index(cell: tuple[int, int], padded_width: int) -> int:
    """Flat index of an unpadded ``(row, col)`` in the padded array."""
    return (cell[0] + 1) * padded_width + cell[1] + 1


def unflatten(flat_path: np.ndarray, padded_width: int) -> np.ndarray:
    """(N, 2) unpadded (row, col) cells of padded flat indices."""
    rows, cols = np.divmod(np.asarray(flat_path, dtype=np.int64), padded_width)
    return np.stack([rows - 1, cols - 1], axis=1)


def per_cell_array(values: Any, walkable: np.ndarray, what: str, *, nonnegative: bool = False) -> np.ndarray:
    """Per-cell floats of the grid's shape, finite on walkable cells, else an :class:`InputError`.

    Values on blocked cells are never read by a search, so they may be anything
    (an infinite potential inside a wall is fine); they come back as 0.
    """
    try:
        arr = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be an array of numbers") from None
    if arr.shape != walkable.shape:
        raise InputError(f"{what} must have the grid's shape {walkable.shape}, got {arr.shape}")
    arr[~walkable] = 0.0
    if not np.isfinite(arr).all():
        raise InputError(f"{what} has NaN or infinite values on walkable cells")
    if nonnegative and (arr < 0).any():
        raise InputError(f"{what} must be >= 0 on walkable cells, found {arr.min():g}")
    return arr


def run_in_chunks(
    step: Callable[[int], tuple[int, int]], max_expansions: int, time_budget_s: float
) -> tuple[int, int]:
    """Drive a resumable kernel to the end or to a limit.

    ``step(stop_at)`` runs the kernel until it finishes or has done ``stop_at``
    expansions in total and returns ``(code, expansions)``; ``PAUSED`` means "more
    to do". Without a time budget one call runs to the end (or the expansion cap);
    with one, calls of :data:`BUDGET_CHUNK` expansions alternate with looks at the
    clock. The clock starts after a zero-expansion call, so a first call's JIT
    compilation (or cache load) is not charged to the budget.
    """
    deadline = math.inf
    if time_budget_s > 0:
        code, expansions = step(0)
        if code != PAUSED:
            return code, expansions
        deadline = time.perf_counter() + time_budget_s
    expansions = 0
    while True:
        stop_at = max_expansions if deadline == math.inf else min(max_expansions, expansions + BUDGET_CHUNK)
        code, expansions = step(stop_at)
        if code != PAUSED:
            return code, expansions
        if expansions >= max_expansions:
            return MAX_EXPANSIONS, expansions
        if time.perf_counter() >= deadline:
            return TIME_BUDGET, expansions
