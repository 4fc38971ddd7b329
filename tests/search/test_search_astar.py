"""A* against scipy's Dijkstra on the same 8-connected graph, plus its contract."""

from __future__ import annotations

import math

import numpy as np
import pyastar2d
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_reference import assert_valid_path, random_mission, reference_cost

from bimnav.errors import InputError, MissionError
from bimnav.search import SearchResult, astar

SQRT2 = math.sqrt(2)


@st.composite
def missions(draw):
    return random_mission(draw, st)


def office() -> np.ndarray:
    """Two rooms split by a 2-cell wall with a 2-cell door, a table in the right room."""
    free = np.ones((20, 30), bool)
    free[:, 14:16] = False
    free[12:14, 14:16] = True
    free[4:8, 20:26] = False
    return free


def test_open_grid_diagonal_is_exact():
    r = astar(np.ones((10, 10), bool), (0, 0), (9, 9))
    assert r.found and r.status == "ok" and r.bound == 1.0 and r.planner == "astar"
    assert r.length == pytest.approx(9 * SQRT2) and r.cost == pytest.approx(r.length)
    assert len(r.path) == 10


@pytest.mark.parametrize("heuristic", ["euclidean", "octile", "zero", "geodesic"])
def test_office_matches_dijkstra(heuristic):
    free = office()
    r = astar(free, (0, 0), (19, 29), heuristic=heuristic)
    assert r.length == pytest.approx(reference_cost(free, (0, 0), (19, 29)), abs=1e-9)
    assert_valid_path(r.path, free, (0, 0), (19, 29))


def test_no_corner_cutting_by_default():
    # two blocks touching at a corner: the diagonal between them is closed unless cutting is allowed
    free = np.ones((2, 2), bool)
    free[0, 1] = free[1, 0] = False
    assert not astar(free, (0, 0), (1, 1)).found
    cut = astar(free, (0, 0), (1, 1), allow_corner_cutting=True)
    assert cut.found and cut.length == pytest.approx(SQRT2)


def test_heuristics_agree_and_guidance_helps():
    free = office()
    results = {h: astar(free, (0, 0), (19, 29), heuristic=h) for h in ["euclidean", "octile", "zero", "geodesic"]}
    lengths = {h: r.length for h, r in results.items()}
    assert max(lengths.values()) - min(lengths.values()) < 1e-9
    assert results["octile"].expansions <= results["euclidean"].expansions <= results["zero"].expansions
    assert results["geodesic"].expansions < results["octile"].expansions


@settings(max_examples=150, deadline=None)
@given(missions(), st.sampled_from(["euclidean", "octile", "zero", "geodesic"]), st.booleans())
def test_random_grids_match_dijkstra(mission, heuristic, cutting):
    free, start, goal, _ = mission
    r = astar(free, start, goal, heuristic=heuristic, allow_corner_cutting=cutting)
    expected = reference_cost(free, start, goal, allow_corner_cutting=cutting)
    assert r.found == math.isfinite(expected)
    if r.found:
        assert r.length == pytest.approx(expected, abs=1e-9)
        assert r.cost == pytest.approx(expected, abs=1e-9)
        assert_valid_path(r.path, free, start, goal, allow_corner_cutting=cutting)
    else:
        assert r.status == "no_path" and r.path.shape == (0, 2) and math.isinf(r.length)


@settings(max_examples=100, deadline=None)
@given(missions(), st.sampled_from(["octile", "chebyshev", "geodesic"]), st.sampled_from([1.0, 1.2, 1.5, 2.0]))
def test_other_diagonal_costs_match_dijkstra(mission, heuristic, diagonal_cost):
    free, start, goal, _ = mission
    if heuristic == "chebyshev" and diagonal_cost != 1.0:
        diagonal_cost = 1.0
    r = astar(free, start, goal, heuristic=heuristic, diagonal_cost=diagonal_cost)
    expected = reference_cost(free, start, goal, diagonal_cost=diagonal_cost)
    assert r.found == math.isfinite(expected)
    if r.found:
        assert r.length == pytest.approx(expected, abs=1e-9)


