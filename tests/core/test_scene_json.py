import json
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon

import bimnav
from bimnav.errors import InputError
from bimnav.floorplan import floorplan
from bimnav.geometry.rasterize import rasterize
from bimnav.io.scene_json import parse_scene, scene_json_schema

SCHEMA = Path(bimnav.__file__).parent / "schemas" / "scene.schema.json"
CORRIDOR = Path(bimnav.__file__).parent / "examples" / "corridor.json"


def floor(points=((0, 0), (10, 0), (10, 4), (0, 4))):
    return [{"points": [list(p) for p in points]}]


def test_shipped_schema_matches_the_model():
    assert json.loads(SCHEMA.read_text()) == scene_json_schema()


@pytest.mark.parametrize("geom", [
    Polygon([(0.3, 0.2), (4.7, 0.9), (3.1, 3.8), (0.6, 2.9)]),
    Point(5.0, 2.0).buffer(1.3),
    Polygon([(1, 1), (9, 1), (9, 3), (1, 3)], [[(2, 1.5), (8, 1.5), (8, 2.5), (2, 2.5)]]),
])
@pytest.mark.parametrize("res", [0.02, 0.05, 0.1])
def test_rasterised_area_matches_shapely_area(geom, res):
    mask = rasterize(geom, (-1.0, -1.0), (int(7 / res), int(12 / res)), res)
    cell_area = mask.sum() * res * res
    # centre sampling: the error is bounded by the boundary length times half a cell
    assert abs(cell_area - geom.area) <= geom.length * res * 0.5 + 1e-9


def test_obstacles_rasterise_conservatively_and_keep_their_labels():
    scene = parse_scene({
        "floor": floor(),
        "obstacles": [{"family": "Leg", "shape": "circle", "center": [5, 2], "radius": 0.02}],
    })
    g = floorplan(scene, resolution=0.05)
    cells = g.labels == 1
    assert cells.any(), "a 4 cm table leg must not vanish between cell centres"
    assert not g.walkable[cells].any()
    assert g.objects[1].family == "Leg"
    # floor area is the polygon's area (cell-centre sampling of an aligned box is exact)
    assert (g.walkable | cells).sum() * 0.05 ** 2 == pytest.approx(40.0, rel=1e-6)


def test_doors_are_passable_and_closed_doors_block():
    data = {
        "floor": [{"points": [[0, 0], [4, 0], [4, 2], [0, 2]]}, {"points": [[4.2, 0], [8, 0], [8, 2], [4.2, 2]]}],
        "doors": [{"name": "D1", "shape": "rectangle", "center": [4.1, 1.0], "size": [0.2, 0.9]}],
    }
    g = floorplan(parse_scene(data), resolution=0.05)
    door = g.labels == 2
    assert door.any() and g.walkable[door].all()
    data["doors"][0]["state"] = "closed"
    g2 = floorplan(parse_scene(data), resolution=0.05)
    assert not g2.walkable[g2.labels == 2].any()
    g3 = floorplan(parse_scene({**data, "doors": [{**data["doors"][0], "state": "open"}]}), resolution=0.05,
                   door_states={"D1": "closed"})
    assert not g3.walkable[g3.labels == 2].any()


def test_height_band_ignores_objects_above_the_robot():
    data = {"floor": floor(), "obstacles": [
        {"family": "Shelf", "shape": "rectangle", "center": [5, 2], "size": [1, 1], "z": [1.5, 2.0]}]}
    assert not (floorplan(parse_scene(data), band=bimnav.Band(height=1.0)).labels == 1).any()
    assert (floorplan(parse_scene(data), band=bimnav.Band(height=1.8)).labels == 1).any()


@pytest.mark.parametrize("data, message", [
    ({}, "floor"),
    ({"floor": []}, "floor"),
    ({"floor": [{"points": [[0, 0], [1, 0]]}]}, "points"),
    ({"floor": [{"points": [[0, 0], [4, 4], [4, 0], [0, 4]]}]}, "self-intersecting"),
    ({"floor": [{"points": [[0, 0], ["a", 0], [1, 1]]}]}, "points"),
    ({"floor": [{"points": [[0, 0], [1e9, 0], [1, 1]]}]}, "less than or equal"),
    ({"floor": floor(), "obstacles": [{"shape": "circle", "center": [1, 1], "radius": 1}]}, "family"),
    ({"floor": floor(), "obstacles": [{"family": "x", "shape": "circle", "center": [1, 1], "radius": -1}]}, "radius"),
    ({"floor": floor(), "obstacles": [{"family": "x", "shape": "hexagon"}]}, "shape"),
    ({"floor": floor(), "obstacles": [{"family": "x", "shape": "circle", "center": [1, 1], "radius": 1, "danger": 3}]}, "danger"),
    ({"floor": floor(), "colour": "red"}, "colour"),
])
def test_bad_scenes_name_the_problem(data, message):
    with pytest.raises(InputError, match=message):
        parse_scene(data)


def test_nan_and_bad_json_files(tmp_path):
    p = tmp_path / "s.json"
    p.write_text('{"floor": [{"points": [[0, 0], [NaN, 0], [1, 1]]}]}')
    with pytest.raises(InputError, match="NaN"):
        bimnav.load(p)
    p.write_text('{"floor": [')
    with pytest.raises(InputError, match="not valid JSON"):
        bimnav.load(p)
    p.write_text("")
    with pytest.raises(InputError, match="empty"):
        bimnav.load(p)


def test_bundled_corridor_loads_with_identity():
    scene = bimnav.load(CORRIDOR)
    fams = {f.key: f for f in scene.families()}
    assert fams["Grinder"].ifc_class == "IfcBuildingElementProxy"
    assert "abrasive" in fams["Grinder"].descriptions[0]
    g = floorplan(scene)
    assert g.storey == "Level 1"
    assert np.isclose(shapely.area(scene.objects[0].footprint), 10 * 2.5 + 2.5 * 6.5)
