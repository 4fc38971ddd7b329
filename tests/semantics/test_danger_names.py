"""Issue 15: the rules read the whole name (head noun, modifiers, negation, languages), use what the
model says, read --context, give an interval, run in linear time, and meet the benchmark targets."""

from __future__ import annotations

import time
import warnings

import pytest
from danger_helpers import fam
from hypothesis import given, settings
from hypothesis import strategies as st

from bimnav.cli import main
from bimnav.scene import Family
from bimnav.semantics import AssessorWarning, Rating, assess
from bimnav.semantics.benchmark import default_benchmark, load_benchmark, score
from bimnav.semantics.names import MAX_NAME_CHARS, tokenize
from bimnav.semantics.pipeline import _interval
from bimnav.semantics.rules import match_family, parse_context, read_text

# every name in the bullets of issue 15, with the tier it belongs in
ISSUE_NAMES = {
    "Ride-on Floor Polisher": "high", "CNC Machining Centre - Floor Standing": "high", "Wall Chaser": "high",
    "Post Driver": "high", "Press Brake with light curtain": "high", "MEWP parked by wall": "high",
    "Pedestrian Guard Rail": "low", "Workbench - Fixed with Cabinets": "medium", "Hot Desk": "medium",
    "Human Resources Desk": "medium", "Stapler": "low", "Forklift-free zone sign": "low",
    "Hand Pallet Truck": "medium", "Fixed Ladder": "medium", "Recessed Fire Extinguisher Cabinet": "low",
    "Polisher": "high", "Floor Polisher": "high", "MEWP": "high", "Qwxz-77; this is a window": "medium",
    "CNC": "high", "Machining Centre": "high", "Telehandler": "high", "Order Picker": "high", "Tugger": "high",
    "Bandsaw": "high", "Spindle Moulder": "high", "Autoclave": "high", "Kiln": "high", "Forge": "high",
    "Deep Fat Fryer": "high", "Plate Compactor": "high", "Waste Compactor": "high", "Baler": "high",
    "E-Scooter": "high", "Forklfit": "high", "Scafold": "high", "Lorries": "high", "MEWP parked by wall ": "high",
    "FTS": "high", "HGV": "high", "UPS": "high", "Chariot élévateur": "high", "Carretilla elevadora": "high",
    "Meuleuse": "high", "Hormigonera": "high", "Flurförderzeug": "high", "Fahrerloses Transportsystem": "high",
    "Welder": "high", "Diesel Forklift": "high", "Cabinet": "medium", "Door-Single 36\" x 84\"": "low",
}
TIER_RANGE = {"high": (0.65, 1.0), "medium": (0.31, 0.64), "low": (0.0, 0.3)}


def rate(name: str, **kw) -> float:
    return match_family(fam(name, **kw)).danger


@pytest.fixture(scope="module")
def bench():
    return load_benchmark()


# ------------------------------------------------------------------ the issue's names
@pytest.mark.parametrize("name, tier", sorted(ISSUE_NAMES.items()))
def test_issue_names_are_in_the_benchmark_in_their_tier(bench, name, tier):
    rows = {r.name: r for r in bench}
    name = name.strip()
    assert name in rows, f"{name!r} missing from {default_benchmark().name}"
    assert rows[name].tier == tier
    lo, hi = TIER_RANGE[tier]
    row = rows[name]
    assert lo <= match_family(row.family()).danger <= hi, (name, match_family(row.family()).reason)


def test_reasons_name_the_actual_hazard():
    assert "arc" in match_family(fam("Welder")).reason and "fumes" in match_family(fam("Welder")).reason
    assert "crush" in match_family(fam("Diesel Forklift")).reason
    assert "rule 'vehicle'" in match_family(fam("Diesel Forklift")).reason
    assert "fall" in match_family(fam("Floor Opening")).reason
    assert "burns" in match_family(fam("Deep Fat Fryer")).reason
    assert "shock" in match_family(fam("UPS")).reason and "uninterruptible" in match_family(fam("UPS")).reason
    m = match_family(fam("Forklift-free zone sign"))
    assert m.floor is None and "'forklift' is negated" in m.reason
    assert "read from 'forklfit'" in match_family(fam("Forklfit")).reason