@settings(max_examples=100, deadline=None)
@given(missions())
def test_pyastar2d_cost_model_matches_pyastar2d_and_dijkstra(mission):
    """diagonal 1 + chebyshev + corner cutting is pyastar2d's model: same optimal lengths."""
    free, start, goal, _ = mission
    r = astar(free, start, goal, heuristic="chebyshev", diagonal_cost=1.0, allow_corner_cutting=True)
    expected = reference_cost(free, start, goal, diagonal_cost=1.0, allow_corner_cutting=True)
    weights = np.where(free, 1.0, np.inf).astype(np.float32)
    theirs = pyastar2d.astar_path(weights, start, goal, allow_diagonal=True)
    assert r.found == math.isfinite(expected) == (theirs is not None)
    if r.found:
        assert r.length == expected == len(theirs) - 1
        assert_valid_path(r.path, free, start, goal, allow_corner_cutting=True)


def test_unreachable_goal_is_a_result_not_an_exception():
    free = np.ones((5, 5), bool)
    free[:, 2] = False
    r = astar(free, (0, 0), (4, 4))
    assert isinstance(r, SearchResult)
    assert not r.found and r.status == "no_path" and r.path.shape == (0, 2)
    assert r.expansions == 10  # the whole left part was searched
    walk = astar(free, (0, 0), (4, 4), heuristic="geodesic")
    assert not walk.found and walk.status == "no_path" and walk.expansions == 0  # known before searching


def test_start_equals_goal():
    r = astar(np.ones((3, 3), bool), (1, 1), (1, 1))
    assert r.found and r.length == 0.0 and r.path.tolist() == [[1, 1]]


def test_max_expansions_is_respected():
    free = np.ones((60, 60), bool)
    full = astar(free, (0, 0), (59, 59), heuristic="zero")
    assert full.found and full.expansions > 100
    r = astar(free, (0, 0), (59, 59), heuristic="zero", max_expansions=100)
    assert r.status == "max_expansions" and not r.found and r.expansions == 100
    exact = astar(free, (0, 0), (59, 59), heuristic="zero", max_expansions=full.expansions)
    assert exact.found and exact.expansions == full.expansions


def test_time_budget_stops_a_long_search():
    free = np.ones((400, 400), bool)
    r = astar(free, (0, 0), (399, 399), heuristic="zero", time_budget_s=1e-9)
    assert r.status == "time_budget" and not r.found
    assert r.expansions < 400 * 400 - 1  # stopped long before the 159999 expansions a full run needs


@pytest.mark.parametrize(
    "start, goal, words",
    [((-1, 0), (2, 2), "outside"), ((0, 0), (3, 0), "outside"), ((1, 1), (2, 2), "not walkable"),
     ((0, 0), (1, 1), "not walkable"), ((0.5, 0), (2, 2), "integers")],
)  # fmt: skip
def test_bad_start_or_goal_raise_mission_error(start, goal, words):
    free = np.ones((3, 3), bool)
    free[1, 1] = False
    with pytest.raises(MissionError, match=words):
        astar(free, start, goal)


@pytest.mark.parametrize(
    "kwargs, words",
    [({"heuristic": "manhattan"}, "unknown heuristic"), ({"heuristic": "manhattan"}, "geodesic"), ({"heuristic": "euclidean", "diagonal_cost": 1.0}, "overestimates"),
     ({"diagonal_cost": 3.0}, "between 1 and 2"), ({"max_expansions": -1}, "max_expansions"),
     ({"time_budget_s": 0}, "time_budget_s")],
)  # fmt: skip
def test_bad_options_raise_input_error(kwargs, words):
    with pytest.raises(InputError, match=words):
        astar(np.ones((3, 3), bool), (0, 0), (2, 2), **kwargs)


def test_bad_walkable_raises_input_error():
    with pytest.raises(InputError):
        astar(np.ones(5, bool), (0, 0), (0, 1))
    with pytest.raises(InputError):
        astar(np.full((3, 3), 0.5), (0, 0), (0, 1))
    assert astar(np.ones((3, 3), np.uint8), (0, 0), (2, 2)).found
