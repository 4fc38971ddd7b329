"""Keep-out margins, the detour budget, exposure and the nav2 planner on six IFC scenarios.

Distances are checked against the scenario's own geometry (the boxes the IFC was built from),
with shapely, not against the grid.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bimnav import FieldParams, search
from bimnav.errors import InputError
from bimnav.examples.build_safety import SCENARIOS, build_scenario, danger_file
from bimnav.grid import Grid
from bimnav.mission import MissionConfig, plan, plan_floor, prepare_floor
from bimnav.scene import SceneObject

PLANNERS = ("mha", "cost", "nav2", "budget")
TOL = 0.01  # metres: a path between cell centres may dip this much below a margin kept at every cell


@pytest.fixture(scope="module")
def scenario_files(tmp_path_factory):
    out = tmp_path_factory.mktemp("safety")
    files = {}
    for name, sc in SCENARIOS.items():
        ifc = out / f"{name}.ifc"
        build_scenario(name).write(str(ifc))
        dangers = out / f"{name}_dangers.yaml"
        dangers.write_text(yaml.safe_dump(danger_file(sc)), encoding="utf-8")
        files[name] = (ifc, dangers)
    return files


def _floor(files, name, **safety):
    ifc, dangers = files[name]
    cfg = MissionConfig(danger={"assessor": "manual", "manual_file": dangers},
                        robot={"radius_m": SCENARIOS[name].robot_radius},
                        planners=PLANNERS, safety={"max_detour": 0.3, **safety})
    return prepare_floor(ifc, cfg)


def _exact(plan_, item) -> float:
    """Body distance from the path polyline to the item's box, exactly."""
    return float(shapely.distance(shapely.LineString(plan_.waypoints), shapely.box(*item.rect))) - plan_.robot_radius


def _plans(files, name, **safety):
    floor = _floor(files, name, **safety)
    sc = SCENARIOS[name]
    return floor, plan_floor(floor, sc.start, sc.goal)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["door_choice", "narrow_passage", "open_hall", "vehicle_lane", "charging_bay"])
def test_margins_kept_where_a_route_exists(scenario_files, name):
    floor, plans = _plans(scenario_files, name)
    sc = SCENARIOS[name]
    asked = floor.config.safety.keep_out[0][1]
    for p in plans:
        assert not any("no route keeps more" in w for w in p.warnings), p.warnings
        assert p.keep_out and all(not r["relaxed"] for r in p.keep_out)
        for item in sc.items:
            assert _exact(p, item) >= asked - TOL, (p.planner, item.name, _exact(p, item))
        for r in p.keep_out:  # the report's kept_m is the exact distance too
            item = next(i for i in sc.items if i.name == r["object"]["name"])
            assert r["kept_m"] == pytest.approx(_exact(p, item), abs=0.02)


@pytest.mark.slow
def test_door_choice_takes_the_free_side_door(scenario_files):
    _, plans = _plans(scenario_files, "door_choice")
    for p in plans:  # every planner, naive A* included, goes through the side door (y 4.6..5.6)
        at_wall = p.waypoints[np.abs(p.waypoints[:, 0] - 4.1) < 0.06]
        assert (at_wall[:, 1] > 4.5).all(), p.planner


@pytest.mark.slow
def test_dead_end_relaxes_only_the_blocking_margin_and_says_so(scenario_files):
    _, plans = _plans(scenario_files, "dead_end")
    grinder = SCENARIOS["dead_end"].items[0]
    for p in plans:
        (row,) = p.keep_out
        assert row["relaxed"] and row["constraint_m"] < row["asked_m"]
        assert row["kept_m"] >= row["constraint_m"] - TOL  # the relaxed margin still holds, exactly
        assert _exact(p, grinder) == pytest.approx(row["kept_m"], abs=0.02)
        assert any(w.startswith("kept ") and "(asked 0.50 m): no route keeps more" in w for w in p.warnings)
    # as little as needed: past the wall's end (6.0..6.2, y >= 2.6) the centre can be at most
    # about 0.46 m from the grinder's corner (6.2, 1.95), a margin of 0.26 m; the grid's walls
    # (every touched cell) take up to a cell of that
    assert 0.1 <= plans[0].keep_out[0]["constraint_m"] <= 0.27


@pytest.mark.slow
def test_narrow_passage_relaxes_both_machines_evenly(scenario_files):
    _, plans = _plans(scenario_files, "narrow_passage", keep_out=((0.8, 1.0),))
    rows = plans[0].keep_out
    assert len(rows) == 2 and all(r["relaxed"] for r in rows)
    # a 1.6 m gap: the centre is at most 0.8 m from each, so each keeps 0.6 m at most (0.8 - radius)
    for r in rows:
        assert 0.5 <= r["constraint_m"] <= 0.62
        assert r["kept_m"] >= r["constraint_m"] - TOL


