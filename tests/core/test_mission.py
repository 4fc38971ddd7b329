from pathlib import Path

import numpy as np
import pytest

import bimnav
from bimnav.errors import InputError, MissionError, NoPathError
from bimnav.fields import FieldParams
from bimnav.io.scene_json import parse_scene
from bimnav.mission import COMPARE_PLANNERS, PLANNERS, SearchParams

CORRIDOR = Path(bimnav.__file__).parent / "examples" / "corridor.json"
DANGERS = {"Grinder": 0.9, "Other Robot": 0.8, "Chair-Breuer": 0.5, "Basic Wall:Interior Partition": 0.2,
           "Column:Concrete 300x300": 0.2}


@pytest.fixture(scope="module")
def corridor():
    scene = bimnav.load(CORRIDOR)
    return scene, bimnav.floorplan(scene), scene.metadata["missions"][0]


def run_planners(grid, m, keys, **kw):
    return [bimnav.plan(grid, m["start"], m["goal"], planner=k, dangers=DANGERS, **kw) for k in keys]


def test_every_planner_reaches_the_goal_within_its_bound(corridor):
    _, grid, m = corridor
    plans = run_planners(grid, m, COMPARE_PLANNERS)
    best = plans[0].metrics["path_length_m"]
    for p in plans:
        assert p.path[0].tolist() == grid.world_to_cell(m["start"]).tolist()
        assert p.path[-1].tolist() == grid.world_to_cell(m["goal"]).tolist()
        assert p.metrics["path_length_m"] >= best - 1e-9
        # the robot's disc never touches an obstacle
        assert p.metrics["min_clearance_m"] > 0.2
        if PLANNERS[p.planner].search == "cost":
            continue  # its bound is on its own cost, checked below
        assert p.metrics["path_length_m"] <= p.metrics["bound"] * best + 1e-9


def test_cost_aware_astar_is_optimal_for_its_cost(corridor):
    """Cost-aware A*'s cost is no more than the weighted cost of any other planner's path."""
    from bimnav.search.result import path_length

    _, grid, m = corridor
    plans = {p.planner: p for p in run_planners(grid, m, COMPARE_PLANNERS)}
    cost = plans["cost"]
    assert cost.metrics["bound"] == 1.0
    u = cost.fields.repulsive_smoothed.astype(np.float64)
    alpha = cost.search_params.alpha

    def weighted(path):
        a, b = path[:-1], path[1:]
        step = np.where(np.abs(a - b).sum(axis=1) == 2, np.sqrt(2), 1.0)
        return float(np.sum(step * (1 + alpha * u[b[:, 0], b[:, 1]])))

    assert cost.metrics["cost"] == pytest.approx(weighted(cost.path), rel=1e-3)
    for key, p in plans.items():
        assert weighted(p.path) >= cost.metrics["cost"] * (1 - 1e-6), key
    assert path_length(cost.path) * grid.resolution == pytest.approx(cost.metrics["path_length_m"])


def test_plans_stay_off_obstacles_in_configuration_space(corridor):
    _, grid, m = corridor
    p = bimnav.plan(grid, m["start"], m["goal"], planner="mha", robot_radius=0.3, dangers=DANGERS)
    assert grid.walkable[p.path[:, 0], p.path[:, 1]].all()
    assert p.metrics["min_clearance_m"] > 0.3


def test_smoothing_and_danger_weighting_keep_farther_from_objects(corridor):
    _, grid, m = corridor
    # the paper's comparison: no keep-out margins (the default policy already keeps naive A* 0.5 m
    # from the grinder, see tests/core/test_safety.py)
    plans = {p.planner: p for p in run_planners(grid, m, ("astar", "mha_smoothed", "mha"), keep_out={})}
    smooth, naive_m = plans["mha_smoothed"].metrics, plans["astar"].metrics
    assert smooth["ado_m"] >= 1.2 * naive_m["ado_m"]
    assert smooth["path_length_m"] <= 1.05 * naive_m["path_length_m"]
    grinder = {r["family"]: r["closest_m"] for r in plans["mha"].closest}["Grinder"]
    naive = {r["family"]: r["closest_m"] for r in plans["astar"].closest}["Grinder"]
    assert grinder >= naive


def test_start_inside_an_obstacle_names_it(corridor):
    _, grid, m = corridor
    with pytest.raises(MissionError, match="inside 'Grinder'.*nearest free point"):
        bimnav.plan(grid, (6.2, 2.0), m["goal"])
    with pytest.raises(MissionError, match="off the map"):
        bimnav.plan(grid, (-50, 0), m["goal"])
    with pytest.raises(MissionError, match="robot radius"):
        bimnav.plan(grid, (0.1, 1.25), m["goal"], robot_radius=0.3)


