"""objects.geojson and path.geojson: polygons of the cells the planner saw, the path as a LineString."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, shape

import bimnav
from bimnav.export.geojson import cells_geometry
from bimnav.export.mission import export_floor, export_mission
from bimnav.grid import Grid


def test_cells_geometry_matches_the_cells(tmp_path):
    rng = np.random.default_rng(7)
    mask = rng.random((30, 40)) < 0.3
    grid = Grid(0.25, (-2.0, 1.0), np.ones(mask.shape, bool), np.full(mask.shape, -1))
    geom = cells_geometry(mask, grid)
    assert geom.is_valid
    assert geom.area == pytest.approx(mask.sum() * 0.25 ** 2)
    centres = grid.cell_to_world(np.argwhere(np.ones(mask.shape, bool)))
    inside = shapely.contains_xy(geom, centres[:, 0], centres[:, 1]).reshape(mask.shape)
    assert np.array_equal(inside, mask)


def test_objects_geojson_names_each_object_with_its_danger(tmp_path):
    doc = {"format": "bimnav-scene", "version": 1,
           "floor": [{"points": [[0, 0], [8, 0], [8, 4], [0, 4]]}],
           "obstacles": [
               {"family": "Grinder", "name": "g1", "ifc_class": "IfcBuildingElementProxy", "shape": "circle",
                "center": [2.0, 2.0], "radius": 0.4},
               {"family": "Crate", "name": "c1", "shape": "rectangle", "center": [6.0, 1.0], "size": [1.0, 0.5]}],
           "doors": [{"name": "D1", "shape": "rectangle", "center": [4.0, 3.9], "size": [0.9, 0.2]}]}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    grid = bimnav.floorplan(bimnav.load(path), resolution=0.05)
    rows = [{"family": "Grinder", "danger": 0.9, "reason": "cutting discs", "source": "rules"}]
    files = export_floor(tmp_path / "out", grid, {"Grinder": 0.9}, families=rows)
    fc = json.loads(files["objects_geojson"].read_text())
    assert fc["type"] == "FeatureCollection" and fc["bimnav_frame"]["units"] == "m"
    by_name = {f["properties"]["name"]: f for f in fc["features"]}
    assert set(by_name) == {"g1", "c1", "D1"}
    g1, c1, d1 = by_name["g1"], by_name["c1"], by_name["D1"]
    assert g1["properties"]["danger"] == 0.9 and g1["properties"]["reason"] == "cutting discs"
    assert g1["properties"]["ifc_class"] == "IfcBuildingElementProxy"
    assert c1["properties"]["danger"] == 0.5  # no assessed danger: the default coefficient
    assert d1["properties"]["danger"] is None and d1["properties"]["role"] == "door"  # open door: no field
    for f in (g1, c1):
        geom = shape(f["geometry"])
        assert geom.is_valid
        obj_id = f["properties"]["id"]
        assert f["properties"]["cells"] == int((grid.labels == obj_id).sum())
        assert geom.area == pytest.approx(f["properties"]["cells"] * 0.05 ** 2)
    assert shape(g1["geometry"]).contains(Point(2.0, 2.0))
    assert shape(g1["geometry"]).area == pytest.approx(np.pi * 0.4 ** 2, rel=0.25)  # cells touched by the disc
    assert shape(c1["geometry"]).bounds == pytest.approx((5.45, 0.7, 6.55, 1.3), abs=0.051)


def test_path_geojson_is_the_waypoints(tmp_path):
    doc = {"format": "bimnav-scene", "version": 1, "floor": [{"points": [[0, 0], [6, 0], [6, 2], [0, 2]]}]}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    grid = bimnav.floorplan(bimnav.load(path), resolution=0.1)
    plan = bimnav.plan(grid, (0.5, 1.0), (5.5, 1.5), planner="astar", robot_radius=0.1)
    files = export_mission(tmp_path / "out", grid, plan, [], None)
    fc = json.loads(files["path_geojson"].read_text())
    line = next(f for f in fc["features"] if f["geometry"]["type"] == "LineString")
    assert np.allclose(line["geometry"]["coordinates"], plan.waypoints, atol=1e-6)
    assert line["properties"]["planner"] == "astar"
    assert line["properties"]["length_m"] == pytest.approx(plan.metrics["path_length_m"])
    assert shape(line["geometry"]).length == pytest.approx(plan.metrics["path_length_m"], rel=1e-6)
    kinds = {f["properties"]["kind"]: f["geometry"]["coordinates"] for f in fc["features"]}
    for kind, xy in (("start", (0.5, 1.0)), ("goal", (5.5, 1.5))):
        centre = grid.cell_to_world(grid.cell_of(xy))
        assert kinds[kind] == pytest.approx(centre.tolist()) and np.hypot(*(centre - xy)) < 0.1
