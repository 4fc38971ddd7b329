"""Manual danger files: the three forms, YAML and JSON, errors naming the family, overrides, given dangers."""

from __future__ import annotations

import json
import warnings

import pytest
from danger_helpers import fam

from bimnav.errors import InputError
from bimnav.semantics import AssessorWarning, assess, load_manual

FAMS = [fam("Chair"), fam("Grinder"), fam("Basic Wall:Interior - Partition", "IfcWall", 12)]


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_three_forms_in_yaml_and_json(tmp_path):
    a = load_manual(write(tmp_path, "a.yaml", "Chair: 0.7\nGrinder: {danger: 0.95, reason: Spinning disc.}\n"))
    b = load_manual(write(tmp_path, "b.json", json.dumps([{"family": "Chair", "danger": 0.7},
                                                          {"family": "Grinder", "danger": 0.95, "reason": "Spinning disc."}])))
    c = load_manual(write(tmp_path, "c.yml", "- family: Chair\n  danger: 0.7\n- {family: Grinder, danger: 0.95, reason: Spinning disc.}\n"))
    for entries in (a, b, c):
        assert entries["Chair"].danger == 0.7 and entries["Grinder"].danger == 0.95
        assert entries["Grinder"].reason == "Spinning disc."
        assert "by hand" in entries["Chair"].reason


@pytest.mark.parametrize("text, fragment", [
    ("Chair: 1.5\n", "'Chair'"), ("Chair: -0.1\n", "'Chair'"), ("Chair: high\n", "'Chair'"),
    ("Chair: yes\n", "'Chair'"), ("Chair: {reason: none}\n", "'Chair'"), ("Grinder: .nan\n", "'Grinder'"),
    ("- {danger: 0.5}\n", "no 'family'"), ("just a string\n", "holds no family ratings"),
    ("Chair: [0.5\n", "not valid YAML"),
])
def test_bad_values_raise_input_error_naming_the_family(tmp_path, text, fragment):
    with pytest.raises(InputError) as exc:
        load_manual(write(tmp_path, "bad.yaml", text))
    assert fragment in str(exc.value)


def test_missing_file_is_input_error(tmp_path):
    with pytest.raises(InputError, match="(?i)cannot read"):
        load_manual(tmp_path / "nope.yaml")


def test_manual_backend_fills_unnamed_families_from_rules(tmp_path):
    path = write(tmp_path, "m.yaml", "chair: 0.65\n")  # case-insensitive match
    d = {x.family: x for x in assess(FAMS, "manual", manual_file=path)}
    assert d["Chair"].danger == 0.65 and d["Chair"].source == "manual"
    assert d["Grinder"].danger == 0.9 and d["Grinder"].source == "rules (fallback: not in the manual file)"
    assert "not in the manual file" in d["Grinder"].reason


def test_manual_backend_needs_a_file():
    with pytest.raises(InputError, match="needs a danger file"):
        assess(FAMS, "manual")


def test_overrides_apply_on_top_of_any_backend_and_warn_about_unknown_names(tmp_path):
    path = write(tmp_path, "o.yaml", "Basic Wall:Interior - Partition: {danger: 0.05, reason: Padded wall.}\nUnicorn: 0.3\n")
    with pytest.warns(UserWarning, match="Unicorn"):
        d = {x.family: x for x in assess(FAMS, overrides=path)}
    wall = d["Basic Wall:Interior - Partition"]
    assert (wall.danger, wall.reason, wall.source) == (0.05, "Padded wall.", "manual (override)")
    assert d["Chair"].source == "rules"


def test_given_danger_is_kept_unless_overridden(tmp_path):
    fams = [fam("Chair", given_danger=0.1), fam("Grinder", given_danger=0.3)]
    with pytest.warns(AssessorWarning, match="below the 'power_tool' hazard floor"):
        d = {x.family: x for x in assess(fams)}
    assert d["Chair"].danger == 0.1 and d["Chair"].source == "model file"
    # a value set in the model file is the user's decision: kept, but the reason flags the floor
    assert d["Grinder"].danger == 0.3 and not d["Grinder"].floor_applied and "floor" in d["Grinder"].reason
    path = write(tmp_path, "o.yaml", "Chair: 0.6\n")
    with pytest.warns(AssessorWarning, match="'Grinder'"):
        d = {x.family: x for x in assess(fams, overrides=path)}
    assert d["Chair"].danger == 0.6 and d["Chair"].source == "manual (override)"


def test_given_danger_out_of_range_is_input_error():
    with pytest.raises(InputError, match="'Chair'"):
        assess([fam("Chair", given_danger=2.0)])


def test_manual_value_below_a_floor_warns(tmp_path):
    path = write(tmp_path, "m.yaml", "Grinder: 0.1\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        d = {x.family: x for x in assess(FAMS, "manual", manual_file=path)}
    assert d["Grinder"].danger == 0.1
    assert any(issubclass(w.category, AssessorWarning) and "hazard floor" in str(w.message) for w in caught)
