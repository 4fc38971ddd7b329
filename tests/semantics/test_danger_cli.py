"""``bimnav assess`` on a real IFC model, and the assessor options other commands reuse."""

from __future__ import annotations

import argparse
import json

import pytest
from danger_helpers import ScriptedEndpoint, closed_port_url, fam

from bimnav.cli import main
from bimnav.cli.assess import add_assessor_options
from bimnav.cli.common import mission_config
from bimnav.mission import assess_families


@pytest.fixture
def threerooms(shared_ifc):
    return str(shared_ifc["3rooms"])


def cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_assess_prints_the_danger_table(capsys, threerooms):
    code, out, err = cli(capsys, "assess", threerooms)
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == "Object evaluation and danger coefficients"
    assert any(line.strip().startswith("Man Standing with Turban (x1)") and " 0.90 " in line for line in lines)
    assert all("[rules]" in line for line in lines[1:])


def test_assess_json(capsys, threerooms):
    code, out, _ = cli(capsys, "assess", threerooms, "--json")
    assert code == 0
    rows = json.loads(out)
    assert rows and all({"family", "ifc_class", "count", "danger", "reason", "source"} <= set(r) for r in rows)
    assert all(0.0 <= r["danger"] <= 1.0 for r in rows)
    heater = next(r for r in rows if r["ifc_class"] == "IfcSpaceHeater")
    assert heater["danger"] >= 0.8 and heater["count"] == 2
    walls = [r for r in rows if r["ifc_class"] == "IfcWall"]
    assert walls and all(r["danger"] == 0.2 for r in walls)


def test_assess_manual_and_overrides(capsys, threerooms, tmp_path):
    code, out, _ = cli(capsys, "assess", threerooms, "--json")
    chair = next(r["family"] for r in json.loads(out) if "Chair" in r["family"])
    f = tmp_path / "m.yaml"
    f.write_text(f"{chair}: {{danger: 0.05, reason: Bolted down.}}\n")
    code, out, _ = cli(capsys, "assess", threerooms, "--json", "--assessor", "manual", "--manual-file", str(f))
    row = next(r for r in json.loads(out) if r["family"] == chair)
    assert code == 0 and (row["danger"], row["reason"], row["source"]) == (0.05, "Bolted down.", "manual")
    code, out, _ = cli(capsys, "assess", threerooms, "--json", "--overrides", str(f), "--normalize", "paper")
    rows = json.loads(out)
    assert sum(r["danger"] for r in rows) == pytest.approx(0.5)
    assert next(r for r in rows if r["family"] == chair)["rating"] == 0.05


def test_assess_openai_endpoint_and_context_file(capsys, threerooms, tmp_path):
    notes = tmp_path / "notes.txt"
    notes.write_text("The heater is switched off.\n")
    answer = json.dumps({"Neufert Retail Dining Chair": {"danger": 0.45, "reason": "Often moved."}})
    with ScriptedEndpoint([answer]) as ep:
        code, out, err = cli(capsys, "assess", threerooms, "--json", "--assessor", "openai",
                             "--base-url", ep.base_url, "--model", "scripted-model", "--context-file", str(notes))
    assert code == 0
    rows = {r["family"]: r for r in json.loads(out)}
    assert rows["Neufert Retail Dining Chair"]["source"] == "openai:scripted-model"
    assert '"The heater is switched off."' in ep.requests[-1]["messages"][1]["content"]
    assert "bimnav: warning:" in err  # the other families were missing from the answer: rules, said so


def test_unreachable_endpoint_warns_and_falls_back(capsys, threerooms):
    code, out, err = cli(capsys, "assess", threerooms, "--assessor", "openai", "--base-url", closed_port_url(),
                         "--model", "m", "--llm-timeout", "5")
    assert code == 0
    assert "bimnav: warning: openai assessor failed" in err
    assert "rules (fallback: The LLM endpoint" in out


@pytest.mark.parametrize("extra, message", [
    (["--assessor", "manual"], "needs a danger file"),
    (["--overrides", "/nonexistent/o.yaml"], "cannot read the manual danger file"),
    (["--context-file", "/nonexistent/notes.txt"], "cannot read the context file"),
    (["--storey", "Attic"], "no storey 'Attic'"),
    (["--assessor", "openai"], "needs an API key"),
    (["--assessor", "llamacpp"], "needs a GGUF model file"),
])
def test_user_errors_are_one_line_and_exit_2(capsys, threerooms, extra, message):
    code, out, err = cli(capsys, "assess", threerooms, *extra)
    assert code == 2 and out == ""
    assert err.startswith("bimnav: error: ") and message in err and len(err.strip().splitlines()) == 1


def test_bad_manual_value_names_the_family(capsys, threerooms, tmp_path):
    f = tmp_path / "m.json"
    f.write_text(json.dumps({"Innenwand": 3}))
    code, _, err = cli(capsys, "assess", threerooms, "--overrides", str(f))
    assert code == 2 and "'Innenwand'" in err and "outside [0, 1]" in err


def test_assessor_options_are_reusable_by_other_commands():
    p = argparse.ArgumentParser()
    p.add_argument("model")
    add_assessor_options(p)
    args = p.parse_args(["x.ifc", "--normalize", "paper", "--context", "busy site"])
    config = mission_config(args)
    assert config.danger.normalize == "paper" and config.danger.context == "busy site"
    out, _ = assess_families([fam("Grinder"), fam("Chair")], config)
    assert [d.family for d in out] == ["Grinder", "Chair"]
    assert sum(d.danger for d in out) == pytest.approx(0.5) and out[0].rating == 0.9
    with pytest.raises(SystemExit):
        p.parse_args(["x.ifc", "--context", "a", "--context-file", "b"])
