"""The two missions work as the paper describes, checked on an independent raster plan.

The plan is cut from IfcOpenShell's meshes at robot height (0.05-0.6 m) with shapely, rasterised at
5 cm, and searched with scipy's Dijkstra -- none of bimnav's own loader, fields or planners.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
import scipy.ndimage as ndi
import shapely
from shapely.geometry import LineString, Point, Polygon
from suite_plan import (
    angle_between_axes,
    band_footprint,
    cell_of,
    dijkstra_8,
    oriented_rectangle,
    outline,
    path_length,
    plan_cut,
    rasterise,
)

from bimnav.examples import load_missions_document

RESOLUTION = 0.05
EXTENT = (0.0, 0.0, 12.0, 9.0)
BAND = (0.05, 0.6)
CHAIR, ROBOT, GRINDER = "Chair-Breuer:Chair-Breuer", "Mobile Robot:Other Robot", "Concrete Floor Grinder:Grinder"


@dataclass
class RasterPlan:
    occupied: np.ndarray  # walls and objects inside the band
    clearance: np.ndarray  # metres from each cell to the nearest occupied cell
    objects: dict[str, object]  # family -> shapely footprint
    object_masks: dict[str, np.ndarray]
    walls: object  # shapely footprint of every wall in the band
    wall_mask: np.ndarray
    door_openings: dict[str, object]  # door name -> shapely footprint of its opening
    openings: dict[str, np.ndarray]  # door name -> cells of its opening
    spaces: dict[str, object]  # space name -> shapely footprint
    start: tuple[int, int]
    goal: tuple[int, int]
    radius: float

    @property
    def obstacles(self):
        return shapely.union_all([self.walls, *self.objects.values()])

    def cost(self, dangers: dict[str, float] | None = None, k_rep: float = 0.0, lam: float = 0.5) -> np.ndarray:
        """1 on free cells (+ a reference repulsive term), inf where the robot does not fit."""
        cost = np.ones(self.occupied.shape)
        if dangers:
            layers = dict(self.object_masks, wall=self.wall_mask)
            for family, mask in layers.items():
                distance = ndi.distance_transform_edt(~mask) * RESOLUTION
                cost += k_rep * dangers[family] * np.exp(-distance / lam)
        cost[self.clearance <= self.radius] = np.inf
        return cost

    def doors_crossed(self, path) -> list[str]:
        return sorted(name for name, mask in self.openings.items() if any(mask[cell] for cell in path))


def raster_plan(scenario) -> RasterPlan:
    model = scenario.model
    walls = [band_footprint(scenario.mesh(w), *BAND) for w in model.by_type("IfcWall")]
    objects = {
        ":".join(e.Name.split(":")[:2]): band_footprint(scenario.mesh(e), *BAND)  # Revit "Family:Type"
        for e in model.by_type("IfcFurniture") + model.by_type("IfcBuildingElementProxy")
    }
    wall_mask = np.zeros((180, 240), bool)
    for footprint in walls:
        wall_mask |= rasterise(footprint, EXTENT, RESOLUTION)
    # Thin parts (chair legs) are rasterised with a half-cell margin so that none falls between cell centres.
    object_masks = {f: rasterise(fp.buffer(RESOLUTION / 2), EXTENT, RESOLUTION) for f, fp in objects.items()}
    occupied = wall_mask | np.logical_or.reduce(list(object_masks.values()))
    door_openings = {
        d.Name: band_footprint(scenario.mesh(d.FillsVoids[0].RelatingOpeningElement), *BAND)
        for d in model.by_type("IfcDoor")
    }
    mission = scenario.mission
    return RasterPlan(
        occupied=occupied,
        clearance=ndi.distance_transform_edt(~occupied) * RESOLUTION,
        objects=objects,
        object_masks=object_masks,
        walls=shapely.union_all(walls),
        wall_mask=wall_mask,
        door_openings=door_openings,
        openings={name: rasterise(fp, EXTENT, RESOLUTION) for name, fp in door_openings.items()},
        spaces={s.Name: plan_cut(scenario.mesh(s), 1.0) for s in model.by_type("IfcSpace")},
        start=cell_of(mission["start"], EXTENT, RESOLUTION),
        goal=cell_of(mission["goal"], EXTENT, RESOLUTION),
        radius=mission["robot_radius"],
    )


@pytest.fixture(scope="module")
def plans(suite) -> dict[str, RasterPlan]:
    return {name: raster_plan(model) for name, model in suite.items()}


# The paper's danger levels; every wall (interior or exterior) counts as the partitions do.
PAPER_DANGER = {family: level["danger"] for family, level in load_missions_document()["paper_danger_levels"].items()}
PAPER_DANGER["wall"] = PAPER_DANGER.pop("Basic Wall:Interior Partition")


def world(cell) -> Point:
    row, col = cell
    return Point(EXTENT[0] + (col + 0.5) * RESOLUTION, EXTENT[3] - (row + 0.5) * RESOLUTION)


def ado(plan: RasterPlan, path) -> float:
    """Average distance to obstacle along ``path`` (the paper's ADO), on the raster."""
    return float(np.mean([plan.clearance[c] for c in path]))


def closest_approach(plan: RasterPlan, path) -> dict[str, float]:
    """Family -> the smallest distance from a cell centre of ``path`` to that object's real footprint."""
    route = shapely.MultiPoint([world(c) for c in path])
    return {family: footprint.distance(route) for family, footprint in plan.objects.items()}


def one_sided_strip(line: LineString, width: float) -> Polygon:
    """The band of ``width`` on one side of ``line`` (left if positive, right if negative), flat ends."""
    return Polygon([*line.coords, *line.offset_curve(width).coords[::-1]])


def test_the_raster_sees_what_a_robot_at_its_height_would_hit(plans):
    """Thin parts inside the band count: the chair's 3 cm seat at 0.42-0.45 m, not just its legs."""
    for plan in plans.values():
        chair = plan.objects[CHAIR]
        assert chair.area == pytest.approx(0.50 * 0.52 + 0.50 * 0.03, rel=0.02)  # seat + back rest
        assert oriented_rectangle(chair)[:2] == pytest.approx((0.50, 0.55), abs=0.01)
        for family in (ROBOT, GRINDER):
            footprint = plan.objects[family]
            short, long, _ = oriented_rectangle(footprint)
            assert footprint.area > 0.6 * short * long, family


# --- scenario 1: objects in a row beside the direct route across Lab 101 ---------------------


def test_scenario1_start_and_goal_are_in_lab_101_with_room_to_spare(plans, suite):
    plan, mission = plans["scenario1"], suite["scenario1"].mission
    start, goal = Point(mission["start"]), Point(mission["goal"])
    lab = plan.spaces["Lab 101"]
    assert lab.contains(start) and lab.contains(goal)
    # The start is just inside Door A-main, in front of its opening.
    door = plan.door_openings["Door A-main"]
    assert start.distance(door) < 0.5
    assert door.bounds[1] < start.y < door.bounds[3]
    # Room to spare around both (the other robot is parked 0.34 m from the start).
    assert start.distance(plan.obstacles) > plan.radius + 0.1
    assert goal.distance(plan.obstacles) > plan.radius + 0.3
    assert plan.clearance[plan.start] > plan.radius + 0.05  # on the 5 cm raster, between cell centres
    assert plan.clearance[plan.goal] > plan.radius + 0.3


def test_scenario1_direct_route_is_of_the_papers_scale_and_grazes_each_object(plans):
    plan = plans["scenario1"]
    path = dijkstra_8(plan.cost(), plan.start, plan.goal)
    assert path is not None
    assert 4.05 <= path_length(path, RESOLUTION) <= 4.35  # the paper's naive A*: 4.29 m
    assert plan.doors_crossed(path) == []  # it never leaves Lab 101
    assert all(plan.spaces["Lab 101"].contains(world(c)) for c in path)
    assert min(plan.clearance[c] for c in path) > plan.radius
    for family, closest in closest_approach(plan, path).items():
        assert plan.radius < closest < 0.35, f"{family} is {closest:.2f} m from the direct route"


def test_scenario1_objects_stand_in_a_row_on_one_side_of_the_direct_line_turned_to_follow_it(plans, suite):
    scenario = suite["scenario1"]
    plan, mission = plans["scenario1"], scenario.mission
    start, goal = np.array(mission["start"]), np.array(mission["goal"])
    along = (goal - start) / np.linalg.norm(goal - start)
    left = np.array([-along[1], along[0]])
    assert left[0] > 0 and left[1] > 0  # the route runs south-east, so its left side is the north-east
    heading = math.degrees(math.atan2(along[1], along[0]))
    length = float(np.linalg.norm(goal - start))
    position = {}
    for family, footprint in plan.objects.items():
        xy = shapely.get_coordinates(footprint) - start
        across, down = xy @ left, xy @ along
        # Every part on the north-east side, the nearest about 0.2 m from the line...
        assert 0.15 < across.min() < 0.3, f"{family}: {across.min():.2f} m beside the line"
        # ...and beside the line itself, not beyond its ends.
        assert 0.0 < down.min() and down.max() < length, family
        position[family] = float((np.array(footprint.centroid.coords[0]) - start) @ along)
    assert sorted(position, key=position.get) == [ROBOT, CHAIR, GRINDER]
    # Turned to follow the route: each object's oriented outline is parallel to the line.
    for entity in scenario.model.by_type("IfcFurniture") + scenario.model.by_type("IfcBuildingElementProxy"):
        _, _, long_side = oriented_rectangle(outline(scenario.mesh(entity)))
        period = 90.0 if entity.is_a("IfcFurniture") else 180.0  # the chair is almost square
        assert angle_between_axes(long_side, heading, period) < 1.0, entity.Name


def test_scenario1_the_other_side_of_the_direct_line_is_free(plans, suite):
    plan, mission = plans["scenario1"], suite["scenario1"].mission
    line = LineString([mission["start"], mission["goal"]])
    obstacles = plan.obstacles
    assert not one_sided_strip(line, -0.8).intersects(obstacles)  # south-west: 0.8 m of free floor
    near_side = one_sided_strip(line, 0.35)  # north-east: every object reaches within 0.35 m
    for family, footprint in plan.objects.items():
        assert near_side.intersects(footprint), family


def test_scenario1_a_danger_aware_reference_keeps_further_away_at_a_small_extra_length(plans, suite):
    plan, mission = plans["scenario1"], suite["scenario1"].mission
    naive = dijkstra_8(plan.cost(), plan.start, plan.goal)
    aware = dijkstra_8(plan.cost(PAPER_DANGER, k_rep=2.0), plan.start, plan.goal)
    assert plan.doors_crossed(aware) == []
    assert ado(plan, aware) > ado(plan, naive) + 0.2  # paper: ADO 0.34 -> 0.63
    naive_closest, aware_closest = closest_approach(plan, naive), closest_approach(plan, aware)
    for family in plan.objects:
        assert aware_closest[family] > naive_closest[family] + 0.05, family
    assert min(aware_closest.values()) > min(naive_closest.values()) + 0.05
    assert path_length(aware, RESOLUTION) < 1.15 * path_length(naive, RESOLUTION)  # paper: 4.61 / 4.29 m
    # It makes room on the free side of the line rather than threading between the objects.
    line = LineString([mission["start"], mission["goal"]])
    objects_side = one_sided_strip(line, 2.0)
    assert np.mean([objects_side.contains(world(c)) for c in aware]) < 0.2


# --- scenario 2: objects clustered at Door A-main ---------------------------------------------


def test_scenario2_start_is_in_the_corridor_and_goal_in_lab_101_with_room_to_spare(plans, suite):
    plan, mission = plans["scenario2"], suite["scenario2"].mission
    start, goal = Point(mission["start"]), Point(mission["goal"])
    assert plan.spaces["Corridor"].contains(start)
    assert plan.spaces["Lab 101"].contains(goal)
    assert start.distance(plan.obstacles) > plan.radius + 0.2
    assert goal.distance(plan.obstacles) > plan.radius + 0.2
    assert plan.clearance[plan.start] > plan.radius + 0.2
    assert plan.clearance[plan.goal] > plan.radius + 0.2


def test_scenario2_objects_are_clustered_at_the_main_door(plans):
    plan = plans["scenario2"]
    door = plan.door_openings["Door A-main"]
    centre = door.centroid
    for family, footprint in plan.objects.items():
        assert footprint.distance(centre) < 1.0, family
    # The other robot in the corridor, right next to the door and north of it...
    robot = plan.objects[ROBOT]
    assert plan.spaces["Corridor"].contains(robot)
    assert robot.distance(door) < 0.15
    assert robot.centroid.y > centre.y
    # ...the grinder just inside Lab 101 south of the door, the chair just inside north of it.
    lab = plan.spaces["Lab 101"]
    for family, north in ((GRINDER, False), (CHAIR, True)):
        footprint = plan.objects[family]
        assert lab.contains(footprint), family
        assert footprint.distance(door) < 0.6, family
        assert (footprint.centroid.y > centre.y) is north, family


def test_scenario2_the_gap_at_the_main_door_is_passable_but_narrow(plans):
    plan = plans["scenario2"]
    grinder, chair = plan.objects[GRINDER], plan.objects[CHAIR]
    gap = grinder.distance(chair)
    assert 2 * plan.radius < gap < 0.7
    path = dijkstra_8(plan.cost(), plan.start, plan.goal)
    assert path is not None
    assert plan.doors_crossed(path) == ["Door A-main"]  # the naive shortest route squeezes through
    assert min(plan.clearance[c] for c in path) > plan.radius
    # It goes through the gap itself: between the grinder and the chair, by the robot.
    between = shapely.union_all([grinder, chair]).convex_hull.difference(shapely.union_all([grinder, chair]))
    assert any(between.contains(world(c)) for c in path)
    closest = closest_approach(plan, path)
    assert all(d < 0.35 for d in closest.values()), closest


def test_scenario2_the_safer_route_goes_through_room_b_and_the_side_door(plans):
    plan = plans["scenario2"]
    naive = dijkstra_8(plan.cost(), plan.start, plan.goal)
    blocked = plan.cost()
    blocked[plan.openings["Door A-main"]] = np.inf
    detour = dijkstra_8(blocked, plan.start, plan.goal)
    assert detour is not None
    assert plan.doors_crossed(detour) == ["Door A-side", "Door B"]
    # A reference danger-aware cost (paper's danger levels, k_rep=2, lambda=0.5 m) picks the detour
    # by itself: longer, like the paper's GPT-MHA* (5.35 m vs 3.4 m), but further from the objects.
    aware = dijkstra_8(plan.cost(PAPER_DANGER, k_rep=2.0), plan.start, plan.goal)
    assert plan.doors_crossed(aware) == ["Door A-side", "Door B"]
    ratio = path_length(aware, RESOLUTION) / path_length(naive, RESOLUTION)
    assert 1.1 < ratio < 1.7
    assert min(closest_approach(plan, aware).values()) > min(closest_approach(plan, naive).values()) + 0.3
    assert ado(plan, aware) > ado(plan, naive)
