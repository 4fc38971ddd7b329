"""Shapely geometries to cell masks on a grid frame (vectorised, no per-cell Python)."""

from __future__ import annotations

import math

import numpy as np
import shapely

from ..errors import ResourceLimitError

#: Refuse grids above this many cells before allocating anything (about 1.3 GB of masks and fields).
MAX_CELLS = 60_000_000
_QUAD_SEGS = 2  # segments per quarter circle of the obstacle buffer
_SMALL_WINDOW = 4096  # cells: objects with smaller windows are tested in batches, unprepared
_BATCH_POINTS = 1 << 21  # cell centres per batch (bounds the batch's memory)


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
    cols = max(1, math.ceil((x1 + margin - ox) / resolution - 1e-9))
    rows = max(1, math.ceil((y1 + margin - oy) / resolution - 1e-9))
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
    c0 = max(0, math.floor((gx0 - pad - origin[0]) / resolution))
    c1 = min(cols, math.ceil((gx1 + pad - origin[0]) / resolution) + 1)
    r0 = max(0, rows - math.ceil((gy1 + pad - origin[1]) / resolution) - 1)
    r1 = min(rows, rows - math.floor((gy0 - pad - origin[1]) / resolution) + 1)
    if c0 >= c1 or r0 >= r1:
        return None
    return slice(r0, r1), slice(c0, c1)


def rasterize_window(geometry, origin: tuple[float, float], shape: tuple[int, int], resolution: float,
                     *, all_touched: bool = False) -> tuple[slice, slice, np.ndarray] | None:
    """The covered cells of a geometry inside its bounding window: ``(rows, cols, hit)`` or None.

    Same rule as :func:`rasterize`, but nothing the size of the grid is allocated, so
    drawing many small objects costs their windows, not the floor, each.

    Examples
    --------
    >>> from shapely.geometry import box
    >>> rs, cs, hit = rasterize_window(box(0, 0, 1, 1), (0.0, 0.0), (40, 40), 0.5)
    >>> (rs.start, rs.stop, cs.start, cs.stop), int(hit.sum())
    ((37, 40, 0, 3), 4)
    """
    if geometry is None or shapely.is_empty(geometry):
        return None
    inner, outer = _buffers(geometry, resolution) if all_touched else (None, None)
    window = _window(geometry, origin, shape, resolution, 0.5 * resolution if all_touched else 0.0)
    if window is None:
        return None
    rs, cs = window
    return rs, cs, _hit(geometry, inner, outer, rs, cs, origin, shape, resolution, all_touched)


def _buffers(geometry, resolution: float):
    """The obstacle buffers of :func:`_window_hit` (vectorised over an array of geometries).

    A centre within ``r`` (half a cell) of the geometry lies in its buffer by ``r``. The
    polygonal buffer is inscribed in the true one, and the same buffer grown by
    1/cos(half a segment's angle) circumscribes it, so ``contains_xy`` on the two settles every
    centre but those in the thin band between, which get the exact distance test: exact,
    and far cheaper than a distance per centre.
    """
    r = 0.5 * resolution + 1e-9
    inner = shapely.buffer(geometry, r, quad_segs=_QUAD_SEGS)
    outer = shapely.buffer(geometry, r / math.cos(math.pi / (4 * _QUAD_SEGS)) + 1e-9, quad_segs=_QUAD_SEGS)
    return inner, outer


def _windows(bounds: np.ndarray, origin, shape, resolution: float, pad: float):
    """:func:`_window` for an (n, 4) array of bounds: arrays r0, r1, c0, c1 (empty where r1 <= r0)."""
    rows, cols = shape
    with np.errstate(invalid="ignore"):
        b = np.nan_to_num(bounds, nan=0.0)
        c0 = np.maximum(0, np.floor((b[:, 0] - pad - origin[0]) / resolution).astype(np.int64))
        c1 = np.minimum(cols, np.ceil((b[:, 2] + pad - origin[0]) / resolution).astype(np.int64) + 1)
        r0 = np.maximum(0, rows - np.ceil((b[:, 3] + pad - origin[1]) / resolution).astype(np.int64) - 1)
        r1 = np.minimum(rows, rows - np.floor((b[:, 1] - pad - origin[1]) / resolution).astype(np.int64) + 1)
    return r0, r1, c0, c1