@pytest.mark.slow
def test_start_inside_a_zone_leaves_it_the_shortest_way(scenario_files):
    floor = _floor(scenario_files, "open_hall", keep_out=((0.8, 1.5),))
    start = (5.0, 4.0)  # 0.5 m west of the mixer's face: inside its 1.5 m zone
    (p,) = plan_floor(floor, start, (11.0, 4.0), floor.config.with_(planners=("astar",), baseline=None))
    (row,) = p.keep_out
    assert row["start_inside"] and not row["relaxed"]
    assert any("the start is inside" in w for w in p.warnings)
    mixer = shapely.box(*SCENARIOS["open_hall"].items[0].rect)
    d = [mixer.distance(shapely.Point(xy)) for xy in p.waypoints]
    first_out = next(k for k, v in enumerate(d) if v >= 1.5 + 0.2 - TOL)
    assert np.all(np.diff(d[: first_out + 1]) > -1e-9)  # leaving: never closer again on the way out
    assert min(d[first_out:]) >= 1.7 - TOL
    assert first_out * 0.05 <= 1.6  # the shortest way: about 1.2 m of straight exit, not a detour


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_budget_holds_and_exposure_beats_naive_and_nav2(scenario_files, name):
    floor, plans = _plans(scenario_files, name)
    by = {p.planner: p for p in plans}
    astar, nav2, budget = by["astar"], by["nav2"], by["budget"]
    assert budget.metrics["path_length_m"] <= 1.3 * astar.metrics["path_length_m"] + 1e-9
    assert budget.metrics["detour"] <= 0.3 + 1e-9
    assert budget.metrics["exposure"] <= astar.metrics["exposure"] + 1e-9
    # at nav2's own length (or shorter), the budget path has no more exposure than nav2's
    sc = SCENARIOS[name]
    f = max(0.0, nav2.metrics["detour"])
    (same,) = plan_floor(floor, sc.start, sc.goal,
                         floor.config.with_(planners=("budget",), baseline=None, safety={"max_detour": f}))
    assert same.metrics["path_length_m"] <= nav2.metrics["path_length_m"] + 1e-9
    assert same.metrics["exposure"] <= nav2.metrics["exposure"] + 1e-9
    if name in ("door_choice", "open_hall", "charging_bay", "vehicle_lane"):
        assert budget.metrics["exposure"] < astar.metrics["exposure"]
    if name in ("door_choice", "open_hall", "vehicle_lane"):
        assert same.metrics["exposure"] < nav2.metrics["exposure"]
    if name in ("door_choice", "open_hall"):
        assert budget.metrics["exposure"] < 0.9 * astar.metrics["exposure"]


def test_keep_out_api_mapping_and_family():
    g = Grid(0.1, (0.0, 0.0), np.ones((30, 60), bool), np.full((30, 60), -1),
             objects=[SceneObject(0, "Forklift", name="F1")])
    g.labels[12:18, 28:32] = 0
    g.walkable[g.labels == 0] = False
    box = shapely.box(2.8, 1.2, 3.2, 1.8)
    for keep in ({0.8: 1.0}, {"forklift": 1.0}):
        p = plan(g, (0.5, 1.5), (5.5, 1.5), planner="astar", robot_radius=0.0, dangers={"Forklift": 0.9},
                 keep_out=keep)
        d = box.distance(shapely.LineString(p.waypoints))
        assert d >= 1.0 - TOL and p.keep_out[0]["asked_m"] == 1.0
    p = plan(g, (0.5, 1.5), (5.5, 1.5), planner="astar", robot_radius=0.0, dangers={"Forklift": 0.9}, keep_out={})
    assert p.keep_out == [] and box.distance(shapely.LineString(p.waypoints)) < 0.1


