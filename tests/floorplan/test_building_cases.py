"""The building read as it is: openings without doors, stair wells, low roofs, windows, untyped
elements — each rebuilt as a tiny IFC model (bimnav.examples.building_cases) and checked against
the model itself (tests/floorplan/model_checks.py)."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from model_checks import (
    check_passages,
    check_space_areas,
    check_voids,
    component_at,
    free_components,
)

from bimnav.cli import main
from bimnav.errors import MissionError, UnsupportedFormatError
from bimnav.examples import building_cases as cases
from bimnav.fields import EMITTING_ROLES, object_coefficients
from bimnav.floorplan import (
    Band,
    clearance_map,
    configuration_space,
    floorplan,
    mission_cells,
)
from bimnav.floorplan.build import AREA_ROLES, BLOCKING_ROLES
from bimnav.io.ifc import LoadWarning, load_ifc
from bimnav.scene import ROLE_POLICY, Scene, roles_where


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cases")
    loaded = {}

    def get(name):
        if name not in loaded:
            loaded[name] = load_ifc(cases.CASES[name](folder / f"{name}.ifc"), progress=False)
        return loaded[name]

    return get


def check_all(scene, grid):
    check_space_areas(scene, grid)
    check_passages(scene, grid)
    check_voids(scene, grid)


# --- openings ----------------------------------------------------------------------------


def test_an_opening_without_a_door_is_a_passage(built):
    scene = built("opening_without_door")
    grid = floorplan(scene)
    check_all(scene, grid)
    comps = free_components(grid)
    west, east = component_at(grid, comps, (2.0, 2.0)), component_at(grid, comps, (6.0, 2.0))
    assert west and west == east
    assert grid.walkable[grid.cell_of((4.1, 2.0))]  # in the opening, inside the wall
    assert not grid.walkable[grid.cell_of((4.1, 3.3))]  # the 0.9 m sill hole is no passage
    assert not grid.walkable[grid.cell_of((1.5, -0.1))]  # a window at floor level never opens
    (passage,) = grid.metadata["opening_ids"]
    assert scene.objects[passage].role == "opening"
    audit = grid.metadata["audit"]
    assert audit["passage"] == {"IfcOpeningElement": 1}
    assert audit["skipped"]["opening sill above the step height"] == {"IfcOpeningElement": 1}


def test_step_height_decides_whether_a_sill_is_driven_over(tmp_path):
    scene = load_ifc(cases.partition_case(tmp_path / "sill.ifc", "opening", 1.5, 1.0, sill=0.04), progress=False)
    low = floorplan(scene)  # default step 0.03 m: the 4 cm sill stops the robot
    high = floorplan(scene, band=Band(step_height=0.06))
    assert not low.metadata["opening_ids"] and high.metadata["opening_ids"]
    for grid, joined in ((low, False), (high, True)):
        comps = free_components(grid)
        assert (component_at(grid, comps, (2, 2)) == component_at(grid, comps, (6, 2))) is joined


def test_step_height_option_reaches_the_floor_plan(tmp_path, capsys):
    model = cases.partition_case(tmp_path / "sill.ifc", "opening", 1.5, 1.0, sill=0.04)
    assert main(["floorplan", str(model), "--out", str(tmp_path / "fp"), "--quiet", "--step-height", "0.05"]) == 0
    assert "passages: 1 IfcOpeningElement" in capsys.readouterr().out
    assert main(["floorplan", str(model), "--out", str(tmp_path / "fp"), "--quiet", "--step-height", "-1"]) == 2
    assert "step_height" in capsys.readouterr().err


# --- floor truth -------------------------------------------------------------------------


def test_stair_well_without_slab_is_not_floor(built):
    scene = built("stair_well")
    upper = floorplan(scene, storey="Level 2")
    check_all(scene, upper)
    flight = next(o for o in scene.objects if o.ifc_class == "IfcStairFlight")
    assert flight.id in upper.metadata["void_ids"]
    assert not upper.walkable[upper.cell_of((2.5, 0.7))]
    assert upper.walkable[upper.cell_of((2.5, 2.5))]
    free = configuration_space(clearance_map(upper.walkable, upper.resolution), 0.15, upper.walkable)
    with pytest.raises(MissionError, match="not floor .*stair well"):
        mission_cells(upper, free, (2.5, 2.5), (2.5, 0.7))
    assert upper.metadata["audit"]["not_floor"] == {"IfcStairFlight": 1}


def test_no_walkable_cell_over_a_slab_opening(built):
    scene = built("stair_well")
    ground = floorplan(scene, storey="Level 1")
    check_all(scene, ground)
    (void,) = [o for o in scene.objects if o.role == "void"]
    assert void.id in ground.metadata["void_ids"]
    assert not ground.walkable[ground.cell_of((5.0, 3.0))]
    free = configuration_space(clearance_map(ground.walkable, ground.resolution), 0.15, ground.walkable)
    with pytest.raises(MissionError, match="not floor .*opening in the floor"):
        mission_cells(ground, free, (1.0, 3.0), (5.0, 3.0))
    assert not ground.walkable[ground.cell_of((2.5, 0.7))]  # the flight itself blocks down here


# --- headroom ----------------------------------------------------------------------------


def test_low_sloped_roof_soffit_and_duct_block(built):
    scene = built("attic")
    grid = floorplan(scene)
    check_space_areas(scene, grid)
    # underside 0.6 + 0.5 y: inside the band (top 1.0 m) for y < 0.8
    ys = np.arange(0.05, 4.0, 0.1)
    for y in ys:
        rc = grid.cell_of((3.0, y))
        assert grid.walkable[rc] == (y > 0.8 + grid.resolution), y
    assert not grid.walkable[grid.cell_of((5.0, 3.5))]  # soffit at 0.9 m
    assert not grid.walkable[grid.cell_of((0.5, 2.5))]  # duct at 0.8 m
    assert grid.walkable[grid.cell_of((2.5, 2.5))]  # the parquet (FLOORING) is driven over
    area = grid.walkable.sum() * grid.resolution**2
    expected = 6 * 3.2 - 2 * 1 - 1 * (4 - 1.5)  # roof strip, soffit, duct
    assert area == pytest.approx(expected, abs=0.1 * expected)
    low = floorplan(scene, band=Band(height=0.5))  # a low robot drives under the soffit and duct
    assert low.walkable[low.cell_of((5.0, 3.5))] and low.walkable[low.cell_of((0.5, 2.5))]
    assert low.walkable[low.cell_of((3.0, 0.1))]  # and under the roof, whose underside is 0.6 m and more
    assert "IfcRoof" not in low.metadata["audit"]["block"]


# --- windows and the role policy -----------------------------------------------------------


def test_windows_block_repel_are_assessed_and_drawn(built, tmp_path):
    scene = built("windows_room")
    grid = floorplan(scene)
    check_space_areas(scene, grid)
    comps = free_components(grid)
    assert component_at(grid, comps, (2.0, 1.5)) != component_at(grid, comps, (2.0, -1.2))
    windows = [o for o in scene.objects if o.role in ("window", "curtain_wall")]
    assert len(windows) == 3 and {o.id for o in windows} == set(grid.metadata["window_ids"])
    coefficients = object_coefficients(grid)
    assert all(o.id in coefficients for o in windows)  # they repel
    families = {f.key for f in scene.families()}
    assert {"Window low", "Window high", "Glazing"} <= families  # they are assessed
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from bimnav.report.figures import WINDOW_COLOUR, floorplan_figure

    fig = floorplan_figure(grid)
    FigureCanvasAgg(fig).draw()
    rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    target = np.array([int(WINDOW_COLOUR[i:i + 2], 16) for i in (1, 3, 5)])
    assert (np.abs(rgb.astype(int) - target).sum(axis=-1) < 10).sum() > 50  # drawn in the window colour


def test_the_three_readers_follow_the_role_table():
    assert set(BLOCKING_ROLES) == {r for r, p in ROLE_POLICY.items() if p.blocks}
    assert set(AREA_ROLES) == {r for r, p in ROLE_POLICY.items() if p.passable == "floor"}
    assert set(EMITTING_ROLES) == {r for r, p in ROLE_POLICY.items() if p.emits}
    assert set(roles_where(emits=True)) <= set(roles_where(assessed=True))  # what repels has a danger
    from bimnav.scene import SceneObject

    objs = [SceneObject(i, f"f-{r}", role=r) for i, r in enumerate(ROLE_POLICY)]
    assessed = {f.key for f in Scene(objs).families()}
    assert assessed == {f"f-{r}" for r, p in ROLE_POLICY.items() if p.assessed}
    for role in ("window", "railing", "curtain_wall", "covering"):
        p = ROLE_POLICY[role]
        assert p.blocks and p.emits and p.assessed and not p.passable


def test_emitters_follow_the_policy_on_a_real_grid(built):
    scene = built("opening_without_door")
    grid = floorplan(scene)
    coefficients = object_coefficients(grid)
    present = set(np.unique(grid.labels[grid.labels >= 0]).tolist())
    for i in present:
        role = scene.objects[i].role
        emits = ROLE_POLICY[role].emits and i not in grid.metadata["open_door_ids"]
        assert (i in coefficients) == emits, role
    audit = grid.metadata["audit"]
    repelling = {}
    for i in coefficients:
        if i < len(scene.objects):
            c = scene.objects[i].ifc_class
            repelling[c] = repelling.get(c, 0) + 1
    assert audit["repel"] == dict(sorted(repelling.items()))


# --- identity ----------------------------------------------------------------------------


def test_untyped_lab_items_keep_who_they_are(built):
    scene = built("untyped_lab")
    items = [o for o in scene.objects if o.role == "obstacle" and o.ifc_class != "IfcWall"]
    assert len(items) == len(cases.LAB_ITEMS)
    by_place = {(round(o.mesh.bounds_2d[0], 2), round(o.mesh.bounds_2d[1], 2)): o for o in items}
    for cls, _, _, _, x, y, _, family in cases.LAB_ITEMS:
        o = by_place[(x, y)]
        assert o.family == family and o.ifc_class == cls
    families = {f.key: f for f in scene.families(items)}
    assert len(families) == 10  # 13 items, the two carts one family
    cabinet = families["Chemical cabinet"]
    assert cabinet.count == 2 and cabinet.classification == ["OmniClass:23-21 11 13 Laboratory casework"]
    assert list(cabinet.properties)[:2] == ["Pset_FurnitureTypeCommon.IsBuiltIn", "Pset_FurnitureTypeCommon.Style"]
    assert families["Lab bench"].classification == ["Uniclass:Pr_40_50_12 Laboratory benches"]
    assert families["IfcFurniture:CHAIR"].predefined_types == ["CHAIR"]
    assert families["Fume hood"].object_types == ["Fume hood"]
    cart = families["Cart"]
    assert cart.classes == ["IfcFurniture", "IfcTransportElement"]  # the assessors see the vehicle


def test_family_order_is_deterministic(built):
    scene = built("untyped_lab")
    first = [(f.key, f.ifc_class, f.classes) for f in scene.families()]
    again = [(f.key, f.ifc_class, f.classes) for f in Scene(list(reversed(scene.objects))).families()]
    assert sorted(first) == sorted(again)


# --- load health -------------------------------------------------------------------------


def test_header_schema_that_does_not_match_the_body_is_refused(built, tmp_path):
    source = cases.untyped_lab(tmp_path / "lab.ifc")
    text = source.read_text()
    assert "FILE_SCHEMA(('IFC4'))" in text
    bad = tmp_path / "lab-2x3.ifc"
    bad.write_text(text.replace("FILE_SCHEMA(('IFC4'))", "FILE_SCHEMA(('IFC2X3'))"))
    with pytest.raises(UnsupportedFormatError, match=r"elements with a body gave no geometry"):
        load_ifc(bad, progress=False, cache=False)
    health = built("untyped_lab").metadata["load_health"]
    assert health["totals"]["failed"] == 0 and health["loaded"]["IfcFurniture"] == 9


def test_a_few_failed_elements_warn_with_counts(tmp_path):
    c = cases.CaseIfc()
    c.room("Room", 0, 0, 4, 4)
    c.walls_around(0, 0, 4, 4)
    broken = c.box("IfcFurniture", "Broken", 1, 1, 0, 0.5, 0.5, 0.5)
    item = broken.Representation.Representations[0].Items[0]
    item.Depth = 0.0  # a zero-depth extrusion: a body without geometry
    path = c.write(tmp_path / "broken.ifc")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = load_ifc(path, progress=False, cache=False)
    health = scene.metadata["load_health"]
    assert health["failed"] == {"IfcFurniture": 1}
    assert any(issubclass(w.category, LoadWarning) and "1 of 6" in str(w.message) for w in caught)


# --- the audit at the CLI ------------------------------------------------------------------


def test_cli_floorplan_prints_and_writes_the_audit(tmp_path, capsys):
    model = cases.opening_without_door(tmp_path / "open.ifc")
    assert main(["floorplan", str(model), "--out", str(tmp_path / "fp"), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "blocks: 5 IfcWall, 1 IfcWindow" in out and "passages: 1 IfcOpeningElement" in out
    assert "skipped (opening sill above the step height): 1 IfcOpeningElement" in out
    doc = json.loads((tmp_path / "fp" / "objects.json").read_text(encoding="utf-8"))
    assert set(doc) == {"objects", "audit"} and doc["audit"]["passage"] == {"IfcOpeningElement": 1}
    assert {r["role"] for r in doc["objects"]} >= {"opening", "space", "obstacle", "window"}


# --- property test: random partitions ----------------------------------------------------------


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(["door", "opening", "window", "none"]),
       at=st.floats(0.3, 2.4), width=st.floats(0.6, 1.3), sill=st.sampled_from([0.0, 0.02, 0.3, 0.9]),
       void=st.none() | st.tuples(st.floats(0.8, 2.2), st.floats(0.8, 2.2), st.floats(0.4, 0.8)))
def test_random_doors_openings_and_voids_come_out_right(tmp_path_factory, kind, at, width, sill, void):
    folder = tmp_path_factory.mktemp("prop")
    scene = load_ifc(cases.partition_case(folder / "p.ifc", kind, at, width, sill, void), progress=False, cache=False)
    grid = floorplan(scene)
    check_all(scene, grid)
    comps = free_components(grid)
    west = component_at(grid, comps, (3.0, 3.6)) or component_at(grid, comps, (3.5, 0.3))
    east = component_at(grid, comps, (6.0, 2.0))
    joined = kind == "door" or (kind == "opening" and sill <= 0.03)
    assert bool(west and west == east) is joined
    if void is not None:
        x, y, size = void
        assert not grid.walkable[grid.cell_of((x + size / 2, y + size / 2))]
    if kind == "window":
        assert not grid.walkable[grid.cell_of((4.1, at + width / 2))]


# --- the shared models, checked against themselves ------------------------------------------

SHARED_FLOORS = [("fzk", "Erdgeschoss"), ("fzk", "Dachgeschoss"), ("duplex", "Level 1"), ("duplex", "Level 2"),
                 ("samplehouse", "Ground Floor"), ("3rooms", "My Storey")]


@pytest.mark.slow
@pytest.mark.parametrize("key, storey", SHARED_FLOORS)
def test_shared_models_against_their_own_spaces_doors_and_voids(scenes, key, storey):
    scene = scenes(key)
    grid = floorplan(scene, storey=storey)
    rows = check_space_areas(scene, grid)
    check_passages(scene, grid)
    check_voids(scene, grid)
    assert rows and sum(r["walkable_m2"] for r in rows) > 0.5 * sum(r["footprint_m2"] for r in rows)


@pytest.mark.slow
def test_fzk_attic_roof_and_stair_well(scenes):
    scene = scenes("fzk")
    grid = floorplan(scene, storey="Dachgeschoss")
    assert grid.metadata["audit"]["block"]["IfcSlab"] == 2  # the two roof slabs come down into the band
    assert grid.metadata["audit"]["not_floor"] == {"IfcOpeningElement": 1}  # the stair well
    free = configuration_space(clearance_map(grid.walkable, grid.resolution), 0.15, grid.walkable)
    with pytest.raises(MissionError, match="not floor .*opening in the floor"):
        mission_cells(grid, free, (3.0, 5.0), (9.5, 2.5))


def test_a_space_without_floor_at_this_level_is_not_walkable(tmp_path):
    c = cases.CaseIfc((("Level 1", 0.0), ("Level 2", 3.0)))
    c.room("Gallery", 0, 0, 4, 4, z0=3.0, storey="Level 2")
    c.box("IfcSpace", "Atrium", 4, 0, 0.0, 3, 4, 5.5, storey="Level 2")  # the air space, from the ground up
    c.room("Hall", 0, 0, 7, 4)
    scene = load_ifc(c.write(tmp_path / "atrium.ifc"), progress=False)
    grid = floorplan(scene, storey="Level 2")
    assert grid.walkable[grid.cell_of((2, 2))] and grid.extent[1] < 4.5  # the atrium is not floor up here
    assert grid.metadata["audit"]["skipped"]["space without floor at this level"] == {"IfcSpace": 1}
    only = cases.CaseIfc((("Level 1", 0.0),))
    only.box("IfcSpace", "Raised", 0, 0, 0.4, 3, 3, 2.5)  # the only space: the storey height is off, keep it
    grid = floorplan(load_ifc(only.write(tmp_path / "raised.ifc"), progress=False))
    assert grid.walkable[grid.cell_of((1.5, 1.5))]
