"""``--keep-out``, ``--max-detour``, the ``nav2`` row and ``bimnav tradeoff`` at the command line."""

import csv
import json

import pytest
import yaml

from bimnav.cli import main
from bimnav.examples.build_safety import SCENARIOS, build_scenario, danger_file


@pytest.fixture(scope="module")
def dead_end(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-safety")
    files = {}
    for name in ("dead_end", "open_hall"):
        build_scenario(name).write(str(out / f"{name}.ifc"))
        (out / f"{name}.yaml").write_text(yaml.safe_dump(danger_file(SCENARIOS[name])), encoding="utf-8")
        files[name] = (str(out / f"{name}.ifc"), str(out / f"{name}.yaml"))
    return files


def _args(files, name):
    sc = SCENARIOS[name]
    ifc, dangers = files[name]
    return [ifc, "--start", f"{sc.start[0]},{sc.start[1]}", "--goal", f"{sc.goal[0]},{sc.goal[1]}",
            "--assessor", "manual", "--manual-file", dangers, "--quiet"]


@pytest.mark.slow
def test_plan_relaxes_with_a_warning_and_reports_keep_out(tmp_path, capsys, dead_end):
    rc = main(["plan", *_args(dead_end, "dead_end"), "--keep-out", "0.8=1.0", "--keep-out", "0.5=0.3",
               "--max-detour", "0.2", "--out", str(tmp_path)])
    assert rc == 0
    err = capsys.readouterr().err
    assert "bimnav: warning: kept" in err and "(asked 1.00 m): no route keeps more" in err
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["planner"] == "budget" and report["max_detour"] == 0.2
    assert report["detour"] <= 0.2 + 1e-9 and "weight" in report
    (row,) = report["keep_out"]
    assert row["object"]["name"] == "Grinder" and row["asked_m"] == 1.0 and row["relaxed"] is True
    assert set(row["object"]) == {"global_id", "name", "family"} and row["object"]["global_id"]
    assert report["warnings"] and {"exposure", "hazard_clearance_m"} <= set(report)
    assert all("keep_out" in r and "exposure" in r and "detour" in r for r in report["results"])
    text = (tmp_path / "explanation.md").read_text()
    assert "relaxed to" in text and "## Keep-out margins" in text


@pytest.mark.slow
def test_compare_has_the_nav2_and_budget_rows(capsys, dead_end):
    assert main(["compare", *_args(dead_end, "open_hall"), "--max-detour", "0.1", "--json"]) == 0
    rows = {r["planner"]: r for r in json.loads(capsys.readouterr().out)["results"]}
    assert {"astar", "nav2", "budget"} <= set(rows)
    assert rows["budget"]["exposure_ratio"] < 1.0 and rows["budget"]["detour"] <= 0.1 + 1e-9
    assert rows["nav2"]["params"]["label"].startswith("Nav2")
    assert rows["nav2"]["params"]["nav2"] == {"inflation_radius_m": 0.55, "cost_scaling_factor": 3.0,
                                              "cost_travel_multiplier": 2.0}
    assert main(["compare", *_args(dead_end, "open_hall"), "--planners", "nav2"]) == 0
    out = capsys.readouterr().out
    assert "Nav2 Smac 2D (inflation)" in out and "Exposure" in out and "Hazard clear." in out


@pytest.mark.slow
def test_tradeoff_writes_the_front(tmp_path, dead_end):
    assert main(["tradeoff", *_args(dead_end, "open_hall"), "--max-detour", "0.05", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "tradeoff.json").read_text())
    pts = doc["points"]
    assert len(pts) >= 3 and set(pts[0]) == {"detour", "length_m", "exposure", "ado_m", "hazard_clearance_m", "weight"}
    lengths = [p["length_m"] for p in pts]
    exposures = [p["exposure"] for p in pts]
    assert lengths == sorted(lengths) and exposures == sorted(exposures, reverse=True)
    assert doc["budgets"][0]["detour"] <= 0.05 + 1e-9
    with open(tmp_path / "tradeoff.csv", newline="") as fh:
        assert len(list(csv.DictReader(fh))) == len(pts)
    assert (tmp_path / "tradeoff.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("bad", [["--keep-out", "0.8"], ["--keep-out", "x=1"], ["--keep-out", "1.5=1.0"],
                                 ["--keep-out", "0.8=-1"], ["--max-detour", "-0.1"]])
def test_bad_safety_options_are_one_line(capsys, dead_end, bad):
    rc = main(["plan", *_args(dead_end, "open_hall"), *bad, "--out", "/tmp/never-written-bimnav"])
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("bimnav: error:"), err