def _draw_batch(idx, geoms, inner, outer, values, r0, c0, heights, widths, cells, origin, shape, resolution,
                all_touched, labels, covered) -> None:
    """Draw the small windows of objects ``idx`` (ascending) with one vectorised test per kind."""
    counts = cells[idx]
    owner = np.repeat(np.arange(idx.size), counts)
    local = np.arange(owner.size) - np.repeat(np.cumsum(counts) - counts, counts)
    w = widths[idx][owner]
    rr = r0[idx][owner] + local // w
    cc = c0[idx][owner] + local % w
    x = origin[0] + (cc + 0.5) * resolution
    y = origin[1] + (shape[0] - rr - 0.5) * resolution
    obj = idx[owner]
    if all_touched:
        hit = shapely.contains_xy(inner[obj], x, y)
        band = np.nonzero(~hit)[0]
        band = band[shapely.contains_xy(outer[obj[band]], x[band], y[band])]
        if band.size:
            hit[band] = shapely.dwithin(geoms[obj[band]], shapely.points(x[band], y[band]), 0.5 * resolution + 1e-9)
    else:
        hit = shapely.contains_xy(geoms[obj], x, y)
    flat = (rr * shape[1] + cc)[hit]
    winner = obj[hit]
    # the last object covering a cell wins, as when drawn one after another
    last = flat.size - 1 - np.unique(flat[::-1], return_index=True)[1]
    labels.reshape(-1)[flat[last]] = values[winner[last]]
    if covered is not None:
        covered.reshape(-1)[flat] = True


def _hit(geometry, inner, outer, rs, cs, origin, shape, resolution, all_touched) -> np.ndarray:
    xs = origin[0] + (np.arange(cs.start, cs.stop) + 0.5) * resolution
    ys = origin[1] + (shape[0] - np.arange(rs.start, rs.stop) - 0.5) * resolution
    xx, yy = np.meshgrid(xs, ys)
    big = xx.size > 256  # preparing pays off only for many test points
    if all_touched:
        if big:
            shapely.prepare(inner)
            shapely.prepare(outer)
        hit = shapely.contains_xy(inner, xx, yy)
        band = np.nonzero(~hit & shapely.contains_xy(outer, xx, yy))
        if band[0].size:
            hit[band] = shapely.dwithin(geometry, shapely.points(xx[band], yy[band]), 0.5 * resolution + 1e-9)
    else:
        if big:
            shapely.prepare(geometry)
        hit = shapely.contains_xy(geometry, xx, yy)
    return hit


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
    found = rasterize_window(geometry, origin, shape, resolution, all_touched=all_touched)
    if found is not None:
        rs, cs, hit = found
        mask[rs, cs] |= hit
    return mask


def rasterize_objects(geometries, values, origin: tuple[float, float], shape: tuple[int, int],
                      resolution: float, labels: np.ndarray, *, all_touched: bool = False,
                      covered: np.ndarray | None = None) -> np.ndarray:
    """Write ``values[i]`` into ``labels`` where geometry ``i`` covers a cell, later ones on top.

    One pass over the objects, each drawn in its own window (:func:`rasterize_window`), so
    100,000 small obstacles on a big floor cost their own cells, not 100,000 full-grid masks.
    ``covered`` (bool, optional) is OR-ed with every object's cells. Returns ``labels``.

    Examples
    --------
    >>> from shapely.geometry import box
    >>> lab = np.full((4, 4), -1)
    >>> rasterize_objects([box(0, 0, 1, 1), box(0.5, 0, 2, 0.5)], [3, 5], (0.0, 0.0), (4, 4), 0.5, lab)[2:].tolist()
    [[3, 3, -1, -1], [3, 5, 5, 5]]
    """
    geoms = np.asarray(list(geometries), dtype=object)
    values = np.asarray(list(values), dtype=labels.dtype)
    if values.size != geoms.size:
        raise ValueError(f"{geoms.size} geometries but {len(values)} values")
    if geoms.size == 0:
        return labels
    keep = ~(shapely.is_missing(geoms) | shapely.is_empty(geoms))
    inner, outer = _buffers(geoms, resolution) if all_touched else (geoms, geoms)  # vectorised in GEOS
    r0, r1, c0, c1 = _windows(shapely.bounds(geoms), origin, shape, resolution,
                              0.5 * resolution if all_touched else 0.0)
    cells = np.where(keep & (r1 > r0) & (c1 > c0), (r1 - r0) * (c1 - c0), 0)
    # Objects are drawn in order (a later one wins a shared cell): runs of small windows in
    # one vectorised batch, each large window alone with prepared geometry.
    batch: list[int] = []
    points = 0
    for i in np.nonzero(cells)[0].tolist():
        if cells[i] <= _SMALL_WINDOW:
            batch.append(i)
            points += int(cells[i])
            if points < _BATCH_POINTS:
                continue
        if batch:
            _draw_batch(np.array(batch), geoms, inner, outer, values, r0, c0, r1 - r0, c1 - c0, cells,
                        origin, shape, resolution, all_touched, labels, covered)
            batch, points = [], 0
        if cells[i] > _SMALL_WINDOW:
            rs, cs = slice(int(r0[i]), int(r1[i])), slice(int(c0[i]), int(c1[i]))
            hit = _hit(geoms[i], inner[i], outer[i], rs, cs, origin, shape, resolution, all_touched)
            labels[rs, cs][hit] = values[i]
            if covered is not None:
                covered[rs, cs] |= hit
    if batch:
        _draw_batch(np.array(batch), geoms, inner, outer, values, r0, c0, r1 - r0, c1 - c0, cells,
                    origin, shape, resolution, all_touched, labels, covered)
    return labels
