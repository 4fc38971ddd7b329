"""Cost-aware A* against scipy's Dijkstra with the same weighted edges."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_reference import assert_valid_path, geometric_length, random_mission, reference_cost

from bimnav.errors import InputError
from bimnav.search import astar, cost_astar


@st.composite
def costed_missions(draw):
    free, start, goal, rng = random_mission(draw, st)
    cost = rng.random(free.shape) ** draw(st.sampled_from([1, 3]))
    return free, start, goal, cost


def exposure(path: np.ndarray, cost: np.ndarray) -> float:
    """Sum over steps of step length * cost of the cell stepped into (the penalty part of the objective)."""
    steps = np.abs(np.diff(path, axis=0))
    step_len = np.where(steps.sum(axis=1) == 2, math.sqrt(2), 1.0)
    return float((step_len * cost[path[1:, 0], path[1:, 1]]).sum())


@settings(max_examples=150, deadline=None)
@given(costed_missions(), st.sampled_from([0.5, 1.0, 4.0, 20.0]), st.sampled_from(["euclidean", "octile", "geodesic"]))
def test_weighted_cost_matches_dijkstra(mission, alpha, heuristic):
    free, start, goal, cost = mission
    r = cost_astar(free, start, goal, cost, alpha, heuristic=heuristic)
    expected = reference_cost(free, start, goal, multiplier=1.0 + alpha * cost)
    assert r.found == math.isfinite(expected)
    if r.found:
        assert r.cost == pytest.approx(expected, rel=1e-12, abs=1e-9)
        assert_valid_path(r.path, free, start, goal)
        assert r.length == pytest.approx(geometric_length(r.path))
        assert r.cost == pytest.approx(r.length + alpha * exposure(r.path, cost), rel=1e-12, abs=1e-9)
        assert r.bound == 1.0 and r.planner == "cost_astar"


@settings(max_examples=100, deadline=None)
@given(costed_missions())
def test_alpha_zero_is_plain_astar(mission):
    free, start, goal, cost = mission
    weighted = cost_astar(free, start, goal, cost, alpha=0.0)
    plain = astar(free, start, goal)
    assert weighted.found == plain.found
    if plain.found:
        assert weighted.length == pytest.approx(plain.length, abs=1e-9)
        assert weighted.cost == pytest.approx(plain.length, abs=1e-9)


@settings(max_examples=100, deadline=None)
@given(costed_missions())
def test_larger_alpha_trades_length_for_lower_exposure(mission):
    """For optimal paths, raising alpha never raises the exposure nor lowers the length or the cost."""
    free, start, goal, cost = mission
    results = [cost_astar(free, start, goal, cost, alpha) for alpha in (0.0, 0.5, 2.0, 10.0)]
    if not results[0].found:
        return
    exposures = [exposure(r.path, cost) for r in results]
    lengths = [r.length for r in results]
    costs = [r.cost for r in results]
    assert all(b <= a + 1e-9 for a, b in zip(exposures, exposures[1:]))
    assert all(b >= a - 1e-9 for a, b in zip(lengths, lengths[1:]))
    assert all(b >= a - 1e-9 for a, b in zip(costs, costs[1:]))


def test_danger_band_is_avoided():
    free = np.ones((21, 21), bool)
    cost = np.zeros(free.shape)
    cost[5:16, 8:13] = 1.0  # a dangerous block in the middle of the straight line
    plain = cost_astar(free, (10, 0), (10, 20), cost, alpha=0.0)
    careful = cost_astar(free, (10, 0), (10, 20), cost, alpha=5.0)
    assert exposure(plain.path, cost) > 0 and exposure(careful.path, cost) == 0
    assert careful.length > plain.length


@pytest.mark.parametrize(
    "cost, alpha, words",
    [(-np.ones((3, 3)), 1.0, ">= 0"), (np.full((3, 3), np.nan), 1.0, "NaN"), (np.zeros((2, 3)), 1.0, "shape"),
     (np.zeros((3, 3)), -1.0, "alpha"), (np.zeros((3, 3)), float("inf"), "alpha")],
)  # fmt: skip
def test_bad_costs_raise_input_error(cost, alpha, words):
    with pytest.raises(InputError, match=words):
        cost_astar(np.ones((3, 3), bool), (0, 0), (2, 2), cost, alpha)


def test_infinite_cost_on_blocked_cells_is_ignored():
    free = np.ones((3, 3), bool)
    free[1, 1] = False
    cost = np.where(free, 0.0, np.inf)
    r = cost_astar(free, (0, 0), (2, 2), cost)
    assert r.found and r.cost == pytest.approx(4.0)