def test_the_head_decides_in_each_language():
    assert read_text("Floor Scrubber").best.category.id == "machinery"      # en: last noun
    assert read_text("Pedestrian Barrier").best.category.id == "barrier"
    assert read_text("Forklift Parking Sign").best.category.id == "marker"
    assert read_text("Lift Door").best.category.id == "door"
    assert read_text("Gabelstapler").best.category.id == "vehicle"          # de: last part of the compound
    assert read_text("Bürostuhl").best.category.id == "seating"
    assert read_text("Panneau interdit aux chariots").best.category.id == "marker"  # fr: first noun
    assert read_text("Mesa de trabajo").best.category.id == "table"          # es: first noun
    assert read_text("Cartello divieto carrelli").best.category.id == "marker"     # it
    assert read_text("M_Tall Cabinet-Single Door(2)").best.category.id == "storage"  # Revit Family-Variant


def test_plurals_compounds_misspellings_abbreviations():
    assert rate("Lorries") == rate("Lorry") == 0.9
    assert rate("Carrelli elevatori") == 0.9 and rate("Stühle") == 0.5
    assert rate("Schubmaststapler") == 0.9 and rate("Stapler") < 0.3  # the office stapler; the German compound
    assert match_family(fam("Scafold")).evidence == "fuzzy"
    # a known word is never "corrected" into another, and short words are never corrected
    assert rate("Cable Tray") == 0.3 and match_family(fam("Cable")).category is None
    assert match_family(fam("Grill")).category.id == "hot_equipment"
    assert rate("AGVs") == 0.85 and rate("MEWPs") == 0.9
    assert match_family(fam("ups and downs")).category is None or rate("ups and downs") < 0.8  # UPS only in capitals


# ------------------------------------------------------------------ invariants (property tests)
HEADS = ["grinder", "forklift", "robot", "heater", "welder", "chair", "desk", "cabinet", "wall", "door", "sink",
         "Gabelstapler", "Schleifmaschine", "scaffold", "column", "trolley", "stair"]
MODIFIERS = ["floor", "wall", "pedestrian", "office", "steel", "mobile", "hot", "electric", "large", "ride-on",
             "human", "red", "gas", "diesel", "timber", "blue", "industrial", "new", "existing", "heavy", "portable",
             "chemical", "robot", "forklift", "door", "window", "kitchen", "lab", "Makita", "2000", "M_", "x"]


@settings(max_examples=300, deadline=None)
@given(head=st.sampled_from(HEADS), mods=st.lists(st.sampled_from(MODIFIERS), min_size=1, max_size=4))
def test_a_modifier_never_lowers_a_name_below_its_head(head, mods):
    base = match_family(fam(head))
    m = match_family(fam(" ".join([*mods, head])))
    assert m.danger >= base.danger, (mods, head, m.reason)
    if base.floor is not None:
        assert m.floor is not None and m.floor >= base.floor


@settings(max_examples=200, deadline=None)
@given(head=st.sampled_from(HEADS), tail=st.lists(st.sampled_from(MODIFIERS + HEADS), min_size=1, max_size=4),
       joint=st.sampled_from([" with ", " for ", " by ", " near ", " parked by ", "; ", ". ", " (", ", for "]))
def test_words_after_a_breaker_never_lower_the_head(head, tail, joint):
    base = match_family(fam(head)).danger
    assert match_family(fam(head + joint + " ".join(tail))).danger >= base


HAZARDS = ["grinder", "forklift", "robot", "heater", "welder", "concrete mixer", "MEWP", "excavator", "boiler"]
NON_HAZARD_HEADS = ["door", "wall", "cabinet", "desk", "rail", "room", "zone", "column", "shelf", "gate"]
MARKERS = ["sign", "symbol", "label", "marking", "parking sign", "warning sign"]


@settings(max_examples=200, deadline=None)
@given(hazard=st.sampled_from(HAZARDS), head=st.sampled_from(NON_HAZARD_HEADS + MARKERS))
def test_a_floor_applies_only_when_the_hazard_is_the_head(hazard, head):
    assert match_family(fam(f"{hazard} {head}")).floor is None      # the hazard is a modifier
    assert match_family(fam(f"{hazard}-free {head}")).floor is None
    assert match_family(fam(f"{hazard} {head}")).danger < 0.8 or head not in MARKERS
    if head not in MARKERS:
        assert match_family(fam(f"{head} {hazard}")).floor is not None  # now the hazard is the head


