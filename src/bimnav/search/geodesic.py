"""Walking distance from one cell to every other cell of an 8-connected grid."""

from __future__ import annotations

import math
from typing import Any, Literal, overload

import numpy as np

from ..errors import InputError
from ._common import as_walkable, check_cell, check_diagonal_cost, check_size, flat_index, padded_flat, per_cell_array
from ._geodesic_kernel import POOL_FULL, UNREACHED, chamfer_dijkstra, fill_density, units_to_cells

# Step lengths in integer units of 1/29 cell; a diagonal rounds down (sqrt(2): 41/29 = 1.41379,
# 0.03 % under), so the plain distance never exceeds the true path length (a consistent heuristic).
ORTHOGONAL_UNITS = 29
# the kernel keeps one bucket per unit of the dearest step
MAX_DENSITY = 1000.0
_FLOATS = (np.dtype(np.float32), np.dtype(np.float64))


@overload
def geodesic_distance(walkable: Any, source: tuple[int, int], *, cost: Any = None,
                      diagonal_cost: float = ..., allow_corner_cutting: bool = False,
                      return_length: Literal[False] = False, dtype: Any = np.float64) -> np.ndarray: ...


@overload
def geodesic_distance(walkable: Any, source: tuple[int, int], *, cost: Any = None,
                      diagonal_cost: float = ..., allow_corner_cutting: bool = False,
                      return_length: Literal[True], dtype: Any = np.float64) -> tuple[np.ndarray, np.ndarray]: ...


def geodesic_distance(walkable: Any, source: tuple[int, int], *, cost: Any = None,
                      diagonal_cost: float = math.sqrt(2), allow_corner_cutting: bool = False,
                      return_length: bool = False,
                      dtype: Any = np.float64) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Length in cells of the shortest 8-connected walk from ``source`` to every cell.

    The walk moves like the planners do (orthogonal step 1, diagonal step about sqrt(2), no
    corner cutting unless asked), so it goes round walls and through doors, unlike the
    straight-line distance. With ``cost``, a step between two cells counts its length times
    the mean of their costs: the cheapest walk then also keeps away from dear cells.

    Steps are counted in whole 1/29ths of a cell, a diagonal rounded down (sqrt(2) counts
    41/29, 0.03 % under) and weighted steps rounded, so the transform runs in linear time
    (Dial's bucket queue). Without ``cost`` the result is a consistent lower bound on the
    planners' path lengths: an admissible heuristic for A* and MHA*'s anchor.

    Parameters
    ----------
    walkable : ndarray of bool, shape (rows, cols)
    source : (row, col)
        A walkable cell (for an attraction towards a goal, the goal).
    cost : ndarray of float, shape (rows, cols), optional
        Cost per unit length, between 1 and 1000 on walkable cells (e.g. ``1 + U_rep``).
    diagonal_cost : float
        Length of a diagonal step, between 1 and 2.
    allow_corner_cutting : bool
        As for :func:`bimnav.search.astar`.
    return_length : bool
        Also return the length in cells of each cell's cheapest walk (with ``cost``, longer
        than the shortest walk where it goes round dear cells).
    dtype : {float64, float32}
        Of the returned arrays (float32 halves their memory).

    Returns
    -------
    distance : ndarray of dtype, shape (rows, cols)
        ``inf`` on blocked cells and on cells the source cannot reach.
    length : ndarray of dtype, shape (rows, cols)
        Only with ``return_length``.

    Raises
    ------
    InputError
        ``cost`` of the wrong shape, or not finite and within [1, 1000] on walkable cells;
        ``diagonal_cost`` outside [1, 2]; another ``dtype``.
    MissionError
        ``source`` outside the grid or not walkable.

    Examples
    --------
    >>> free = np.ones((3, 5), bool); free[:2, 2] = False   # a wall with a gap at the bottom
    >>> d = geodesic_distance(free, (0, 0))
    >>> float(d[0, 4]) > 4.0, bool(np.isinf(d[0, 2]))
    (True, True)
    >>> dear = np.ones((3, 5)); dear[2, :] = 3.0
    >>> bool(geodesic_distance(free, (0, 0), cost=dear)[0, 4] > d[0, 4])
    True
    """
    mask = as_walkable(walkable)
    check_size(mask)
    row, col = check_cell(mask, source, "source")
    diagonal_units = int(math.floor(ORTHOGONAL_UNITS * check_diagonal_cost(diagonal_cost, "octile") + 1e-9))
    out_dtype = np.dtype(dtype)
    if out_dtype not in _FLOATS:
        raise InputError(f"dtype must be float64 or float32, got {dtype!r}")
    weighted = cost is not None
    free = padded_flat(mask)
    density = np.ones(free.size if weighted else 1, dtype=np.float32)
    if weighted and not _density(cost, mask, density):
        values = per_cell_array(cost, mask, "cost")  # raises for a wrong shape or NaN/inf
        if not _density(values, mask, density):
            raise InputError(f"cost must lie between 1 and {MAX_DENSITY:g} on walkable cells",
                             "pass 1 + a non-negative penalty, capped")
    width = mask.shape[1] + 2
    reachable = int(np.count_nonzero(mask))
    walked = np.full(free.size if weighted else 1, UNREACHED, dtype=np.int64)
    for pool_size in (reachable + reachable // 2 + 64, 8 * reachable + 64):
        dist = np.full(free.size, UNREACHED, dtype=np.int64)
        pool = np.empty(pool_size, dtype=np.int32)
        if chamfer_dijkstra(free, width, flat_index((row, col), width), ORTHOGONAL_UNITS, diagonal_units,
                            density, weighted, bool(allow_corner_cutting), dist, walked, pool) != POOL_FULL:  # fmt: skip
            break
    out = _cells(dist, mask.shape, out_dtype)
    if not return_length:
        return out
    return out, (_cells(walked, mask.shape, out_dtype) if weighted else out.copy())


def _density(values: Any, mask: np.ndarray, out: np.ndarray) -> bool:
    """Fill the kernel's padded float32 densities.

    Returns False if ``values`` is not a float array of the grid's shape, or is out of range.
    """
    if not (isinstance(values, np.ndarray) and values.shape == mask.shape and values.dtype in _FLOATS):
        return False
    return bool(fill_density(values, mask, out, MAX_DENSITY))


def _cells(units: np.ndarray, shape: tuple[int, int], dtype: np.dtype) -> np.ndarray:
    """Padded flat integer units as an unpadded float array in cells, inf where not reached."""
    out = np.empty(shape, dtype=dtype)
    units_to_cells(units, shape[0], shape[1], float(ORTHOGONAL_UNITS), out)
    return out
