"""The batched obstacle raster equals drawing each object on its own, cell for cell."""

import numpy as np
import pytest
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, box

from bimnav.geometry.rasterize import rasterize, rasterize_objects, rasterize_window


def _reference_dwithin(geometry, origin, shape, resolution):
    """The definition of all_touched: a cell centre within half a cell of the geometry."""
    rows, cols = shape
    xs = origin[0] + (np.arange(cols) + 0.5) * resolution
    ys = origin[1] + (rows - np.arange(rows) - 0.5) * resolution
    xx, yy = np.meshgrid(xs, ys)
    return shapely.dwithin(geometry, shapely.points(xx, yy), 0.5 * resolution + 1e-9)


def _shapes(n, seed=0, span=9.0):
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        c = rng.uniform(0.5, span, 2)
        kind = k % 6
        if kind == 0:
            out.append(Point(*c).buffer(rng.uniform(0.02, 1.5), quad_segs=int(rng.integers(2, 30))))
        elif kind == 1:
            out.append(box(*c, *(c + rng.uniform(0.01, 2.0, 2))))
        elif kind == 2:
            out.append(LineString([c, c + rng.uniform(-1, 1, 2)]))
        elif kind == 3:
            out.append(Point(*c))
        elif kind == 4:
            out.append(shapely.affinity.rotate(box(*c, *(c + rng.uniform(0.1, 3.0, 2))), rng.uniform(0, 90)))
        else:
            out.append(box(c[0], c[1], c[0] + 6.0, c[1] + 0.2))  # a wall: a large window
    return out


@pytest.mark.slow
def test_all_touched_is_exactly_half_a_cell():
    for res in (0.05, 0.1, 0.037):
        for g in _shapes(60, seed=int(res * 1000)):
            expected = _reference_dwithin(g, (0.0, 0.0), (280, 260), res)
            assert (rasterize(g, (0.0, 0.0), (280, 260), res, all_touched=True) == expected).all()


def test_batch_equals_one_by_one_later_wins():
    shapes = _shapes(400, seed=3)
    shapes[10] = None
    shapes[11] = shapely.Polygon()
    frame = ((0.0, 0.0), (210, 230), 0.05)
    for all_touched in (True, False):
        ref_lab = np.full(frame[1], -1, np.int32)
        ref_occ = np.zeros(frame[1], bool)
        for i, g in enumerate(shapes):
            cells = rasterize(g, *frame, all_touched=all_touched)
            ref_lab[cells] = 100 + i
            ref_occ |= cells
        lab = np.full(frame[1], -1, np.int32)
        occ = np.zeros(frame[1], bool)
        rasterize_objects(shapes, [100 + i for i in range(len(shapes))], *frame, lab, all_touched=all_touched,
                          covered=occ)
        assert (lab == ref_lab).all() and (occ == ref_occ).all()
        assert (lab >= 0).sum() > 1000


def test_window_off_the_grid_and_empty_input():
    assert rasterize_window(box(50, 50, 51, 51), (0.0, 0.0), (10, 10), 0.1) is None
    lab = np.full((5, 5), -1)
    assert rasterize_objects([], [], (0.0, 0.0), (5, 5), 0.1, lab) is lab
