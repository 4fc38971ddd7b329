"""LiveMap: incremental updates equal a from-scratch build; plans follow the changes."""

from __future__ import annotations

import numpy as np
import pytest
from livemap_scenes import FAMILIES, scene_of, two_rooms

from bimnav import LiveMap, MissionConfig
from bimnav.errors import ConflictError, InputError, NotFoundError
from bimnav.fields import emitter_labels, object_coefficients, repulsive_potential
from bimnav.floorplan import Band, clearance_map, configuration_space, floorplan
from bimnav.mission import planner_spec

CFG = MissionConfig(robot={"radius_m": 0.15}, floor={"resolution_m": 0.05})


def rebuilt(live: LiveMap):
    """Walkable, labels, clearance, traversable and the two repulsive fields, from scratch."""
    cfg = live.config
    grid = floorplan(live.scene, storey=cfg.floor.storey, resolution=cfg.floor.resolution_m,
                     band=Band(cfg.robot.height_m, cfg.robot.floor_clearance_m), door_states=live.door_states or None)
    clear = clearance_map(grid.walkable, grid.resolution)
    trav = configuration_space(clear, cfg.robot.radius_m, grid.walkable)
    fields = {}
    for key in ("mha", "mha_unsmoothed"):
        spec = planner_spec(key)
        fp = cfg.fields if spec.smoothing else cfg.fields.model_copy(update={"smoothing_sigma_m": 0.0})
        coef = object_coefficients(grid, live.danger_of if spec.danger_weighted else None, fp.default_danger,
                                   fp.boundary_danger)
        fields[key] = repulsive_potential(emitter_labels(grid), coef, grid.resolution, fp)
    return grid, clear, trav, fields


def assert_same(live: LiveMap) -> None:
    grid, clear, trav, fields = rebuilt(live)
    assert grid.shape == live.grid.shape and grid.origin == live.grid.origin
    np.testing.assert_array_equal(live.grid.walkable, grid.walkable)
    np.testing.assert_array_equal(live.grid.labels, grid.labels)
    np.testing.assert_array_equal(live.clearance, clear)
    np.testing.assert_array_equal(live.traversable, trav)
    assert live.grid.metadata["open_door_ids"] == grid.metadata["open_door_ids"]
    for key, (rep, rep_s) in fields.items():
        got, got_s = live.repulsive(key)
        np.testing.assert_allclose(got, rep, rtol=1e-5, atol=2e-5)
        np.testing.assert_allclose(got_s, rep_s, rtol=1e-5, atol=2e-5)


def random_change(rng, live: LiveMap, k: int) -> dict:
    scene = live.scene
    movable = [o for o in scene.objects if o.role == "obstacle" and not o.family.startswith("Basic Wall")]
    kind = rng.choice(["add", "move", "move", "remove", "door", "danger"])
    if kind == "add" or not movable:
        x, y = float(rng.uniform(0.5, 11.5)), float(rng.uniform(0.5, 5.5))
        if rng.random() < 0.5:
            return {"op": "add", "id": f"new{k}", "family": str(rng.choice(FAMILIES + ["Crate"])),
                    "danger": float(rng.uniform(0, 1)),
                    "box": {"x": x, "y": y, "width": float(rng.uniform(0.2, 1.5)), "depth": float(rng.uniform(0.2, 1.0)),
                            "yaw_deg": float(rng.uniform(0, 180))}}
        return {"op": "add", "id": f"new{k}", "family": "Crate",
                "polygon": [[x, y], [x + 0.7, y + 0.1], [x + 0.3, y + 0.6]]}
    obj = movable[int(rng.integers(len(movable)))]
    ident = obj.name
    if kind == "move":
        return {"op": "move", "id": ident, "dx": float(rng.uniform(-1.5, 1.5)), "dy": float(rng.uniform(-1.0, 1.0))}
    if kind == "remove":
        return {"op": "remove", "id": ident}
    if kind == "door":
        return {"op": "door", "id": str(rng.choice(["D-south", "D-north"])), "state": str(rng.choice(["open", "closed"]))}
    return {"op": "danger", "family": obj.family, "danger": float(rng.uniform(0, 1))}


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_incremental_equals_rebuild(seed):
    rng = np.random.default_rng(100 + seed)
    live = LiveMap(scene_of(two_rooms(seed, n=10)), CFG)
    live.repulsive("mha"), live.repulsive("mha_unsmoothed")  # the field sets the changes must keep up to date
    assert_same(live)
    for k in range(12):
        batch = [random_change(rng, live, 10 * k + j) for j in range(int(rng.integers(1, 3)))]
        try:
            version = live.apply(batch)
        except (InputError, NotFoundError):
            continue  # e.g. a removed object moved again in the same batch: refused whole
        assert version == live.version
        assert_same(live)


