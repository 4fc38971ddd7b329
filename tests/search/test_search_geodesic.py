"""The walking-distance transform against scipy's Dijkstra on the same grid graph."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from search_reference import DIAGONAL, ORTHOGONAL, _shifted, grid_graph, random_mission

from bimnav.errors import InputError, MissionError
from bimnav.search import astar
from bimnav.search._common import flat_index, padded_flat
from bimnav.search._geodesic_kernel import POOL_FULL, UNREACHED, chamfer_dijkstra
from bimnav.search.geodesic import ORTHOGONAL_UNITS, geodesic_distance

SQRT2_UNITS = 41 / 29  # the transform's diagonal step


def reference(free, source, **graph_kwargs) -> np.ndarray:
    cols = free.shape[1]
    dist = dijkstra(grid_graph(free, **graph_kwargs), directed=True, indices=source[0] * cols + source[1])
    return dist.reshape(free.shape)


def weighted_reference(free, source, density) -> np.ndarray:
    """Each step counts round(units * mean density of its two cells) / units, as documented."""
    rows, cols = free.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    src, dst, weight = [], [], []
    for (dr, dc), units in [(d, 29) for d in ORTHOGONAL] + [(d, 41) for d in DIAGONAL]:
        ok = free & _shifted(free, dr, dc)
        if dr and dc:
            ok &= _shifted(free, dr, 0) & _shifted(free, 0, dc)
        r, c = np.nonzero(ok)
        src.append(index[r, c])
        dst.append(index[r + dr, c + dc])
        mean = 0.5 * (density[r, c] + density[r + dr, c + dc])
        weight.append(np.floor(units * mean + 0.5) / ORTHOGONAL_UNITS)
    graph = coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))),
                       shape=(rows * cols, rows * cols)).tocsr()  # fmt: skip
    return dijkstra(graph, directed=True, indices=source[0] * cols + source[1]).reshape(free.shape)


@settings(max_examples=150, deadline=None)
@given(st.data(), st.booleans())
def test_equals_dijkstra_with_the_transform_step_lengths(data, cutting):
    free, source, _, _ = random_mission(data.draw, st)
    d = geodesic_distance(free, source, allow_corner_cutting=cutting)
    ref = reference(free, source, diagonal_cost=SQRT2_UNITS, allow_corner_cutting=cutting)
    assert (np.isinf(d) == np.isinf(ref)).all()
    finite = np.isfinite(ref)
    np.testing.assert_allclose(d[finite], ref[finite], atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(st.data())
def test_weighted_equals_dijkstra_and_reports_the_walk_length(data):
    free, source, _, rng = random_mission(data.draw, st)
    density = 1.0 + 3.0 * rng.random(free.shape)
    d, length = geodesic_distance(free, source, cost=density, return_length=True)
    ref = weighted_reference(free, source, density)
    finite = np.isfinite(ref)
    assert (np.isfinite(d) == finite).all()
    np.testing.assert_allclose(d[finite], ref[finite], atol=1e-9)
    plain = geodesic_distance(free, source)
    # the cheapest walk is at least as long as the shortest, and costs at least its length
    assert (length[finite] >= plain[finite] - 1e-9).all() and (d[finite] >= length[finite] - 1e-9).all()


@settings(max_examples=100, deadline=None)
@given(st.data())
def test_plain_distance_is_a_lower_bound_on_astar_lengths(data):
    free, start, goal, _ = random_mission(data.draw, st)
    d = geodesic_distance(free, goal)
    r = astar(free, start, goal)
    assert r.found == math.isfinite(d[start])
    if r.found:
        assert d[start] <= r.length + 1e-9
        assert d[start] >= r.length * (1 - 4e-4)  # only the 0.03 % short diagonal


def test_consistent_on_every_edge():
    rng = np.random.default_rng(3)
    free = rng.random((60, 70)) > 0.25
    free[30, 35] = True
    d = geodesic_distance(free, (30, 35))
    for (dr, dc), step in [(o, 1.0) for o in ORTHOGONAL] + [(o, math.sqrt(2)) for o in DIAGONAL]:
        both = free & _shifted(free, dr, dc) & np.isfinite(d)
        if dr and dc:
            both &= _shifted(free, dr, 0) & _shifted(free, 0, dc)
        r, c = np.nonzero(both)
        assert (d[r, c] <= step + d[r + dr, c + dc] + 1e-9).all()


def test_walls_blocked_and_cut_off_cells_are_inf():
    free = np.ones((5, 9), bool)
    free[:, 4] = False  # a full wall: the right half is cut off
    d = geodesic_distance(free, (2, 0))
    assert np.isinf(d[:, 4:]).all() and np.isfinite(d[:, :4]).all()
    assert d[2, 0] == 0.0 and d[2, 3] == 3.0


def test_unit_diagonals():
    free = np.ones((4, 4), bool)
    assert geodesic_distance(free, (0, 0), diagonal_cost=1.0)[3, 3] == pytest.approx(3.0)


def test_a_small_pool_is_reported_and_the_front_end_never_runs_out():
    free = np.ones((30, 30), bool)
    padded = padded_flat(free)
    dist = np.full(padded.size, UNREACHED, dtype=np.int64)
    status = chamfer_dijkstra(padded, 32, flat_index((0, 0), 32), 29, 41, np.ones(1), False, False, dist,
                              np.zeros(1, np.int64), np.empty(10, np.int32))  # fmt: skip
    assert status == POOL_FULL
    # a density pattern that makes cells improve many times still gives the exact answer
    density = np.where(np.indices((30, 30)).sum(axis=0) % 2 == 0, 1.0, 900.0)
    d = geodesic_distance(free, (0, 0), cost=density)
    np.testing.assert_allclose(d, weighted_reference(free, (0, 0), density), atol=1e-9)


@pytest.mark.parametrize("cost, match", [
    (np.zeros((5, 5)), "between 1 and 1000"),
    (np.full((5, 5), 2000.0), "between 1 and 1000"),
    (np.full((5, 5), np.nan), "NaN"),
    (np.ones((4, 5)), "shape"),
])  # fmt: skip
def test_bad_cost_raises_input_error(cost, match):
    with pytest.raises(InputError, match=match):
        geodesic_distance(np.ones((5, 5), bool), (0, 0), cost=cost)


def test_bad_source_and_diagonal_raise():
    free = np.ones((5, 5), bool)
    free[1, 1] = False
    with pytest.raises(MissionError):
        geodesic_distance(free, (1, 1))
    with pytest.raises(MissionError):
        geodesic_distance(free, (9, 0))
    with pytest.raises(InputError):
        geodesic_distance(free, (0, 0), diagonal_cost=3.0)


def test_float32_output_matches_and_other_dtypes_are_refused():
    rng = np.random.default_rng(5)
    free = rng.random((40, 50)) > 0.3
    free[0, 0] = True
    d64 = geodesic_distance(free, (0, 0))
    d32, l32 = geodesic_distance(free, (0, 0), cost=np.ones(free.shape), return_length=True, dtype=np.float32)
    assert d32.dtype == l32.dtype == np.float32
    np.testing.assert_allclose(d32, d64.astype(np.float32))
    with pytest.raises(InputError, match="dtype"):
        geodesic_distance(free, (0, 0), dtype=np.int32)
