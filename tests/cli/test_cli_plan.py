"""The planning commands end to end: plan, compare, demo, evaluate, and their error paths."""

import json
from pathlib import Path

import numpy as np
import pytest

import bimnav
from bimnav.cli import main
from bimnav.examples import example_path, load_missions

CORRIDOR = str(Path(bimnav.__file__).parent / "examples" / "corridor.json")
REPORT_KEYS = {"planner", "path_length_m", "ado_m", "min_clearance_m", "expansions", "time_s", "bound"}


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("bimnav: error:") and "Traceback" not in err[0]
    return err[0]


@pytest.mark.parametrize("planner", ["astar", "mha", "cost"])
def test_plan_writes_report_path_and_picture(tmp_path, capsys, planner):
    out = tmp_path / planner
    rc = main(["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--planner", planner,
               "--out", str(out), "--quiet"])
    assert rc == 0
    report = json.loads((out / "report.json").read_text())
    assert REPORT_KEYS <= set(report)
    assert report["planner"] == planner
    assert report["bound"] == (2.25 if planner == "mha" else 1.0)
    assert {f["family"] for f in report["families"]} >= {"Grinder", "Chair-Breuer", "Other Robot"}
    path = json.loads((out / "path.json").read_text())
    wp = np.array(path["waypoints"])
    assert np.hypot(*(wp[0] - [0.8, 1.25])) < 0.05 and np.hypot(*(wp[-1] - [8.75, 8.3])) < 0.05
    assert path["length_m"] == pytest.approx(report["path_length_m"], abs=1e-6)
    assert (out / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # naive A* is its own baseline: it never claims to keep farther from anything
    assert ("keeps away from" in (out / "explanation.md").read_text()) == (planner != "astar")
    assert not list(out.glob("*.part"))
    assert "ADO" in capsys.readouterr().out


def test_compare_prints_the_papers_table(capsys):
    rc = main(["compare", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--quiet"])
    assert rc == 0
    out = capsys.readouterr().out
    for row in ("Naive A*", "MHA* without smoothing", "MHA* with smoothing", "Danger-weighted MHA*", "Cost-aware A*"):
        assert row in out
    assert "Grinder" in out and "0.90" in out


def test_compare_json_has_ratios(capsys):
    assert main(["compare", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--planners", "mha", "--json",
                 "--quiet"]) == 0
    doc = json.loads(capsys.readouterr().out)
    names = [r["planner"] for r in doc["results"]]
    assert names == ["astar", "mha"]
    assert doc["results"][1]["length_ratio"] >= 1.0


@pytest.mark.parametrize("argv, fragment", [
    (["plan", "missing.json", "--start", "1,1", "--goal", "2,2"], "file not found"),
    (["plan", CORRIDOR, "--start", "6.2,2.0", "--goal", "8.75,8.3"], "inside 'Grinder'"),
    (["plan", CORRIDOR, "--start", "-9,0", "--goal", "8.75,8.3"], "off the map"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--max-expansions", "5", "--planner", "astar"],
     "expansion limit"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--w1", "0.5"], "w1"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--resolution", "0"], "resolution"),
    (["compare", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--planners", "dijkstra"], "unknown planner"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--robot-radius", "3"], "robot radius"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--detour-weight", "-1"], "detour_weight"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--anchor", "manhattan"], "--anchor"),
    (["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--attraction", "magnetic"], "--attraction"),
])
def test_user_mistakes_are_one_line_and_exit_2(tmp_path, capsys, argv, fragment):
    assert main([*argv, "--quiet", *(["--out", str(tmp_path / "o")] if argv[0] == "plan" else [])]) == 2
    assert fragment in one_error_line(capsys)
    assert not (tmp_path / "o" / "report.json").exists()


def test_unreachable_goal(tmp_path, capsys):
    scene = {"floor": [{"points": [[0, 0], [10, 0], [10, 4], [0, 4]]}],
             "obstacles": [{"family": "Wall", "shape": "rectangle", "center": [5, 2], "size": [0.2, 4]}]}
    p = tmp_path / "split.json"
    p.write_text(json.dumps(scene))
    assert main(["plan", str(p), "--start", "1,2", "--goal", "9,2", "--quiet", "--out", str(tmp_path / "o")]) == 2
    assert "cannot be reached" in one_error_line(capsys)


def test_bad_coordinates_are_usage_errors(capsys):
    assert main(["plan", CORRIDOR, "--start", "one,two", "--goal", "1,1"]) == 2
    assert "X,Y" in capsys.readouterr().err


def _door_cells(grid, name):
    door = next(o for o in grid.objects if o.name == name)
    return grid.labels == door.id


@pytest.fixture(scope="module")
def demo1(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo1")
    assert main(["demo", "--out", str(out), "--quiet", "--reproducible"]) == 0
    return out


def test_demo_writes_the_papers_outputs(demo1):
    report = json.loads((demo1 / "report.json").read_text())
    rows = {r["planner"]: r for r in report["results"]}
    assert list(rows) == ["astar", "mha_unsmoothed", "mha_smoothed", "mha"]
    for r in rows.values():
        assert {"planner", "path_length_m", "ado_m", "min_clearance_m", "bound"} <= set(r)
    fams = {f["family"]: f for f in report["families"]}
    grinder = next(f for k, f in fams.items() if "Grinder" in k)
    assert {"family", "danger", "reason", "source"} <= set(grinder) and grinder["danger"] >= 0.8
    for name in ("plan.png", "field_before_smoothing.png", "field_after_smoothing.png", "path_astar.png",
                 "path_mha_unsmoothed.png", "path_mha_smoothed.png", "path_mha.png", "explanation.md", "path.json"):
        assert (demo1 / name).exists(), name
    text = (demo1 / "explanation.md").read_text()
    assert "Grinder" in text and "danger" in text


def test_demo_scenario1_meets_the_papers_gains(demo1):
    """Issue target: smoothed MHA* >= 1.6x naive ADO at <= 1.05x length; danger-weighted >= 1.8x at <= 1.10x."""
    rows = {r["planner"]: r for r in json.loads((demo1 / "report.json").read_text())["results"]}
    base = rows["astar"]
    smooth, danger = rows["mha_smoothed"], rows["mha"]
    assert smooth["ado_m"] >= 1.6 * base["ado_m"] and smooth["path_length_m"] <= 1.05 * base["path_length_m"]
    assert danger["ado_m"] >= 1.8 * base["ado_m"] and danger["path_length_m"] <= 1.10 * base["path_length_m"]
    for r in rows.values():
        assert r["path_length_m"] <= r["bound"] * base["path_length_m"] + 1e-9


def test_demo_scenario2_takes_the_side_door(tmp_path):
    """Naive A* goes through the cluttered main door, the danger-weighted planner through the side door."""
    m = load_missions()["scenario2"]
    scene = bimnav.load(example_path(m["ifc"]))
    grid = bimnav.floorplan(scene, storey=m["storey"])
    main_door, side_door = _door_cells(grid, m["doors"]["main"]["name"]), _door_cells(grid, m["doors"]["side"]["name"])
    out = tmp_path / "demo2"
    assert main(["demo", "--scenario", "2", "--out", str(out), "--quiet"]) == 0
    rows = {r["planner"]: r for r in json.loads((out / "report.json").read_text())["results"]}
    assert set(rows) == {"astar", "mha_unsmoothed", "mha_smoothed", "mha"}
    path = np.array(json.loads((out / "path.json").read_text())["cells"])
    naive = bimnav.plan(grid, tuple(m["start"]), tuple(m["goal"]), planner="astar", robot_radius=m["robot_radius"])

    def crosses(cells, mask):
        return bool(mask[cells[:, 0], cells[:, 1]].any())

    assert crosses(naive.path, main_door) and not crosses(naive.path, side_door)
    assert crosses(path, side_door) and not crosses(path, main_door)


def test_demo_is_byte_identical_with_reproducible(demo1, tmp_path):
    out = tmp_path / "again"
    assert main(["demo", "--out", str(out), "--quiet", "--reproducible"]) == 0
    for name in ("report.json", "path.json", "explanation.md"):
        assert (out / name).read_bytes() == (demo1 / name).read_bytes(), name


def test_evaluate_json(capsys, shared_ifc):
    assert main(["evaluate", str(shared_ifc["3rooms"]), "--missions", "4", "--json", "--quiet"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["missions"] + doc["failures"] == 4
    assert doc["missions"] >= 3  # random missions on this small house all have a route
    for name in ("mha_smoothed", "mha", "cost"):
        for key in ("length_ratio", "ado_ratio"):
            assert set(doc["planners"][name][key]) == {"median", "p10", "p90"}
    assert doc["planners"]["mha_smoothed"]["length_ratio"]["median"] >= 1.0


@pytest.mark.parametrize("planner", ["astar", "cost"])
def test_walking_distance_heuristic_keeps_the_optimum_with_fewer_expansions(tmp_path, planner):
    reports = {}
    for heuristic in ("euclidean", "geodesic"):
        out = tmp_path / heuristic
        assert main(["plan", CORRIDOR, "--start", "0.8,1.25", "--goal", "8.75,8.3", "--planner", planner,
                     "--heuristic", heuristic, "--out", str(out), "--quiet"]) == 0
        reports[heuristic] = json.loads((out / "report.json").read_text())
    straight, walking = reports["euclidean"], reports["geodesic"]
    assert walking["params"]["search"]["heuristic"] == "geodesic"
    key = "path_length_m" if planner == "astar" else "cost"
    assert walking[key] == pytest.approx(straight[key], rel=1e-9)
    assert walking["expansions"] < straight["expansions"]