def test_moving_onto_another_object_and_back():
    live = LiveMap(scene_of(two_rooms(3, n=6)), CFG)
    live.repulsive("mha")
    live.apply([{"op": "add", "id": "a", "family": "Pallet", "danger": 0.3, "box": {"x": 2, "y": 3, "width": 1, "depth": 1}},
                {"op": "add", "id": "b", "family": "Grinder", "box": {"x": 2.5, "y": 3, "width": 1, "depth": 1}}])
    assert_same(live)
    live.apply([{"op": "move", "id": "b", "dx": 3.0, "dy": 0.0}])
    assert_same(live)
    live.apply([{"op": "remove", "id": "a"}, {"op": "context", "text": "the grinder is running all day"}])
    assert_same(live)


def test_plan_follows_a_blocking_change_and_reports_the_version():
    live = LiveMap(scene_of(two_rooms(4, n=0)), CFG)
    start, goal = (1.0, 1.0), (11.0, 1.0)
    before = live.plan(start, goal, planner="cost")
    assert before.metrics["scene_version"] == 0
    live.apply([{"op": "door", "id": "D-south", "state": "closed"}])
    after = live.plan(start, goal, planner="cost")
    assert after.metrics["scene_version"] == 1
    assert after.metrics["path_length_m"] > before.metrics["path_length_m"] + 1.0
    assert (after.waypoints[:, 1].max()) > 3.0  # goes through the north door
    assert_same(live)


def test_change_errors_are_one_line_and_nothing_is_applied():
    live = LiveMap(scene_of(two_rooms(5, n=3)), CFG)
    with pytest.raises(NotFoundError, match="no object 'ghost'"):
        live.apply([{"op": "add", "id": "x", "family": "Pallet", "box": {"x": 1, "y": 1, "width": 1, "depth": 1}},
                    {"op": "move", "id": "ghost", "dx": 1, "dy": 0}])
    assert live.version == 0 and "x" not in {o.name for o in live.scene.objects}
    with pytest.raises(InputError, match="box or polygon"):
        live.apply([{"op": "add", "id": "x", "family": "Pallet"}])
    with pytest.raises(InputError, match="is a door"):
        live.apply([{"op": "move", "id": "D-north", "dx": 1, "dy": 0}])
    live.apply([{"op": "add", "id": "x", "family": "Pallet", "box": {"x": 1, "y": 1, "width": 0.5, "depth": 0.5}}])
    with pytest.raises(ConflictError, match="exists already"):
        live.apply([{"op": "add", "id": "x", "family": "Pallet", "box": {"x": 3, "y": 1, "width": 0.5, "depth": 0.5}}])
    with pytest.raises(ConflictError, match="version 1, not 0"):
        live.apply([{"op": "remove", "id": "x"}], base_version=0)


def test_ifc_doors_and_meshes_update_like_a_rebuild():
    from bimnav.examples import example_path, load_missions

    doors = load_missions()["scenario2"]["doors"]
    live = LiveMap(example_path("suite_scenario2.ifc"), MissionConfig())
    live.repulsive("mha"), live.repulsive("mha_unsmoothed")
    furniture = [o for o in live.scene.objects if o.role == "obstacle" and o.global_id and "Wall" not in (o.ifc_class or "")]
    live.apply([{"op": "door", "id": doors["side"]["global_id"], "state": "closed"}])
    assert_same(live)
    live.apply([{"op": "move", "id": furniture[0].global_id, "dx": 0.3, "dy": -0.2}])
    assert_same(live)
    live.apply([{"op": "door", "id": doors["side"]["name"], "state": "open"},
                {"op": "remove", "id": furniture[1].global_id}])
    assert_same(live)
    assert live.version == 3