def test_unreachable_goal_is_a_clear_error():
    scene = parse_scene({"floor": [{"points": [[0, 0], [10, 0], [10, 4], [0, 4]]}],
                         "obstacles": [{"family": "Wall", "shape": "rectangle", "center": [5, 2], "size": [0.2, 4]}]})
    grid = bimnav.floorplan(scene)
    with pytest.raises(NoPathError, match="cannot be reached"):
        bimnav.plan(grid, (1, 2), (9, 2))


def test_limits_give_no_path_with_the_reason(corridor):
    _, grid, m = corridor
    with pytest.raises(NoPathError, match="expansion limit"):
        bimnav.plan(grid, m["start"], m["goal"], planner="astar",
                    search_params=bimnav.SearchParams(max_expansions=10))


def test_bad_options_are_input_errors(corridor):
    _, grid, m = corridor
    with pytest.raises(InputError, match="planner"):
        bimnav.plan(grid, m["start"], m["goal"], planner="dijkstra")
    with pytest.raises(InputError, match="radius"):
        bimnav.plan(grid, m["start"], m["goal"], robot_radius=-1)
    with pytest.raises(InputError, match="decay_m"):
        FieldParams(decay_m=0)
    with pytest.raises(InputError, match="w1"):
        SearchParams(w1=0.5)


def test_uniform_variants_ignore_dangers_and_weighted_use_them(corridor):
    _, grid, _ = corridor
    from bimnav.fields import object_coefficients

    uniform = object_coefficients(grid, None, 0.5)
    weighted = object_coefficients(grid, DANGERS, 0.5)
    grinder = next(o.id for o in grid.objects if o.family == "Grinder")
    assert uniform[grinder] == 0.5 and weighted[grinder] == 0.9
    assert set(np.unique(list(uniform.values()))) == {0.5}


def test_mha_guides_start_at_the_length_of_the_walk_they_prefer(corridor):
    """A danger-weighted D_goal is rescaled so MHA*'s w2 test does not shut the guide out."""
    from bimnav.fields import mha_guides

    _, grid, m = corridor
    p = bimnav.plan(grid, m["start"], m["goal"], planner="mha", dangers=DANGERS,
                    field_params=FieldParams(detour_weight=2.0))
    f, start = p.fields, tuple(p.path[0])
    assert f.goal_distance[start] > f.walk_length[start] * 1.01  # the cost of the walk exceeds its length
    apf, mix = mha_guides(f, start, grid.resolution, 6.0)
    res = grid.resolution
    assert mix[start] == pytest.approx((f.walk_length[start] + 6.0 * f.repulsive_smoothed[start]) / res, rel=1e-4)
    assert apf[start] == pytest.approx((f.walk_length[start] + 2.0 * f.repulsive_smoothed[start]) / res, rel=1e-4)
    # the order the guide ranks cells in is the danger-weighted walk's
    ratio = f.walk_length[start] / f.goal_distance[start]
    np.testing.assert_allclose(mix, (ratio * f.goal_distance + 6.0 * f.repulsive_smoothed) / res, rtol=1e-4, atol=1e-3)


def test_the_papers_straight_line_heuristics_stay_available(corridor):

    _, grid, m = corridor
    ours = bimnav.plan(grid, m["start"], m["goal"], planner="mha", dangers=DANGERS)
    paper = bimnav.plan(grid, m["start"], m["goal"], planner="mha", dangers=DANGERS,
                        field_params=FieldParams(attraction="euclidean"), search_params=SearchParams(anchor="euclidean"))
    assert paper.params["fields"]["attraction"] == "euclidean" and paper.params["search"]["anchor"] == "euclidean"
    assert ours.params["fields"]["attraction"] == "geodesic" and ours.params["search"]["anchor"] == "geodesic"
    for p in (ours, paper):
        assert p.metrics["bound"] == pytest.approx(2.25)
    # the walking distance knows the corridor's corner: far fewer expansions for the same bound
    assert ours.metrics["expansions"] * 3 < paper.metrics["expansions"]


def test_cells_touching_only_at_a_corner_are_not_connected_without_corner_cutting():
    from bimnav.grid import Grid

    free = np.zeros((10, 10), bool)
    free[:5, :5] = True
    free[5:, 5:] = True  # the two squares touch only at one corner
    grid = Grid(0.1, (0.0, 0.0), free, np.full(free.shape, -1))
    start, goal = (0.15, 0.85), (0.85, 0.15)  # top-left and bottom-right squares (row 0 is the top)
    for planner in ("astar", "mha", "cost"):
        with pytest.raises(NoPathError, match="separate areas"):
            bimnav.plan(grid, start, goal, planner=planner, robot_radius=0.0)
        p = bimnav.plan(grid, start, goal, planner=planner, robot_radius=0.0,
                        search_params=SearchParams(allow_corner_cutting=True))
        assert p.metrics["path_length_m"] > 0
