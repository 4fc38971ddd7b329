"""Multi-Heuristic A* (shared and independent): the w1*w2 bound, validity, limits, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage
from search_reference import assert_valid_path, random_mission, reference_cost

from bimnav.errors import InputError, MissionError
from bimnav.search import astar, mhastar

VARIANTS = ["shared", "independent"]


def apf_like(free: np.ndarray, goal: tuple[int, int], k_rep: float = 20.0, lam: float = 2.0) -> np.ndarray:
    """Repulsion from obstacles plus attraction to the goal, in cell units (like the paper's heuristic)."""
    clearance = ndimage.distance_transform_edt(np.pad(free, 1, constant_values=False))[1:-1, 1:-1]
    rows, cols = np.indices(free.shape)
    to_goal = np.hypot(rows - goal[0], cols - goal[1])
    return k_rep * np.exp(-clearance / lam) + to_goal


@st.composite
def mha_missions(draw):
    free, start, goal, rng = random_mission(draw, st)
    kind = draw(st.sampled_from(["noise", "apf", "misleading"]))
    if kind == "noise":
        h = rng.random(free.shape) * draw(st.sampled_from([1.0, 10.0, 100.0]))
    elif kind == "apf":
        h = apf_like(free, goal)
    else:  # pulls toward the start: the worst guide
        rows, cols = np.indices(free.shape)
        h = 5.0 * np.hypot(rows - start[0], cols - start[1])
    heuristics = [h] if draw(st.booleans()) else [h, apf_like(free, goal)]
    w1 = draw(st.sampled_from([1.0, 1.2, 2.0, 5.0]))
    w2 = draw(st.sampled_from([1.0, 1.5, 3.0]))
    return free, start, goal, heuristics, w1, w2


@settings(max_examples=300, deadline=None)
@given(mha_missions(), st.sampled_from(VARIANTS), st.sampled_from(["euclidean", "geodesic"]))
def test_length_within_bound_of_optimal(mission, variant, anchor):
    free, start, goal, heuristics, w1, w2 = mission
    r = mhastar(free, start, goal, heuristics, w1, w2, variant=variant, anchor_heuristic=anchor)
    optimal = reference_cost(free, start, goal)
    assert r.found == math.isfinite(optimal)
    assert r.bound == pytest.approx(w1 * w2)
    if r.found:
        assert_valid_path(r.path, free, start, goal)
        assert optimal - 1e-9 <= r.length <= w1 * w2 * optimal + 1e-9
        assert r.cost == pytest.approx(r.length)
        if w1 == w2 == 1.0:
            assert r.length == pytest.approx(optimal, abs=1e-9)
    else:
        assert r.status == "no_path" and r.path.shape == (0, 2)


def corridor_with_pillars() -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    free = np.ones((40, 80), bool)
    free[10:30, 20:22] = False
    free[0:15, 40:42] = False
    free[25:40, 55:57] = False
    return free, (20, 2), (20, 77)


@pytest.mark.parametrize("variant", VARIANTS)
def test_apf_guide_keeps_away_from_walls(variant):
    free, start, goal = corridor_with_pillars()
    clearance = ndimage.distance_transform_edt(np.pad(free, 1, constant_values=False))[1:-1, 1:-1]
    plain = astar(free, start, goal)
    guided = mhastar(free, start, goal, [apf_like(free, goal, k_rep=40.0, lam=3.0)], 2.0, 2.0, variant=variant)
    assert guided.found and guided.length <= guided.bound * plain.length
    ado = lambda p: clearance[p[:, 0], p[:, 1]].mean()  # noqa: E731 - average distance to obstacle
    assert ado(guided.path) > ado(plain.path)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("anchor", ["euclidean", "geodesic"])
def test_no_path(variant, anchor):
    free = np.ones((6, 6), bool)
    free[2, :] = False
    r = mhastar(free, (0, 0), (5, 5), [np.zeros((6, 6))], variant=variant, anchor_heuristic=anchor)
    assert not r.found and r.status == "no_path" and math.isinf(r.length)


def rooms_floor(size: int = 120) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """A row of rooms whose doors alternate top and bottom: the walk is far longer than the line."""
    free = np.ones((size, size), bool)
    for i, col in enumerate(range(15, size - 10, 15)):
        free[:, col : col + 2] = False
        door = slice(2, 10) if i % 2 else slice(size - 10, size - 2)
        free[door, col : col + 2] = True
    return free, (size // 2, 2), (size // 2, size - 3)


@pytest.mark.parametrize("variant", VARIANTS)
def test_geodesic_anchor_keeps_the_bound_with_far_fewer_expansions(variant):
    free, start, goal = rooms_floor()
    optimal = reference_cost(free, start, goal)
    guide = [np.full(free.shape, 1e6)]  # never within w2 of the anchor: the anchor does all the work
    straight = mhastar(free, start, goal, guide, 1.5, 1.5, variant=variant)
    walking = mhastar(free, start, goal, guide, 1.5, 1.5, variant=variant, anchor_heuristic="geodesic")
    for r in (straight, walking):
        assert r.found and optimal - 1e-9 <= r.length <= 2.25 * optimal + 1e-9
    assert walking.expansions * 5 < straight.expansions


def test_geodesic_anchor_with_unit_diagonals_stays_within_the_bound():
    free, start, goal = rooms_floor(60)
    optimal = reference_cost(free, start, goal, diagonal_cost=1.0, allow_corner_cutting=True)
    r = mhastar(free, start, goal, [np.zeros(free.shape)], 1.0, 1.0, anchor_heuristic="geodesic",
                diagonal_cost=1.0, allow_corner_cutting=True)
    assert r.found and r.length == pytest.approx(optimal)


@pytest.mark.parametrize("variant", VARIANTS)
def test_max_expansions_is_respected(variant):
    free, start, goal = corridor_with_pillars()
    h = [apf_like(free, goal)]
    full = mhastar(free, start, goal, h, variant=variant)
    assert full.found and full.expansions > 50
    r = mhastar(free, start, goal, h, variant=variant, max_expansions=50)
    assert r.status == "max_expansions" and not r.found and r.expansions == 50


@pytest.mark.parametrize("variant", VARIANTS)
def test_time_budget_stops_a_long_search(variant):
    free = np.ones((300, 300), bool)
    guide = [np.full(free.shape, 1e6)]  # never within w2 of the anchor: the anchor (Dijkstra here) does all the work
    full = mhastar(free, (0, 0), (299, 299), guide, 1.0, 1.0, variant=variant, anchor_heuristic="zero")
    r = mhastar(free, (0, 0), (299, 299), guide, 1.0, 1.0, variant=variant, anchor_heuristic="zero", time_budget_s=1e-9)
    assert full.found and full.expansions > 80_000
    assert r.status == "time_budget" and not r.found and r.expansions < full.expansions


def test_start_equals_goal():
    r = mhastar(np.ones((3, 3), bool), (1, 1), (1, 1), [np.zeros((3, 3))])
    assert r.found and r.length == 0.0 and r.path.tolist() == [[1, 1]]


def test_infinite_potential_inside_walls_is_fine():
    free = np.ones((5, 5), bool)
    free[2, 1:4] = False
    h = np.where(free, 1.0, np.inf)
    assert mhastar(free, (0, 2), (4, 2), [h]).found


@pytest.mark.parametrize("w1, w2", [(0.5, 1.5), (2.0, 0.99), (float("nan"), 1.0), ("x", 1.0)])
def test_weights_below_one_raise_input_error(w1, w2):
    with pytest.raises(InputError, match="w1|w2"):
        mhastar(np.ones((3, 3), bool), (0, 0), (2, 2), [np.zeros((3, 3))], w1, w2)


def test_bad_heuristics_and_variant_raise_input_error():
    free = np.ones((3, 3), bool)
    with pytest.raises(InputError, match="shape"):
        mhastar(free, (0, 0), (2, 2), [np.zeros((3, 4))])
    with pytest.raises(InputError, match="NaN"):
        mhastar(free, (0, 0), (2, 2), [np.full((3, 3), np.nan)])
    with pytest.raises(InputError, match="at least one"):
        mhastar(free, (0, 0), (2, 2), [])
    with pytest.raises(InputError, match="variant"):
        mhastar(free, (0, 0), (2, 2), [np.zeros((3, 3))], variant="focal")
    with pytest.raises(InputError, match="geodesic"):  # the hint lists the choices
        mhastar(free, (0, 0), (2, 2), [np.zeros((3, 3))], anchor_heuristic="manhattan")


def test_start_in_obstacle_raises_mission_error():
    free = np.ones((3, 3), bool)
    free[0, 0] = False
    with pytest.raises(MissionError, match="start"):
        mhastar(free, (0, 0), (2, 2), [np.zeros((3, 3))])
    with pytest.raises(MissionError, match="goal"):
        mhastar(free, (1, 1), (5, 5), [np.zeros((3, 3))])