@settings(max_examples=40, deadline=None)
@given(n=st.integers(min_value=1, max_value=200_000), word=st.sampled_from(["Grinder ", "Forklift-free ", "x"]))
def test_cost_is_bounded_by_the_name_cap(n, word):
    text = (word * (n // len(word) + 1))[:n]
    assert len(tokenize(text)) <= MAX_NAME_CHARS
    t0 = time.perf_counter()
    match_family(fam(text, names=[text] * 20, descriptions=[text] * 20))
    assert time.perf_counter() - t0 < 0.5


def test_linear_time_with_a_cap():
    def cost(n: int) -> float:
        f = fam(("Angle Grinder with Forklift " * (n // 28 + 1))[:n])
        best = float("inf")
        for _ in range(5):
            t0 = time.perf_counter()
            match_family(f)
            best = min(best, time.perf_counter() - t0)
        return best

    small, huge = cost(200), cost(100_000)
    assert huge < 20 * small + 0.002  # capped: 500 x the text is not 500 x the time
    assert huge < 0.01


# ------------------------------------------------------------------ what the model says
def test_precedence_name_then_type_then_classification_then_class():
    # the specific word beats the generic class row
    assert match_family(fam("Cabinet", "IfcFurniture")).category.id == "storage"
    assert match_family(fam("Qwxz", "IfcFurniture")).category.id == "furniture"
    # PredefinedType and ObjectType when the name says nothing
    lift = Family("Proxy 12", "IfcTransportElement", 1, [], [], {}, [], [], predefined_types=["ELEVATOR"],
                  classes=["IfcTransportElement"])
    assert match_family(lift).category.id == "vehicle" and match_family(lift).floor == 0.8
    proxy = Family("Object-771", "IfcBuildingElementProxy", 1, [], [], {}, [], [], object_types=["Forklift"])
    m = match_family(proxy)
    assert m.category.id == "vehicle" and m.floor == 0.8 and m.evidence == "class" and "ObjectType" in m.reason
    # classification title, then its code
    ext = Family("Item 4", None, 1, [], [], {}, [], [], classification=["Uniclass:Pr_40_50_28 Fire extinguishers"])
    assert match_family(ext).category.id == "fire_equipment"
    stair = Family("Item 5", None, 1, [], [], {}, [], [], classification=["Uniclass:Ss_35_10_30"])
    assert match_family(stair).category.id == "stair" and match_family(stair).by_class
    omni = Family("Item 6", None, 1, [], [], {}, [], [], classification=["OmniClass:23-23 11 00"])
    assert match_family(omni).category.id == "vehicle"
    # a family of mixed classes keeps the strictest class floor, whatever the name says
    mixed = Family("Kitchen Unit", "IfcFurniture", 3, [], [], {}, [], [], classes=["IfcFurniture", "IfcBurner"])
    m = match_family(mixed)
    assert m.floor == 0.8 and m.floor_category == "hot_equipment" and m.danger >= 0.8


def test_pset_flags():
    built_in = fam("Office Chair", "IfcFurniture", properties={"Pset_FurnitureTypeCommon.IsBuiltIn": True})
    assert match_family(built_in).danger == 0.35 and "IsBuiltIn" in match_family(built_in).reason
    hv = fam("Cabinet", "IfcElectricAppliance", properties={"Pset_ElectricalDeviceCommon.RatedVoltage": 11000.0})
    assert match_family(hv).danger >= 0.85


# ------------------------------------------------------------------ context
def test_context_raises_and_sets_with_the_reason_citing_it():
    fams = [fam("Angle Grinder"), fam("Forklift"), fam("Forklift Zone"), fam("Chair"), fam("Loading Zone")]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        d = {x.family: x for x in assess(fams, context="grinder in use; forklift zone active 8–12; area closed")}
    assert d["Angle Grinder"].danger == 1.0 and "context 'grinder in use'" in d["Angle Grinder"].reason
    assert d["Forklift"].danger == 1.0 and "window 8–12" in d["Forklift"].reason
    assert d["Loading Zone"].danger == 1.0 and "area closed" in d["Loading Zone"].reason
    assert d["Chair"].danger == 0.5 and "context" not in d["Chair"].reason
    assert d["Angle Grinder"].low <= d["Angle Grinder"].danger <= d["Angle Grinder"].high


def test_context_never_lowers_and_unmatched_clauses_warn():
    assert parse_context("grinder not in use; forklift switched off") == []
    (g,) = assess([fam("Grinder")], context="grinder not in use")
    assert g.danger == 0.9
    with pytest.warns(AssessorWarning, match="named no family"):
        assess([fam("Chair")], context="crane operating")
    # an LLM-free run without context is unchanged
    assert assess([fam("Grinder")])[0].danger == 0.9


# ------------------------------------------------------------------ uncertainty
def test_interval_reflects_how_sure_the_match_was():
    d = {x.family: x for x in assess([fam("Grinder"), fam("Forklfit"), fam("X-1", "IfcWall"), fam("Qwxz")])}
    assert [d[k].evidence for k in ("Grinder", "Forklfit", "X-1", "Qwxz")] == ["exact", "fuzzy", "class", "unknown"]
    widths = [d[k].high - d[k].low for k in ("Grinder", "Forklfit", "Qwxz")]
    assert widths == sorted(widths) and widths[0] < widths[-1]
    for x in d.values():
        assert x.low <= x.danger <= x.high
    assert (d["Qwxz"].low, d["Qwxz"].high) == (0.2, 0.8)


def test_pipeline_interval_is_shifted_by_a_floor_and_clamped():
    assert _interval(Rating(0.3, "r", low=0.25, high=0.35, evidence="llm"), 0.8) == pytest.approx((0.75, 0.85, "llm"))
    assert _interval(Rating(0.95, "r", low=0.9, high=1.0), 0.95)[:2] == (0.9, 1.0)
    assert _interval(Rating(0.5, "r"), 0.5) == (None, None, None)
    low, high, _ = _interval(Rating(0.5, "r", low=0.6, high=0.7), 0.5)  # an interval not around the value
    assert low <= 0.5 <= high


# ------------------------------------------------------------------ the benchmark
def test_benchmark_targets(bench):
    assert len(bench) >= 400
    styles = {r.style for r in bench}
    assert {"revit", "archicad", "ifc", "de", "fr", "es", "it", "abbr", "misspell", "site", "lab", "hospital",
            "warehouse", "office"} <= styles
    assert all(r.justification for r in bench)
    s = score(bench)
    assert s["pairs"]["high>low"] >= 0.98
    assert s["pairs"]["high>medium"] >= 0.90 and s["pairs"]["medium>low"] >= 0.90
    assert s["high_below_0.6"] == []
    assert s["low_with_floor"] == []


def test_assess_benchmark_cli(capsys, tmp_path):
    assert main(["assess", "--benchmark"]) == 0
    out = capsys.readouterr().out
    assert "pairwise ordering" in out and "median per tier" in out and "time per 200 families" in out
    bad = tmp_path / "b.csv"
    bad.write_text("name,tier\nChair,dangerous\n", encoding="utf-8")
    assert main(["assess", "--benchmark", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "tier 'dangerous'" in err
    assert main(["assess"]) == 2
    assert capsys.readouterr().err.count("\n") == 1


def test_assess_cli_reads_context_with_the_rules(capsys):
    from pathlib import Path

    import bimnav

    corridor = Path(bimnav.__file__).parent / "examples" / "corridor.json"
    assert main(["assess", str(corridor), "--context", "grinder in use; crane operating", "--json"]) == 0
    cap = capsys.readouterr()
    rows = {r["family"]: r for r in __import__("json").loads(cap.out)}
    assert rows["Grinder"]["danger"] == 1.0 and "context 'grinder in use'" in rows["Grinder"]["reason"]
    assert rows["Grinder"]["low"] <= 1.0 == rows["Grinder"]["high"] and rows["Grinder"]["evidence"] == "exact"
    assert rows["Chair-Breuer"]["danger"] == 0.5
    assert "'crane operating' named no family" in cap.err
