"""The answer parser on garbage: out of range, non-numeric, missing/extra families, prose, fences, free text."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bimnav.errors import AssessorError
from bimnav.semantics.parse import parse_answer, to_danger

KEYS = ["Basic Wall:Interior - Partition", "Chair", "Other Robot", "Grinder"]

# the paper's formatted GPT-3.5 output (Section "LLM Integration"), as plain text
PAPER_TEXT = """Object Evaluation and Danger Coefficients:
- **Basic Wall Interior Partition (x12):**
  - Danger Level: 0.2
  - Reasoning: Static objects, easily navigated around. Low danger level.
- **Chair:**
  - Danger Level: 0.5
  - Reasoning: Potential obstruction, moderate risk.
- **Other Robot:**
  - Danger Level: 0.8
  - Reasoning: Dynamic object with unpredictable movements. Higher risk.
- **Grinder:**
  - Danger Level: 0.9
  - Reasoning: High-risk due to cutting capabilities and potential for serious harm. Highest danger level.
"""


def test_paper_free_text_is_parsed_with_regular_expressions():
    p = parse_answer(PAPER_TEXT, KEYS)
    assert p.method == "regex"
    assert {k: r.danger for k, r in p.ratings.items()} == {
        "Basic Wall:Interior - Partition": 0.2, "Chair": 0.5, "Other Robot": 0.8, "Grinder": 0.9}
    assert p.ratings["Chair"].reason == "Potential obstruction, moderate risk."


def test_schema_mapping_form():
    text = json.dumps({"Chair": {"danger": 0.5, "reason": "Moves."}, "Grinder": {"danger": 0.9, "reason": "Cuts."}})
    p = parse_answer(text, KEYS)
    assert p.method == "json" and p.ratings["Grinder"].danger == 0.9 and p.ratings["Chair"].reason == "Moves."
    assert p.ratings["Chair"].raw == text


def test_list_and_assessments_forms_and_alternative_field_names():
    a = parse_answer(json.dumps({"assessments": [{"family": "Chair", "danger": 0.4, "reason": "Movable seat."}]}), KEYS)
    b = parse_answer(json.dumps([{"Name": "Chair", "Danger Level": "0.4", "Reasoning": "Movable seat."}]), KEYS)
    assert a.ratings["Chair"].danger == b.ratings["Chair"].danger == 0.4
    # a bare number gives no reason: invalid (issue 15), the rules rate it
    with pytest.raises(AssessorError, match="empty reason"):
        parse_answer(json.dumps({"Chair": 0.4}), KEYS)


def test_out_of_range_values_are_invalid_not_clamped():
    # issue 15: 56 of 72 raw answers of a small model were above 1; clamping them to 1 hid that
    text = json.dumps({"Chair": {"danger": 5, "reason": "Movable seat."}, "Grinder": {"danger": -2, "reason": "Rotating blade."},
                       "Other Robot": {"danger": 1.5, "reason": "Moves around."},
                       "Basic Wall:Interior - Partition": {"danger": 0.2, "reason": "Static wall."}})
    p = parse_answer(text, KEYS)
    assert set(p.ratings) == {"Basic Wall:Interior - Partition"}
    assert set(p.clamped) == set(p.invalid) == {"Chair", "Grinder", "Other Robot"}
    assert p.problems["Chair"] == "danger 5 is outside 0..1"


@pytest.mark.parametrize("reason", ["", "   ", "<one sentence>", "string", "0.9", "n/a", "Grinder", "x"])
def test_empty_or_meaningless_reasons_are_invalid(reason):
    text = json.dumps({"1": {"danger": 0.9, "reason": reason}})
    with pytest.raises(AssessorError, match="reason"):
        parse_answer(text, ["Grinder"], {"1": "Grinder"})


def test_non_numeric_values_are_dropped_for_the_rules_to_fill():
    text = json.dumps({"Chair": {"danger": "high", "reason": "Movable seat."}, "Grinder": {"danger": 0.9, "reason": "Rotating blade."},
                       "Other Robot": {"danger": None}, "Basic Wall:Interior - Partition": {"danger": True}})
    p = parse_answer(text, KEYS)
    assert set(p.ratings) == {"Grinder"}
    assert set(p.invalid) == {"Chair", "Other Robot", "Basic Wall:Interior - Partition"}


def test_missing_and_extra_families():
    text = json.dumps({"Chair": {"danger": 0.5, "reason": "Movable seat."}, "Unicorn": {"danger": 0.1, "reason": "?"},
                       "chair ": {"danger": 0.0, "reason": "duplicate, ignored"}})
    p = parse_answer(text, KEYS)
    assert set(p.ratings) == {"Chair"} and p.ratings["Chair"].danger == 0.5
    assert "Unicorn" in p.unknown


def test_family_names_match_ignoring_case_and_punctuation():
    p = parse_answer(json.dumps({"basic wall interior partition": {"danger": 0.3, "reason": "Static wall."},
                                 "GRINDER": {"danger": 0.9, "reason": "Rotating blade."}}), KEYS)
    assert p.ratings["Basic Wall:Interior - Partition"].danger == 0.3 and p.ratings["Grinder"].danger == 0.9


def test_prose_and_markdown_fences_around_json():
    body = json.dumps({"Chair": {"danger": 0.5, "reason": "Movable seat."}, "Grinder": {"danger": 0.95, "reason": "Rotating blade."}})
    for text in (f"Sure! Here you go:\n```json\n{body}\n```\nHope it helps.",
                 f"Here is my answer {body} -- all done", f"```\n{body}\n```", f"{{broken {body}"):
        p = parse_answer(text, KEYS)
        assert p.ratings["Grinder"].danger == 0.95, text


def test_percent_and_number_strings():
    assert to_danger("70%") == (0.7, False)
    assert to_danger("0.9 (high)") == (0.9, False)
    assert to_danger(float("nan")) is None
    assert to_danger(float("inf")) == (1.0, True)
    assert to_danger([0.5]) is None


@pytest.mark.parametrize("text", ["", "I cannot help with that.", "{}", "[]", '{"Unicorn": 0.5}', "null",
                                  '{"Chair": "very"}', "[[[[[[[[", "{" * 5000, '{"assessments": "none"}'])
def test_useless_answers_raise_the_documented_error(text):
    with pytest.raises(AssessorError):
        parse_answer(text, KEYS)


_json = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=20)
    | st.sampled_from(KEYS + ["danger", "reason", "family", "assessments"]),
    lambda kids: st.lists(kids, max_size=5) | st.dictionaries(
        st.sampled_from(KEYS + ["danger", "reason", "family", "assessments", "x", "Danger Level"]) | st.text(max_size=8),
        kids, max_size=5),
    max_leaves=25)


@settings(max_examples=400, deadline=None)
@given(value=_json, prefix=st.text(max_size=30), suffix=st.text(max_size=30))
def test_parser_never_raises_anything_but_assessor_error_on_json(value, prefix, suffix):
    text = prefix + json.dumps(value) + suffix
    try:
        p = parse_answer(text, KEYS)
    except AssessorError:
        return
    assert p.ratings and set(p.ratings) <= set(KEYS)
    for r in p.ratings.values():
        assert 0.0 <= r.danger <= 1.0 and not math.isnan(r.danger) and isinstance(r.reason, str)


@settings(max_examples=400, deadline=None)
@given(text=st.text(max_size=400), keys=st.lists(st.text(max_size=15), max_size=5, unique=True))
def test_parser_never_raises_anything_but_assessor_error_on_text(text, keys):
    try:
        p = parse_answer(text, keys)
    except AssessorError:
        return
    assert set(p.ratings) <= set(keys)
    assert all(0.0 <= r.danger <= 1.0 for r in p.ratings.values())
