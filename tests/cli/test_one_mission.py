"""One mission, one config: every command and the Python API agree on the danger table and the paths."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import bimnav
from bimnav.cli import main

CORRIDOR = str(Path(bimnav.__file__).parent / "examples" / "corridor.json")
START, GOAL = (0.8, 1.25), (8.75, 8.3)
SETTINGS = ["--robot-radius", "0.25", "--smoothing", "0.4", "--decay", "0.35", "--w1", "1.6", "--quiet"]
CONFIG = bimnav.MissionConfig(robot={"radius_m": 0.25}, fields={"smoothing_sigma_m": 0.4, "decay_m": 0.35},
                              search={"w1": 1.6}, planners=("mha", "cost"))


def table(rows):
    return {r["family"]: (r["danger"], r["reason"], r["source"]) for r in rows}


@pytest.fixture(scope="module")
def api():
    return bimnav.run_mission(CORRIDOR, CONFIG, start=START, goal=GOAL)


def _json_out(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_plan_compare_and_the_api_agree(api, capsys, tmp_path):
    xy = [f"--start={START[0]},{START[1]}", f"--goal={GOAL[0]},{GOAL[1]}"]
    report = _json_out(capsys, ["plan", CORRIDOR, *xy, "--planner", "mha", "--out", str(tmp_path / "p"),
                                "--reproducible", *SETTINGS, "--json"])
    compared = _json_out(capsys, ["compare", CORRIDOR, *xy, "--planners", "mha,cost", *SETTINGS, "--json"])
    expected = table(api.floor.danger_rows)
    assert table(report["families"]) == expected
    assert table(compared["families"]) == expected
    path = json.loads((tmp_path / "p" / "path.json").read_text())
    assert path["cells"] == api.plan("mha").path.tolist()
    for row in compared["results"]:
        p = api.plan(row["planner"])
        assert row["path_length_m"] == pytest.approx(p.metrics["path_length_m"], abs=1e-6)
        assert row["cells"] == p.metrics["cells"]
        assert row["params"] == p.params
    assert [r["planner"] for r in compared["results"]] == ["astar", "mha", "cost"]


def test_a_config_file_gives_the_same_mission(api, capsys, tmp_path):
    cfg = tmp_path / "mission.yaml"
    cfg.write_text("robot: {radius_m: 0.25}\nfields: {smoothing_sigma_m: 0.4, decay_m: 0.35}\nsearch: {w1: 1.6}\n")
    report = _json_out(capsys, ["plan", CORRIDOR, f"--start={START[0]},{START[1]}", f"--goal={GOAL[0]},{GOAL[1]}",
                                "--config", str(cfg), "--out", str(tmp_path / "p"), "--quiet", "--json"])
    assert report["path_length_m"] == pytest.approx(api.plan("mha").metrics["path_length_m"], abs=1e-6)
    assert report["params"] == api.plan("mha").params
    # an option on the command line wins over the file
    report = _json_out(capsys, ["plan", CORRIDOR, f"--start={START[0]},{START[1]}", f"--goal={GOAL[0]},{GOAL[1]}",
                                "--config", str(cfg), "--robot-radius", "0.2", "--out", str(tmp_path / "q"),
                                "--quiet", "--json"])
    assert report["mission"]["robot_radius_m"] == 0.2


def test_evaluate_plans_what_the_api_plans(api, capsys):
    doc = _json_out(capsys, ["evaluate", CORRIDOR, "--missions", "3", "--planners", "mha,cost", "--json", *SETTINGS])
    assert table(doc["families"]) == table(api.floor.danger_rows)
    assert doc["missions"] == 3
    for row in doc["mission_results"]:
        again = bimnav.run_mission(api.floor, CONFIG, start=tuple(row["start"]), goal=tuple(row["goal"]))
        for p in again.plans:
            assert row["results"][p.planner]["path_length_m"] == pytest.approx(p.metrics["path_length_m"], abs=1e-4)


def test_export_writes_the_same_dangers(api, capsys, tmp_path):
    assert main(["export", CORRIDOR, "--out", str(tmp_path / "nav2"), *[a for a in SETTINGS if a != "--robot-radius"
                                                                         and a != "0.25"]]) == 0
    capsys.readouterr()
    features = json.loads((tmp_path / "nav2" / "objects.geojson").read_text())["features"]
    exported = {f["properties"]["family"]: f["properties"]["family_danger"] for f in features}
    expected = {k: v[0] for k, v in table(api.floor.danger_rows).items()}
    assert {k: v for k, v in exported.items() if k in expected} == expected
    assert set(expected) <= set(exported)


def test_the_same_floor_serves_many_missions(api):
    """A prepared floor reused by run_mission gives the very plans a fresh run gives."""
    again = bimnav.run_mission(api.floor, start=START, goal=GOAL)
    for a, b in zip(api.plans, again.plans):
        assert np.array_equal(a.path, b.path)
    with pytest.raises(bimnav.InputError, match="another robot"):
        bimnav.run_mission(api.floor, CONFIG.with_(robot={"radius_m": 0.3}), start=START, goal=GOAL)