def _random_case(data):
    rows, cols = data.draw(st.integers(12, 28)), data.draw(st.integers(12, 28))
    walk = np.ones((rows, cols), bool)
    cost = np.zeros((rows, cols))
    for _ in range(data.draw(st.integers(1, 5))):
        r, c = data.draw(st.integers(0, rows - 3)), data.draw(st.integers(0, cols - 3))
        h, w = data.draw(st.integers(1, 4)), data.draw(st.integers(1, 4))
        walk[r:r + h, c:c + w] = data.draw(st.booleans())
        rr, cc = np.mgrid[:rows, :cols]
        d = np.hypot(rr - (r + h / 2), cc - (c + w / 2))
        cost += data.draw(st.floats(0.1, 1.0)) * np.exp(-d / data.draw(st.floats(1.0, 6.0)))
    free = np.argwhere(walk)
    s = tuple(free[data.draw(st.integers(0, len(free) - 1))])
    g = tuple(free[data.draw(st.integers(0, len(free) - 1))])
    return walk, cost, s, g


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data(), f=st.sampled_from([0.0, 0.05, 0.2, 0.5]))
def test_budget_property_random_grids(data, f):
    """Length <= (1+F) x shortest, always; no other path within the budget has lower exposure than
    the reported lower bound (the tolerance is the bisection gap, ``exposure - lower_bound``)."""
    walk, cost, s, g = _random_case(data)
    b = search.budget_astar(walk, s, g, cost, f)
    short = search.astar(walk, s, g)
    if not short.found:
        assert not b.result.found
        return
    limit = (1 + f) * short.length + 1e-9
    assert b.result.length <= limit
    assert b.lower_bound <= b.exposure + 1e-12
    others = [short.path] + [search.cost_astar(walk, s, g, cost, alpha=a).path for a in (0.1, 0.5, 1, 3, 10, 30, 100)]
    clearance = np.ones_like(cost)
    others.append(search.cost_astar(walk, s, g, clearance * 0 + (cost > 0.3), alpha=2.0).path)
    others.append(search.mhastar(walk, s, g, heuristics=[cost * 10, cost * 30]).path)
    for path in others:
        if search.path_length(path) <= limit:
            assert search.path_exposure(path, cost) >= b.lower_bound - 1e-9


def test_exposure_metric_is_the_integral_of_the_field():
    g = Grid(1.0, (0.0, 0.0), np.ones((1, 6), bool), np.full((1, 6), -1), objects=[SceneObject(0, "X")])
    g.labels[0, 0] = 0
    g.walkable[0, 0] = False
    lam = 1.0
    p = plan(g, (1.5, 0.5), (5.5, 0.5), planner="astar", robot_radius=0.0, dangers={"X": 0.5},
             field_params=FieldParams(decay_m=lam), keep_out={})
    expected = sum(0.5 * math.exp(-d / lam) for d in (2, 3, 4, 5))
    assert p.metrics["exposure"] == pytest.approx(expected, rel=1e-5)
    assert p.metrics["hazard_clearance_m"] is None
    p = plan(g, (1.5, 0.5), (5.5, 0.5), planner="astar", robot_radius=0.0, dangers={"X": 0.9}, keep_out={})
    assert p.metrics["hazard_clearance_m"] == pytest.approx(1.0)


@pytest.mark.slow
def test_manual_file_keep_out_m_sets_a_family_margin(scenario_files, tmp_path):
    ifc, _ = scenario_files["open_hall"]
    dangers = tmp_path / "d.yaml"
    dangers.write_text(yaml.safe_dump({"Wall": 0.2, "Concrete Mixer 140L": {"danger": 0.6, "keep_out_m": 1.2,
                                                                              "reason": "Site rule."}}))
    floor = prepare_floor(ifc, MissionConfig(danger={"assessor": "manual", "manual_file": dangers},
                                             planners=("astar",), baseline=None))
    assert floor.family_margins == {"Concrete Mixer 140L": 1.2}  # danger 0.6: below the default rule's 0.8
    (p,) = plan_floor(floor, SCENARIOS["open_hall"].start, SCENARIOS["open_hall"].goal)
    (row,) = p.keep_out
    assert row["asked_m"] == 1.2 and _exact(p, SCENARIOS["open_hall"].items[0]) >= 1.2 - TOL
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"Concrete Mixer 140L": {"danger": 0.6, "keep_out_m": "far"}}))
    with pytest.raises(InputError, match="keep_out_m"):
        prepare_floor(ifc, MissionConfig(danger={"assessor": "manual", "manual_file": bad}))


def test_explanation_claims_only_what_the_path_keeps_farther_from():
    from bimnav.report.explain import explain

    def summary(planner, grinder, chair):
        return {"planner": planner, "path_length_m": 10.0, "ado_m": 1.0, "min_clearance_m": 0.3, "exposure": 0.5,
                "hazard_clearance_m": grinder, "keep_out": [],
                "closest_approach": [{"family": "Grinder", "danger": 0.9, "closest_m": grinder},
                                     {"family": "Chair", "danger": 0.5, "closest_m": chair}]}

    families = [{"family": "Grinder", "danger": 0.9, "reason": "Cuts.", "source": "rules"},
                {"family": "Chair", "danger": 0.5, "reason": "Moves.", "source": "rules"}]
    text = explain(summary("mha", 2.0, 0.4), summary("astar", 1.0, 0.9), families,
                   {"start": [0, 0], "goal": [1, 1], "robot_radius_m": 0.2})
    keeps, closer = text.split("## What the path keeps away from")[1].split("## What the path comes closer to")
    assert "**Grinder**" in keeps and "**Chair**" not in keeps
    assert "**Chair**" in closer and "-0.50 m" in closer
    assert "exposure" in text and "0.500 m" in text
