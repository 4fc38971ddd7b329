"""Routes across storeys on the bundled multi-storey models (and the shared duplex's stairs)."""

import json

import numpy as np
import pytest
import yaml
from scipy import ndimage

from bimnav.cli import main
from bimnav.errors import InputError, NoPathError, StoreyError
from bimnav.examples import example_path
from bimnav.examples.build_multistorey import build_hospital, build_office
from bimnav.io import load
from bimnav.mission import MissionConfig, prepare_floor
from bimnav.mission.route import find_transitions, is_lift, landing_cell, run_route

OFFICE = example_path("office_lifts_ramp.ifc")
HOSPITAL = example_path("hospital_wing.ifc")
START = (2.0, 2.0, "Ground Floor")
GOAL = (2.0, 18.0, "Upper Floor")


@pytest.fixture(scope="module")
def office():
    return load(OFFICE, progress=False)


@pytest.fixture(scope="module")
def hospital():
    return load(HOSPITAL, progress=False)


def check_legs(route):
    """Every leg: each cell traversable on its storey, 8-connected steps; legs join at the rides' landings."""
    for leg in route.legs:
        for plan in leg.plans:
            path = plan.path
            assert leg.floor.traversable[path[:, 0], path[:, 1]].all()
            assert (np.abs(np.diff(path, axis=0)).max(axis=1) == 1).all()
            assert np.allclose(plan.waypoints[0], leg.start, atol=1e-9)
            assert np.allclose(plan.waypoints[-1], leg.goal, atol=1e-9)
    assert len(route.legs) == len(route.rides) + 1
    for before, ride, after in zip(route.legs, route.rides, route.legs[1:]):
        assert before.storey == ride["from_storey"] and after.storey == ride["to_storey"]
        assert np.allclose(before.goal, ride["from"], atol=1e-3)
        assert np.allclose(after.start, ride["to"], atol=1e-3)
    assert route.legs[0].storey == route.start[2] and route.legs[-1].storey == route.goal[2]


def test_built_models_match_the_shipped_files():
    for build, path in ((build_office, OFFICE), (build_hospital, HOSPITAL)):
        assert build().to_string() == path.read_text(encoding="utf-8").replace("\r\n", "\n")


def test_transitions_found_in_the_office(office):
    ts = {t.name: t for t in find_transitions(office)}
    assert set(ts) == {"Lift A", "Aufzug Lift B", "Ramp"}
    assert ts["Lift A"].kind == ts["Aufzug Lift B"].kind == "lift"  # by PredefinedType / by name
    ramp = ts["Ramp"]
    assert ramp.kind == "ramp" and ramp.storeys == ("Ground Floor", "Upper Floor")
    assert ramp.slope == pytest.approx(1.2 / 16, abs=1e-3)
    assert ramp.ends["Ground Floor"][0] == pytest.approx(8.0) and ramp.ends["Upper Floor"][0] == pytest.approx(24.0)
    steep = {t.name: t.state for t in find_transitions(office, MissionConfig(route={"max_ramp_slope": 0.05}).route)}
    assert steep["Ramp"] == "too steep"


def test_lift_names():
    from bimnav.scene import SceneObject

    for name in ("Lift 2", "Elevator-A", "Aufzug Nord", "PAX_LIFT"):
        assert is_lift(SceneObject(0, name, name=name)), name
    for name in ("Forklift", "Liftgate", "Shelf"):
        assert not is_lift(SceneObject(0, name, name=name)), name


@pytest.mark.parametrize("route_cfg, via", [
    ({}, "Lift A"),                                                  # the lift is cheapest
    ({"lift_cost_m": 60.0}, "Ramp"),                                 # a dear lift: the ramp
    ({"lifts": {"Lift A": "off"}}, "Ramp"),                          # out of service: the ramp
    ({"lifts": {"Lift A": "off"}, "max_ramp_slope": 0.05}, "Aufzug Lift B"),  # ramp too steep too
])
def test_office_route_goes_through_the_cheapest_usable_transition(office, route_cfg, via):
    cfg = MissionConfig(planners=("mha",), route=route_cfg)
    route = run_route(office, cfg, start=START, goal=GOAL)
    assert [r["name"] for r in route.rides] == [via]
    assert [leg.storey for leg in route.legs] == ["Ground Floor", "Upper Floor"]
    check_legs(route)
    walk = sum(float(leg.chosen.metrics["path_length_m"]) for leg in route.legs)
    assert route.cost_m > walk * 0.5


