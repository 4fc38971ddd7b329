"""Floor plans of the real IFC models at robot height, checked against what the pictures show.

Connectivity is tested the way a planner sees the map: the walkable mask inflated by a
0.15 m robot radius (bimnav.floorplan.configuration_space), then 8-connected components (scipy.ndimage).
A room's component is the largest free component inside its IfcSpace footprint.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import ndimage

from bimnav.cli import main
from bimnav.errors import InputError, StoreyError
from bimnav.floorplan import clearance_map, configuration_space
from bimnav.floorplan.build import Band, floorplan
from bimnav.geometry.rasterize import rasterize
from bimnav.geometry.section import plan_footprint
from bimnav.io.ifc import load_ifc

ROBOT_RADIUS = 0.15



def room_components(scene, grid, radius: float = ROBOT_RADIUS) -> dict[str, int | None]:
    """Space name -> id of the free (inflated, 8-connected) component that fills most of it."""
    free = configuration_space(clearance_map(grid.walkable, grid.resolution), radius, grid.walkable)
    components, _ = ndimage.label(free, structure=np.ones((3, 3), bool))
    out = {}
    for o in scene.on_storey(grid.storey):
        if o.role == "space":
            inside = rasterize(plan_footprint(o.mesh), grid.origin, grid.shape, grid.resolution) & free
            ids, counts = np.unique(components[inside], return_counts=True)
            out[o.name] = int(ids[np.argmax(counts)]) if len(ids) else None
    return out


def door(scene, name_or_id: str):
    return next(o for o in scene.objects if o.role == "door" and name_or_id in (o.name, o.global_id))


DEFAULT_STOREY = {"fzk": "Erdgeschoss", "duplex": "Level 1", "samplehouse": "Ground Floor", "3rooms": "My Storey"}


@pytest.mark.parametrize("key", sorted(DEFAULT_STOREY))
def test_default_storey_is_the_lowest_with_walkable_space(scenes, key):
    grid = floorplan(scenes(key))
    assert grid.storey == DEFAULT_STOREY[key]  # duplex: T/FDN (-1.25 m) has only foundation walls
    assert grid.metadata["band"] == pytest.approx([grid.metadata["floor_z"] + 0.05, grid.metadata["floor_z"] + 1.0])


ONE_HOME = {
    "fzk": {"1", "2", "3", "4", "5", "6"},  # Flur, Buero, Bad, Schlafzimmer, Wohnen, Küche
    "samplehouse": {"1 - Living room", "2 - Bedroom", "3 - Entrance hall"},
    "3rooms": {"Empfang", "Wohnen", "Bad", "Kitchen"},
}


@pytest.mark.parametrize("key", sorted(ONE_HOME))
@pytest.mark.parametrize("resolution", [0.05, 0.1])
def test_ground_floor_rooms_connect_through_their_doors(scenes, key, resolution):
    scene = scenes(key)
    rooms = room_components(scene, floorplan(scene, resolution=resolution))
    assert set(rooms) == ONE_HOME[key]
    assert None not in rooms.values() and len(set(rooms.values())) == 1


def test_duplex_flats_are_two_separate_homes(scenes):
    scene = scenes("duplex")
    rooms = room_components(scene, floorplan(scene))
    flat_a = {rooms[n] for n in ("A101", "A102", "A103", "A104")}
    flat_b = {rooms[n] for n in ("B101", "B102", "B103", "B104")}
    assert len(flat_a) == 1 and len(flat_b) == 1 and flat_a != flat_b and None not in flat_a | flat_b
    # A105 "Stair" and B105 hold the stair flights: not floor for a ground robot
    assert rooms["A105"] is None and rooms["B105"] is None


@pytest.mark.parametrize("key", sorted(DEFAULT_STOREY))
def test_every_ground_floor_door_is_passable(scenes, key):
    scene = scenes(key)
    grid = floorplan(scene)
    free = configuration_space(clearance_map(grid.walkable, grid.resolution), ROBOT_RADIUS, grid.walkable)
    doors = [o for o in scene.on_storey(grid.storey) if o.role == "door"]
    assert doors and sorted(grid.metadata["open_door_ids"]) == sorted(o.id for o in doors)
    for d in doors:
        cells = grid.labels == d.id
        assert cells.any() and grid.walkable[cells].all(), d.name
        assert free[cells].any(), f"a {2 * ROBOT_RADIUS} m robot cannot pass {d.name}"


CLOSING = [
    ("fzk", "Innentuer-1", "4"),  # Schlafzimmer
    ("fzk", "Innentuer-2", "3"),  # Bad
    ("fzk", "Innentuer-3", "2"),  # Buero
    ("samplehouse", "3cUkl32yn9qRSPvBJVyWax", "2 - Bedroom"),  # by GlobalId
    ("samplehouse", "Doors_IntSgl:810x2110mm:285959", "3 - Entrance hall"),  # by name
    ("duplex", "1hOSvn6df7F8_7GcBWlS8Z", "A104"),  # bathroom of flat A
    ("3rooms", "3GPs3OQ011pP1gZw3ZJpE_", "Bad"),
]


@pytest.mark.parametrize("key, which, room", CLOSING)
def test_a_closed_door_cuts_its_room_off(scenes, key, which, room):
    scene = scenes(key)
    closed = floorplan(scene, door_states={which: "closed"})
    rooms = room_components(scene, closed)
    others = {v for k, v in rooms.items() if k != room and v is not None}
    assert rooms[room] is not None and rooms[room] not in others
    d = door(scene, which)
    assert closed.metadata["closed_door_ids"] == [d.id] and d.id in closed.metadata["blocking_ids"]
    assert not closed.walkable[closed.labels == d.id].any()


def test_door_states_by_family_and_star(scenes):
    scene = scenes("3rooms")
    all_closed = room_components(scene, floorplan(scene, door_states={"*": "closed"}))
    assert len(set(all_closed.values())) == 4  # every room on its own
    interior = floorplan(scene, door_states={"Innentuer": "closed"})  # the family of the three inner doors
    assert len(interior.metadata["closed_door_ids"]) == 3
    with pytest.raises(InputError, match="no door matches"):
        floorplan(scene, door_states={"Front door": "closed"})
    with pytest.raises(InputError, match="'open' or 'closed'"):
        floorplan(scene, door_states={"*": "ajar"})


def test_furniture_blocks_where_the_model_has_it(scenes):
    scene = scenes("samplehouse")
    grid = floorplan(scene)
    for xy, family in [((5.2, 1.8), "Furniture_Bed_1:1525x2007x355mm-Queen"),
                       ((0.7, 4.1), "Furniture_Piano:1370x600x1170mm"),
                       ((-4.6, 3.85), "Furniture_Couch_Viper:2290x950x340mm"),
                       ((-5.3, 0.4), "Furniture_Table_Dining_w-Chairs_Rectangular:2000x1000x750mm_w-6_Seats")]:
        rc = grid.cell_of(xy)
        assert not grid.walkable[rc] and grid.object_at(rc).family == family
    furniture = {o.id for o in scene.objects if o.ifc_class == "IfcFurniture"}
    assert furniture <= set(grid.metadata["blocking_ids"])  # all 14 pieces stand inside the band

    duplex = scenes("duplex")
    grid = floorplan(duplex)
    pieces = [o for o in duplex.objects if o.ifc_class == "IfcFurnishingElement" and o.storey == "Level 1"]
    low = {o.id for o in pieces if o.mesh.z_range[0] < 1.0}
    high = {o.id for o in pieces if o.mesh.z_range[0] >= 1.0}  # wall cabinets at 1.4..2.0 m
    assert len(low) == 33 and len(high) == 8
    assert low <= set(grid.metadata["blocking_ids"]) and not high & set(grid.metadata["blocking_ids"])

    rooms = scenes("3rooms")
    grid = floorplan(rooms)
    blocking = set(grid.metadata["blocking_ids"])
    assert {o.id for o in rooms.objects if o.ifc_class in ("IfcFurniture", "IfcSpaceHeater")} <= blocking
    man = next(o for o in rooms.objects if o.ifc_class == "IfcBuildingElementProxy")
    assert man.id in blocking  # no storey (contained in the building), but standing in the band
    assert not any(rooms.objects[i].ifc_class == "IfcAirTerminal" for i in blocking)  # at the ceiling


def test_low_robot_drives_under_the_dining_table(scenes):
    scene = scenes("samplehouse")
    table = next(o for o in scene.objects if o.name.startswith("Furniture_Table_Dining"))
    tall = floorplan(scene, band=Band(height=1.0))
    low = floorplan(scene, band=Band(height=0.5))
    under = tall.cell_of((-5.3, 0.15))
    assert not tall.walkable[under] and low.walkable[low.cell_of((-5.3, 0.15))]
    tall_cells = int((tall.labels == table.id).sum())
    low_cells = int((low.labels == table.id).sum())
    assert 0 < low_cells < 0.25 * tall_cells  # legs and stretcher only


def test_windows_never_open_a_passage(scenes):
    for key in DEFAULT_STOREY:
        scene = scenes(key)
        grid = floorplan(scene)
        for o in scene.on_storey(grid.storey):
            if o.role == "window":
                assert not grid.walkable[grid.labels == o.id].any()
        assert not set(grid.metadata["window_ids"]) & set(grid.metadata["open_door_ids"])


def test_stairs_are_marked_obstacles(scenes):
    for key, flights in (("fzk", 1), ("duplex", 2)):
        scene = scenes(key)
        grid = floorplan(scene)
        stairs = set(grid.metadata["stair_ids"])
        assert len({o.id for o in scene.objects if o.ifc_class in ("IfcStair", "IfcStairFlight")} & stairs) == flights
        for i in stairs:
            assert "stair" in scene.objects[i].tags
            assert not grid.walkable[grid.labels == i].any()
    # the duplex handrails (1.04..4.0 m) are parts of the stairs but above a 1 m robot
    duplex = scenes("duplex")
    handrails = {o.id for o in duplex.objects if o.name.startswith("Railing:900mm Handrail Only")}
    assert len(handrails) == 2 and not handrails & set(floorplan(duplex).metadata["stair_ids"])


def test_3rooms_without_storey_elevation_takes_the_floor_from_geometry(scenes):
    scene = scenes("3rooms")
    assert scene.storeys[0].elevation_m is None
    grid = floorplan(scene, storey="My Storey")
    assert grid.metadata["floor_z"] == pytest.approx(0.0, abs=1e-6)  # spaces start at z = 0
    assert grid.walkable.sum() * grid.resolution**2 > 80  # 101.6 m² of spaces minus walls and furniture


def test_gallery_floor_stops_at_the_stair_well(scenes):
    scene = scenes("fzk")
    grid = floorplan(scene, storey="Dachgeschoss")
    assert grid.metadata["floor_z"] == pytest.approx(2.7)
    assert grid.metadata["floor_area_from"] == "spaces on slabs"
    assert not grid.walkable[grid.cell_of((9.5, 2.5))]  # the void over the spiral stair
    assert grid.walkable[grid.cell_of((3.0, 5.0))]
    by_elevation = floorplan(scene, storey=2.7)
    assert by_elevation.storey == "Dachgeschoss"
    with pytest.raises(StoreyError, match="no storey named"):
        floorplan(scene, storey="Keller")


def test_millimetre_model_gives_a_grid_in_metres(scenes):
    scene = scenes("samplehouse")
    grid = floorplan(scene, resolution=0.05)
    x0, x1, y0, y1 = grid.extent
    # spaces span x -7.75..6.1 m and y -1.45..4.45 m; the grid adds a 0.25 m margin
    assert (x0, x1, y0, y1) == pytest.approx((-8.0, 6.4, -1.7, 4.7), abs=0.06)
    spaces = [o for o in scene.on_storey("Ground Floor") if o.role == "space"]
    quantity = sum(o.properties["BaseQuantities.NetFloorArea"] for o in spaces)  # m², as the model states
    plan = sum(plan_footprint(o.mesh).area for o in spaces)
    assert plan == pytest.approx(quantity, rel=0.01)


def test_second_floor_plan_reuses_the_cut_footprints(shared_ifc, tmp_path, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path))
    from bimnav.geometry import section

    calls = []
    real = section.band_footprint
    monkeypatch.setattr(section, "band_footprint", lambda *a: calls.append(1) or real(*a))
    scene = load_ifc(shared_ifc["3rooms"], progress=False)
    first = floorplan(scene)
    cut = len(calls)
    assert cut > 20 and list((tmp_path / "footprints").glob("*.npz"))
    second = floorplan(scene)
    assert len(calls) == cut  # nothing cut again
    np.testing.assert_array_equal(first.walkable, second.walkable)
    np.testing.assert_array_equal(first.labels, second.labels)
    floorplan(scene, band=Band(height=0.5))  # another band is another entry
    assert len(calls) > cut
    uncached = load_ifc(shared_ifc["3rooms"], progress=False, cache=False)
    before = len(calls)
    np.testing.assert_array_equal(floorplan(uncached, cache=False).walkable, first.walkable)
    assert len(calls) > before  # cache=False is an explicit argument of the floor plan too


def test_unsupported_storey_with_nothing_to_walk_on(scenes):
    with pytest.raises(StoreyError, match="no walkable area"):
        floorplan(scenes("duplex"), storey="T/FDN")


def test_cli_floorplan_writes_picture_grid_and_objects(shared_ifc, tmp_path, capsys, scenes):
    out = tmp_path / "fp"
    assert main(["floorplan", str(shared_ifc["samplehouse"]), "--out", str(out), "--quiet",
                 "--door", "Doors_IntSgl:810x2110mm:285996=closed"]) == 0
    stdout = capsys.readouterr().out
    assert "storey 'Ground Floor'" in stdout and "lowest storey" in stdout
    assert (out / "floorplan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with np.load(out / "floorplan.npz") as data:
        walkable, labels = data["walkable"], data["labels"]
        assert float(data["resolution"]) == 0.05 and data["origin"].shape == (2,)
    reference = floorplan(scenes("samplehouse"), door_states={"Doors_IntSgl:810x2110mm:285996": "closed"})
    np.testing.assert_array_equal(walkable, reference.walkable)
    np.testing.assert_array_equal(labels, reference.labels)
    document = json.loads((out / "objects.json").read_text(encoding="utf-8"))
    table = document["objects"]
    assert len(table) == len(scenes("samplehouse").objects)
    audit = document["audit"]
    assert audit["passage"] == {"IfcDoor": 2} and audit["block"]["IfcFurniture"] == 14
    assert "blocks: " in stdout and "passages: 2 IfcDoor" in stdout
    keys = {"id", "global_id", "ifc_class", "family", "name", "description", "storey", "role"}
    assert all(keys <= set(row) for row in table)
    states = {row["name"]: row["state"] for row in table if row["role"] == "door"}
    assert states["Doors_IntSgl:810x2110mm:285996"] == "closed" and list(states.values()).count("open") == 2
    assert not list(out.glob("*.part")) and [p.name for p in out.glob(".*")] == [".bimnav-files.json"]


def test_cli_storeys_json(shared_ifc, capsys):
    assert main(["storeys", str(shared_ifc["duplex"]), "--json", "--quiet"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [(r["name"], r["elevation_m"]) for r in rows] == [
        ("T/FDN", -1.25), ("Level 1", 0.0), ("Level 2", 3.1), ("Roof", 6.0)]
    level1 = rows[1]
    assert (level1["spaces"], level1["doors"], level1["default"]) == (10, 6, True)
    assert [r["default"] for r in rows].count(True) == 1
    assert main(["storeys", str(shared_ifc["3rooms"]), "--json", "--quiet"]) == 0
    (only,) = json.loads(capsys.readouterr().out)
    assert only["elevation_m"] is None and only["floor_z_m"] == 0.0 and only["spaces"] == 4
