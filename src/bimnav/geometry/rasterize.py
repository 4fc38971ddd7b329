"""Shapely geometries to cell masks on a grid frame (vectorised, no per-cell Python)."""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..errors import ResourceLimitError

#: Refuse grids above this many cells before allocating anything (about 1.3 GB of masks and fields).
MAX_CELLS = 60_000_000


def grid_frame(bounds: tuple[float, float, float, float], resolution: float,
               margin: float = 0.0, max_cells: int = MAX_CELLS) -> tuple[tuple[float, float], tuple[int, int]]:
    """The origin (lower-left corner) and (rows, cols) of a grid covering ``bounds`` plus ``margin``.

    The origin is snapped to a multiple of ``resolution`` so that the same model always gives
    the same cells.

    Examples
    --------
    >>> grid_frame((0.0, 0.0, 1.0, 0.5), 0.25)
    ((0.0, 0.0), (2, 4))
    """
    x0, y0, x1, y1 = (float(b) for b in bounds)
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1, resolution)) or resolution <= 0:
        raise ResourceLimitError(f"cannot lay a grid over bounds {bounds} at resolution {resolution}")
    # Count cells in floating point first: at a resolution of 1e-300 m the counts overflow
    # anything an int-to-float conversion (or numpy) can take.
    fcols = max(1.0, (x1 - x0 + 2 * margin) / resolution)  # Python floats: inf, never OverflowError
    frows = max(1.0, (y1 - y0 + 2 * margin) / resolution)
    if not (math.isfinite(fcols) and math.isfinite(frows)) or fcols * frows > 2.0 * max_cells:
        raise ResourceLimitError(
            f"a grid over {x1 - x0:.6g} x {y1 - y0:.6g} m at {resolution:g} m would need more memory than allowed "
            f"(over the MAX_CELLS limit)",
            f"use a coarser --resolution (the limit is {max_cells / 1e6:.0f} M cells)",
        )
    ox = math.floor((x0 - margin) / resolution) * resolution
    oy = math.floor((y0 - margin) / resolution) * resolution
    cols = max(1, int(math.ceil((x1 + margin - ox) / resolution - 1e-9)))
    rows = max(1, int(math.ceil((y1 + margin - oy) / resolution - 1e-9)))
    if rows * cols > max_cells:
        raise ResourceLimitError(
            f"a {rows} x {cols} grid ({rows * cols / 1e6:.0f} M cells) at {resolution} m would need more memory than allowed",
            f"use a coarser --resolution (the limit is {max_cells / 1e6:.0f} M cells)",
        )
    return (ox, oy), (rows, cols)


def _window(geometry, origin, shape, resolution, pad):
    """Row/col slices of the grid covering the geometry's bounds (+pad metres), or None."""
    gx0, gy0, gx1, gy1 = shapely.bounds(geometry)
    rows, cols = shape
    c0 = max(0, int(math.floor((gx0 - pad - origin[0]) / resolution)))
    c1 = min(cols, int(math.ceil((gx1 + pad - origin[0]) / resolution)) + 1)
    r0 = max(0, rows - int(math.ceil((gy1 + pad - origin[1]) / resolution)) - 1)
    r1 = min(rows, rows - int(math.floor((gy0 - pad - origin[1]) / resolution)) + 1)
    if c0 >= c1 or r0 >= r1:
        return None
    return slice(r0, r1), slice(c0, c1)


def rasterize(geometry, origin: tuple[float, float], shape: tuple[int, int], resolution: float,
              *, all_touched: bool = False, out: np.ndarray | None = None) -> np.ndarray:
    """Cells of a grid frame covered by a shapely geometry.

    Parameters
    ----------
    geometry
        A shapely (multi)polygon in world metres (lines and points are ignored unless
        ``all_touched``).
    origin, shape, resolution
        The grid frame (see :func:`grid_frame`).
    all_touched
        If False a cell is covered when its centre lies inside the geometry (right for floor
        area); if True when its centre lies within half a cell of it, so thin parts such as
        table legs are never lost (right for obstacles).
    out
        A bool array to OR the result into (returned).

    Examples
    --------
    >>> from shapely.geometry import box
    >>> int(rasterize(box(0, 0, 1, 1), (0.0, 0.0), (4, 4), 0.5).sum())
    4
    """
    mask = np.zeros(shape, dtype=bool) if out is None else out
    if geometry is None or shapely.is_empty(geometry):
        return mask
    pad = 0.5 * resolution if all_touched else 0.0
    window = _window(geometry, origin, shape, resolution, pad)
    if window is None:
        return mask
    rs, cs = window
    xs = origin[0] + (np.arange(cs.start, cs.stop) + 0.5) * resolution
    ys = origin[1] + (shape[0] - np.arange(rs.start, rs.stop) - 0.5) * resolution
    xx, yy = np.meshgrid(xs, ys)
    if all_touched:
        # distance <= r is exact and avoids buffering detailed geometry
        hit = shapely.dwithin(geometry, shapely.points(xx.ravel(), yy.ravel()), 0.5 * resolution + 1e-9)
        hit = hit.reshape(xx.shape)
    else:
        shapely.prepare(geometry)
        hit = shapely.contains_xy(geometry, xx, yy)
    mask[rs, cs] |= hit
    return mask
