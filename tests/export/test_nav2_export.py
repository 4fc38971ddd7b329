"""Nav2 exports checked against an independent reading of Nav2's own conventions (nav2_reference)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from nav2_reference import keepout_cost, load_map, read_pgm, speed_limit, yaw_of
from scipy import ndimage

import bimnav
from bimnav.export import nav2
from bimnav.export.mission import export_floor, export_mission
from bimnav.fields import FieldParams, object_coefficients
from bimnav.grid import Grid

FLOOR_FILES = {"map.yaml", "map.pgm", "danger_mask.yaml", "danger_mask.pgm", "filter_info.yaml",
               "costmap_filters.yaml", "objects.geojson"}
MISSION_FILES = FLOOR_FILES | {"path_nav2.yaml", "path_nav2.json", "waypoints.csv", "path.geojson"}


def scene_file(tmp_path, obstacles, floor=((0, 0), (6, 0), (6, 2), (0, 2)), name="scene.json"):
    doc = {"format": "bimnav-scene", "version": 1, "floor": [{"points": [list(p) for p in floor]}],
           "obstacles": obstacles}
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


@pytest.fixture
def post_scene(tmp_path):
    """A 6 x 2 m room with one 0.3 m post centred at (3.0, 1.0)."""
    return scene_file(tmp_path, [{"family": "Post", "shape": "rectangle", "center": [3.0, 1.0], "size": [0.3, 0.3]}])


def interior_blobs(walkable: np.ndarray) -> list[np.ndarray]:
    """Cells of each non-walkable component that does not touch the map border."""
    lab, n = ndimage.label(~walkable)
    border = set(np.unique(np.concatenate([lab[0], lab[-1], lab[:, 0], lab[:, -1]])).tolist())
    return [np.argwhere(lab == i) for i in range(1, n + 1) if i not in border]


def test_map_round_trip_is_exact_and_puts_a_known_object_where_it_is(tmp_path, post_scene):
    grid = bimnav.floorplan(bimnav.load(post_scene), resolution=0.05)
    files = export_floor(tmp_path / "out", grid, None)
    assert {p.name for p in files.values()} == FLOOR_FILES
    back = bimnav.floorplan(bimnav.load(files["map_yaml"]))
    assert back.shape == grid.shape
    assert np.array_equal(back.walkable, grid.walkable)
    assert back.origin == grid.origin and back.resolution == grid.resolution
    (post,) = interior_blobs(back.walkable)
    cx, cy = back.cell_to_world(post).mean(axis=0)
    assert cx == pytest.approx(3.0, abs=0.026) and cy == pytest.approx(1.0, abs=0.026)
    x0, x1, y0, y1 = (v for v in back.extent)
    assert x0 <= 0.0 and x1 >= 6.0 and y0 <= 0.0 and y1 >= 2.0


def test_map_reads_as_nav2_map_server_reads_it(tmp_path, post_scene):
    grid = bimnav.floorplan(bimnav.load(post_scene), resolution=0.1)
    files = export_floor(tmp_path, grid, None)
    raw = files["map_pgm"].read_bytes()
    rows, cols = grid.shape
    assert raw.startswith(f"P5\n{cols} {rows}\n255\n".encode())
    meta, occ = load_map(files["map_yaml"])
    assert meta["mode"] == "trinary" and meta["origin"] == [grid.origin[0], grid.origin[1], 0.0]
    assert set(np.unique(read_pgm(files["map_pgm"])).tolist()) <= {0, 254}
    assert np.array_equal(occ == 0, grid.walkable) and np.array_equal(occ == 100, ~grid.walkable)
    # The thresholds keep map_saver's unknown grey (205) unknown, not free.
    for pixel, expected in ((254, 0), (0, 100), (205, -1)):
        p = 1.0 - pixel / 255.0
        got = 100 if meta["occupied_thresh"] < p else 0 if p < meta["free_thresh"] else -1
        assert got == expected, pixel


def test_map_round_trip_on_a_real_ifc(tmp_path, shared_ifc):
    grid = bimnav.floorplan(bimnav.load(shared_ifc["3rooms"], progress=False), resolution=0.05)
    files = export_floor(tmp_path, grid, None)
    back = bimnav.floorplan(bimnav.load(files["map_yaml"]))
    assert np.array_equal(back.walkable, grid.walkable)
    assert back.origin == grid.origin
    probe = np.argwhere(grid.walkable)[:: max(1, int(grid.walkable.sum()) // 50)]
    assert np.allclose(back.cell_to_world(probe), grid.cell_to_world(probe))


def lone_object_grid(danger: float, resolution: float = 0.1) -> Grid:
    """A 20 x 20 m free floor with one object cell in the middle (the floor edge is beyond reach)."""
    n = int(20 / resolution)
    walkable = np.ones((n, n), bool)
    labels = np.full((n, n), -1, np.int32)
    walkable[n // 2, n // 2] = False
    labels[n // 2, n // 2] = 0
    obj = bimnav.SceneObject(id=0, family="Thing", danger=danger)
    return Grid(resolution, (0.0, 0.0), walkable, labels, objects=[obj])


def test_danger_mask_is_the_scaled_potential_as_nav2_reads_it(tmp_path):
    grid = lone_object_grid(0.9)
    params = FieldParams(k_rep=2.0, decay_m=0.5, smoothing_sigma_m=0.0)
    coeffs = object_coefficients(grid, {"Thing": 0.9})
    files = export_floor(tmp_path, grid, {"Thing": 0.9}, params)
    meta, mask = load_map(files["mask_yaml"])
    assert meta["mode"] == "scale" and meta["origin"][:2] == list(grid.origin)
    r0 = c0 = grid.shape[0] // 2
    assert mask[r0, c0] == 100  # the object itself (not walkable)
    for k in range(1, 15):  # straight to the right: distance k * resolution
        expected = min(99, round(100 * 0.9 * math.exp(-k * 0.1 / 0.5)))
        assert abs(int(mask[r0, c0 + k]) - expected) <= 1, k
    assert mask[0, 0] == 0  # far away: no danger, no speed limit
    assert coeffs == {0: 0.9}
    # Keepout turns it into graded cost that never reaches the inscribed (253) or lethal (254) cost on floor.
    cost = keepout_cost(mask)
    assert cost[grid.walkable].max() <= 251 and cost[r0, c0] == 254


def test_mask_orders_objects_by_danger(tmp_path):
    path = scene_file(tmp_path, [
        {"family": "Grinder", "shape": "rectangle", "center": [2.0, 2.0], "size": [0.4, 0.4]},
        {"family": "Crate", "shape": "rectangle", "center": [8.0, 2.0], "size": [0.4, 0.4]}],
        floor=((0, 0), (10, 0), (10, 4), (0, 4)))
    grid = bimnav.floorplan(bimnav.load(path), resolution=0.05)
    files = export_floor(tmp_path / "o", grid, {"Grinder": 0.9, "Crate": 0.2})
    _, mask = load_map(files["mask_yaml"])
    near_grinder = mask[grid.cell_of((2.0, 2.5))]
    near_crate = mask[grid.cell_of((8.0, 2.5))]
    assert near_grinder > 2 * near_crate > 0


def test_filter_info_drives_keepout_and_speed_filters(tmp_path, post_scene):
    grid = bimnav.floorplan(bimnav.load(post_scene), resolution=0.1)
    files = export_floor(tmp_path, grid, None, min_speed_percent=40.0)
    info = yaml.safe_load(files["filter_info"].read_text())
    mask_server = info["danger_filter_mask_server"]["ros__parameters"]
    keepout = info["danger_keepout_filter_info_server"]["ros__parameters"]
    speed = info["danger_speed_filter_info_server"]["ros__parameters"]
    assert mask_server["yaml_filename"] == "danger_mask.yaml"
    assert keepout["type"] == 0 and keepout["base"] == 0.0 and keepout["multiplier"] == 1.0
    assert speed["type"] == 1 and keepout["mask_topic"] == speed["mask_topic"] == mask_server["topic_name"]
    assert speed_limit(100, speed["base"], speed["multiplier"]) == pytest.approx(40.0)
    assert speed_limit(0, speed["base"], speed["multiplier"]) == 0.0  # no limit on danger-free floor
    assert 99.0 < speed_limit(1, speed["base"], speed["multiplier"]) < 100.0
    costmaps = yaml.safe_load(files["costmap_filters"].read_text())
    g = costmaps["global_costmap"]["global_costmap"]["ros__parameters"]
    assert g["filters"] == ["danger_keepout_filter"]
    assert g["danger_keepout_filter"]["plugin"] == "nav2_costmap_2d::KeepoutFilter"
    assert g["danger_keepout_filter"]["filter_info_topic"] == keepout["filter_info_topic"]
    local = costmaps["local_costmap"]["local_costmap"]["ros__parameters"]
    assert local["danger_speed_filter"]["filter_info_topic"] == speed["filter_info_topic"]
    assert "&" not in files["costmap_filters"].read_text()  # no YAML anchors


def test_mission_export_path_is_a_nav2_path(tmp_path, post_scene):
    grid = bimnav.floorplan(bimnav.load(post_scene), resolution=0.05)
    plan = bimnav.plan(grid, (0.5, 1.0), (5.5, 1.0), planner="mha", robot_radius=0.2)
    files = export_mission(tmp_path, grid, plan, [], None)
    assert {p.name for p in files.values()} == MISSION_FILES
    msg = json.loads(files["path_nav2_json"].read_text())
    from_yaml = yaml.safe_load(files["path_nav2_yaml"].read_text())
    assert from_yaml == msg
    assert msg["header"]["frame_id"] == "map"
    poses = msg["poses"]
    assert len(poses) == len(plan.waypoints)
    xy = np.array([[p["pose"]["position"]["x"], p["pose"]["position"]["y"]] for p in poses])
    assert np.allclose(xy, plan.waypoints, atol=1e-4)
    assert all(p["pose"]["position"]["z"] == 0.0 and p["header"]["frame_id"] == "map" for p in poses)
    for i, p in enumerate(poses):
        q = p["pose"]["orientation"]
        assert math.isclose(sum(v * v for v in q.values()), 1.0, rel_tol=1e-6)
        j = min(i, len(poses) - 2)
        dx, dy = plan.waypoints[j + 1] - plan.waypoints[j]
        assert math.isclose(yaw_of(q), math.atan2(dy, dx), abs_tol=1e-6), i
    assert poses[-1]["pose"]["orientation"] == poses[-2]["pose"]["orientation"]
    rows = files["waypoints_csv"].read_text().splitlines()
    assert rows[0] == "x,y,yaw" and len(rows) == len(poses) + 1
    csv = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    assert np.allclose(csv[:, :2], plan.waypoints, atol=1e-4)
    assert np.allclose(csv[:, 2], [yaw_of(p["pose"]["orientation"]) for p in poses], atol=1e-5)
    # The mask is the field the plan searched.
    _, mask = load_map(files["mask_yaml"])
    expected = nav2.mask_values(plan.fields.repulsive_smoothed, grid.walkable, plan.fields.params.k_rep)
    assert np.array_equal(mask, expected)


def test_one_waypoint_path_faces_along_x():
    msg = nav2.path_message(np.array([[1.0, 2.0]]))
    assert msg["poses"][0]["pose"]["orientation"] == {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def test_exports_are_byte_identical_across_runs(tmp_path, post_scene):
    grid = bimnav.floorplan(bimnav.load(post_scene), resolution=0.05)
    plan = bimnav.plan(grid, (0.5, 1.0), (5.5, 1.0), planner="cost", dangers={"Post": 0.7})
    a = export_mission(tmp_path / "a", grid, plan, [], {"Post": 0.7})
    grid2 = bimnav.floorplan(bimnav.load(post_scene), resolution=0.05)
    plan2 = bimnav.plan(grid2, (0.5, 1.0), (5.5, 1.0), planner="cost", dangers={"Post": 0.7})
    b = export_mission(tmp_path / "b", grid2, plan2, [], {"Post": 0.7})
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].read_bytes() == b[key].read_bytes(), key