def test_route_cost_is_the_cheapest_over_the_transitions(office):
    """The chosen ride's total beats each alternative forced by switching the others off."""
    costs = {}
    for only in ("Lift A", "Aufzug Lift B", "Ramp"):
        lifts = {n: "off" for n in ("Lift A", "Aufzug Lift B") if n != only}
        slope = 1.0 if only == "Ramp" else 0.01
        cfg = MissionConfig(planners=("astar",), baseline=None, route={"lifts": lifts, "max_ramp_slope": slope})
        costs[only] = run_route(office, cfg, start=START, goal=GOAL).cost_m
    best = run_route(office, MissionConfig(planners=("astar",), baseline=None, route={"max_ramp_slope": 1.0}),
                     start=START, goal=GOAL)
    assert best.cost_m == pytest.approx(min(costs.values()))
    assert best.rides[0]["name"] == min(costs, key=costs.get)


def test_everything_off_is_a_clear_error(office):
    cfg = MissionConfig(planners=("astar",), route={"lifts": {"*": "off"}, "max_ramp_slope": 0.01})
    with pytest.raises(NoPathError, match="no route joins"):
        run_route(office, cfg, start=START, goal=GOAL)
    with pytest.raises(InputError, match="no lift matches 'Lift Z'"):
        run_route(office, MissionConfig(route={"lifts": {"Lift Z": "off"}}), start=START, goal=GOAL)
    with pytest.raises(StoreyError):
        run_route(office, MissionConfig(), start=(2, 2, "Basement"), goal=GOAL)
    with pytest.raises(InputError, match="start must be"):
        run_route(office, MissionConfig(), start=("a", 2, "Ground Floor"), goal=GOAL)


def test_hospital_lift_out_of_service(hospital):
    cfg = MissionConfig(planners=("cost",))
    near_1 = run_route(hospital, cfg, start=(4, 2, "Ground"), goal=(4, 6, "Ward"))
    assert [r["name"] for r in near_1.rides] == ["Bed Lift 1"]
    off = run_route(hospital, cfg.with_(route={"lifts": {"Bed Lift 1": "off"}}), start=(4, 2, "Ground"),
                    goal=(4, 6, "Ward"))
    assert [r["name"] for r in off.rides] == ["Bed Lift 2"]
    assert off.cost_m > near_1.cost_m
    check_legs(off)
    assert off.rides[0]["from_z"] == 0.0 and off.rides[0]["to_z"] == 3.5


def test_cli_plan_across_storeys_writes_legs_transitions_and_nav2(tmp_path, capsys):
    out = tmp_path / "route"
    rc = main(["plan", str(HOSPITAL), "--start", "4,2", "--start-storey", "Ground", "--goal", "4,6",
               "--goal-storey", "Ward", "--lift", "Bed Lift 1=off", "--lift-cost", "10", "--export", "nav2",
               "--out", str(out), "-q"])
    assert rc == 0, capsys.readouterr().err
    report = json.loads((out / "report.json").read_text())
    assert [leg["storey"] for leg in report["legs"]] == ["Ground", "Ward"]
    assert {"storey", "planner", "path", "metrics"} <= set(report["legs"][0])
    assert [t["name"] for t in report["transitions"]] == ["Bed Lift 2"]
    assert report["transitions"][0]["cost_m"] == pytest.approx(10 + 3)
    assert {t["name"]: t["state"] for t in report["transitions_considered"]}["Bed Lift 1"] == "off"
    path = json.loads((out / "path.json").read_text())
    assert {p[2] for p in path["legs"][0]["waypoints"]} == {0.0} and {p[2] for p in path["legs"][1]["waypoints"]} == {3.5}
    assert (out / "plan.png").read_bytes()[:4] == b"\x89PNG"
    for storey in ("Ground", "Ward"):
        assert (out / "nav2" / storey / "map.yaml").exists() and (out / "nav2" / storey / "path_nav2.yaml").exists()
    points = yaml.safe_load((out / "nav2" / "transitions.yaml").read_text())["waypoints"]
    assert [(p["storey"], p["z"]) for p in points] == [("Ground", 0.0), ("Ward", 3.5)]


