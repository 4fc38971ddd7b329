"""The benchmark's grids: deterministic, office-like, and with a reachable corner-to-corner mission."""

from __future__ import annotations

import numpy as np
import pytest
from benchmarks.grids import DOOR_WIDTH, benchmark_cases, corner_mission, largest_region, office_floor, random_obstacles
from benchmarks.planners import grid_graph
from scipy import ndimage

from bimnav.search import astar


def test_grids_are_deterministic():
    assert np.array_equal(office_floor(400), office_floor(400))
    assert not np.array_equal(office_floor(400, seed=0), office_floor(400, seed=1))
    assert np.array_equal(random_obstacles(200), random_obstacles(200))


def test_random_grid_density():
    free = random_obstacles(1000)
    assert abs((~free).mean() - 0.2) < 0.005


def test_office_has_rooms_thick_walls_and_doors():
    free = office_floor(1000)
    assert 0.75 < free.mean() < 0.97
    # all rooms connect through door gaps: one free region holds nearly all free cells
    assert largest_region(free).sum() > 0.99 * free.sum()
    # walls: the blocked runs along a row include 2- and 3-cell-thick walls
    runs = []
    for row in (~free)[100:900:50]:
        edges = np.flatnonzero(np.diff(np.r_[0, row.astype(int), 0]))
        runs += (edges[1::2] - edges[::2]).tolist()
    assert {2, 3} <= set(runs)
    # the gaps between rooms are door-sized: shrinking the floor by a door width splits it into many rooms
    _, n_rooms = ndimage.label(ndimage.binary_erosion(free, np.ones((DOOR_WIDTH + 2, DOOR_WIDTH + 2))))
    assert n_rooms >= 10


def test_corner_mission_is_reachable_and_in_opposite_corners():
    for case in benchmark_cases(sizes=(400,), random_size=400):
        free, start, goal = case.walkable, case.start, case.goal
        assert free[start] and free[goal]
        region = largest_region(free)
        assert region[start] and region[goal]
        rows, cols = free.shape
        assert start[0] + start[1] < 0.05 * (rows + cols)
        assert (rows - 1 - goal[0]) + (cols - 1 - goal[1]) < 0.05 * (rows + cols)
        assert astar(free, start, goal).found


def test_corner_mission_picks_the_largest_region():
    free = np.zeros((10, 10), bool)
    free[0:2, 0:2] = True  # small region at the top-left corner
    free[4:10, 3:10] = True
    start, goal = corner_mission(free)
    assert start == (4, 3) and goal == (9, 9)


def test_benchmark_graph_matches_astar():
    from scipy.sparse.csgraph import dijkstra

    case = benchmark_cases(sizes=(400,), random_size=None)[0]
    graph = grid_graph(case.walkable, 2**0.5, False)
    cols = case.walkable.shape[1]
    dist = dijkstra(graph, indices=case.start[0] * cols + case.start[1])
    assert astar(case.walkable, case.start, case.goal).length == pytest.approx(dist[case.goal[0] * cols + case.goal[1]])
