"""The two missions work as the paper describes, checked on an independent raster plan.

The plan is cut from IfcOpenShell's meshes at robot height (0.05-0.6 m) with shapely, rasterised at
5 cm, and searched with scipy's Dijkstra -- none of bimnav's own loader, fields or planners.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.ndimage as ndi
from shapely.geometry import Point

from bimnav.examples import load_missions_document

from suite_plan import band_footprint, cell_of, dijkstra_8, path_length, plan_cut, rasterise

RESOLUTION = 0.05
EXTENT = (0.0, 0.0, 12.0, 9.0)
BAND = (0.05, 0.6)


@dataclass
class RasterPlan:
    occupied: np.ndarray  # walls and objects inside the band
    clearance: np.ndarray  # metres from each cell to the nearest occupied cell
    objects: dict[str, object]  # family -> shapely footprint
    object_masks: dict[str, np.ndarray]
    wall_mask: np.ndarray
    openings: dict[str, np.ndarray]  # door name -> cells of its opening
    start: tuple[int, int]
    goal: tuple[int, int]
    radius: float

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
    openings = {
        d.Name: rasterise(
            band_footprint(scenario.mesh(d.FillsVoids[0].RelatingOpeningElement), *BAND), EXTENT, RESOLUTION
        )
        for d in model.by_type("IfcDoor")
    }
    mission = scenario.mission
    return RasterPlan(
        occupied=occupied,
        clearance=ndi.distance_transform_edt(~occupied) * RESOLUTION,
        objects=objects,
        object_masks=object_masks,
        wall_mask=wall_mask,
        openings=openings,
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


def test_start_is_in_the_corridor_and_goal_in_lab_101_with_room_to_spare(scenario, plans):
    plan = plans[scenario.name]
    corridor = plan_cut(scenario.mesh(scenario.by_name("IfcSpace", "Corridor")), 1.0)
    lab = plan_cut(scenario.mesh(scenario.by_name("IfcSpace", "Lab 101")), 1.0)
    assert corridor.contains(Point(scenario.mission["start"]))
    assert lab.contains(Point(scenario.mission["goal"]))
    assert plan.clearance[plan.start] > plan.radius + 0.2
    assert plan.clearance[plan.goal] > plan.radius + 0.2


def test_scenario1_direct_route_is_of_the_papers_scale_and_passes_near_the_objects(plans):
    plan = plans["scenario1"]
    path = dijkstra_8(plan.cost(), plan.start, plan.goal)
    assert path is not None
    assert 4.0 <= path_length(path, RESOLUTION) <= 5.0  # the paper's naive A*: 4.29 m
    assert plan.doors_crossed(path) == ["Door A-main"]
    assert min(plan.clearance[c] for c in path) > plan.radius
    route = [world(c) for c in path]
    for family, footprint in plan.objects.items():
        closest = min(footprint.distance(p) for p in route)
        assert plan.radius < closest < 1.3, f"{family} is {closest:.2f} m from the direct route"


def test_scenario1_leaves_open_gaps_between_the_objects(plans):
    objects = plans["scenario1"].objects
    families = sorted(objects)
    for i, a in enumerate(families):
        for b in families[i + 1 :]:
            assert objects[a].distance(objects[b]) >= 0.9, (a, b)


def test_scenario1_a_danger_aware_reference_keeps_further_away_on_the_same_route(plans):
    plan = plans["scenario1"]
    naive = dijkstra_8(plan.cost(), plan.start, plan.goal)
    aware = dijkstra_8(plan.cost(PAPER_DANGER, k_rep=2.0), plan.start, plan.goal)
    assert plan.doors_crossed(aware) == ["Door A-main"]
    ado = lambda path: float(np.mean([plan.clearance[c] for c in path]))  # noqa: E731
    assert ado(aware) > ado(naive) + 0.05
    assert path_length(aware, RESOLUTION) < 1.2 * path_length(naive, RESOLUTION)


def test_scenario2_objects_are_clustered_at_the_main_door_which_stays_passable(plans, suite):
    plan = plans["scenario2"]
    main_door = suite["scenario2"].by_name("IfcDoor", "Door A-main")
    centre = Point(suite["scenario2"].mesh(main_door).bounds.mean(axis=0)[:2])
    for family, footprint in plan.objects.items():
        assert footprint.distance(centre) < 1.0, family
    path = dijkstra_8(plan.cost(), plan.start, plan.goal)
    assert plan.doors_crossed(path) == ["Door A-main"]  # the naive shortest route squeezes through
    assert min(plan.clearance[c] for c in path) > plan.radius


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
    nearest_object = lambda path: min(  # noqa: E731
        fp.distance(world(c)) for fp in plan.objects.values() for c in path
    )
    assert nearest_object(aware) > nearest_object(naive) + 0.3