@pytest.mark.parametrize("argv, needle", [
    (["--lift", "Lift 9=off"], "no lift matches 'Lift 9'"),
    (["--lift", "Bed Lift 1=broken"], "expected NAME=on or NAME=off"),
    (["--goal-storey", "Attic"], "no storey named 'Attic'"),
])
def test_cli_route_bad_input_is_one_line(tmp_path, capsys, argv, needle):
    base = ["plan", str(HOSPITAL), "--start", "4,2", "--start-storey", "Ground", "--goal", "4,6",
            "--goal-storey", "Ward", "--out", str(tmp_path / "x"), "-q", "--no-figures"]
    if "--goal-storey" in argv:
        base = base[:base.index("--goal-storey")] + base[base.index("--goal-storey") + 2:]
    assert main(base + argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "Traceback" not in err[0]


def test_same_storey_stays_a_single_storey_mission(tmp_path):
    out = tmp_path / "one"
    assert main(["plan", str(HOSPITAL), "--start", "4,2", "--start-storey", "Ward", "--goal", "15,6",
                 "--goal-storey", "Ward", "--out", str(out), "-q", "--no-figures"]) == 0
    report = json.loads((out / "report.json").read_text())
    assert report["storey"] == "Ward" and "legs" not in report


@pytest.mark.slow
def test_duplex_stairs_only_with_stairs(scenes):
    """The shared duplex has two stairs (one per unit) and no lift or ramp: routes need --stairs."""
    duplex = scenes("duplex")
    cfg = MissionConfig(planners=("astar",), baseline=None, route={"stairs": True})
    stairs = [t for t in find_transitions(duplex, cfg.route) if t.kind == "stair"]
    assert len(stairs) == 2 and all(t.storeys == ("Level 1", "Level 2") for t in stairs)
    floors = {s: prepare_floor(duplex, cfg.with_(floor={"storey": s})) for s in ("Level 1", "Level 2")}
    points = []
    for storey, fl in floors.items():  # a point far from the first stair, in its unit
        cell = landing_cell(fl, stairs[0], storey, cfg.route.landing_reach_m)
        labels, _ = ndimage.label(fl.traversable)
        unit = np.argwhere(labels == labels[cell])
        far = unit[np.argmax(np.hypot(*(unit - cell).T))]
        points.append((*map(float, fl.grid.cell_to_world(far)), storey))
    route = run_route(duplex, cfg, start=points[0], goal=points[1], floors=floors)
    assert [r["kind"] for r in route.rides] == ["stair"]
    check_legs(route)
    with pytest.raises(NoPathError, match="stairs not allowed"):
        run_route(duplex, cfg.with_(route={"stairs": False}), start=points[0], goal=points[1], floors=floors)


def test_cli_compare_across_storeys(capsys):
    rc = main(["compare", str(OFFICE), "--start", "2,2", "--start-storey", "Ground Floor", "--goal", "2,18",
               "--goal-storey", "Upper Floor", "--planners", "mha,cost", "--lift", "Lift A=off", "--json", "-q"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r["planner"] for r in doc["results"]] == ["astar", "mha", "cost"]
    assert [t["name"] for t in doc["transitions"]] == ["Ramp"]
    lengths = {r["planner"]: r["path_length_m"] for r in doc["results"]}
    assert lengths["mha"] >= lengths["astar"] - 1e-6 and lengths["astar"] > 16.0  # the ramp's 16 m included
