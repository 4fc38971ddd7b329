"""The suite's geometry as IfcOpenShell triangulates it: complete, in place, openings cut, legs."""

from __future__ import annotations

import math

import ifcopenshell.util.element as element_util
import ifcopenshell.util.placement as placement_util
import numpy as np
import pytest
import shapely
from shapely.geometry import Point, box
from suite_plan import angle_between_axes, oriented_rectangle, outline, plan_cut


def test_every_product_with_a_body_is_triangulated_without_errors(scenario):
    model = scenario.model
    with_body = [p for p in model.by_type("IfcProduct") if p.Representation is not None]
    assert len(with_body) == 4 + 12 + 6 + 6 + 1 + 3 + 5  # walls, doors, openings, slab, objects, spaces
    assert scenario.log_errors == []
    for product in with_body:
        mesh = scenario.meshes.get(product.id())
        assert mesh is not None, f"no geometry for {product.is_a()} {product.Name}"
        assert len(mesh.faces) >= 12 and mesh.area > 0, product.Name
        x0, y0, z0 = mesh.bounds[0]
        x1, y1, z1 = mesh.bounds[1]
        assert -0.1 <= x0 < x1 <= 12.1 and -0.1 <= y0 < y1 <= 9.1, f"{product.Name} outside the suite"


def test_slab_walls_and_spaces_have_the_planned_extents(scenario):
    (slab,) = scenario.model.by_type("IfcSlab")
    assert scenario.mesh(slab).bounds == pytest.approx(np.array([[0, 0, -0.2], [12, 9, 0]]), abs=1e-6)
    for wall in scenario.model.by_type("IfcWall"):
        (lo, hi) = scenario.mesh(wall).bounds
        assert (lo[2], hi[2]) == pytest.approx((0.0, 2.7))
        thickness = min(hi[:2] - lo[:2])
        expected = 0.2 if "Exterior" in element_util.get_type(wall).Name else 0.1
        assert thickness == pytest.approx(expected)
    lab = scenario.by_name("IfcSpace", "Lab 101")
    assert scenario.mesh(lab).bounds[:, :2] == pytest.approx(np.array([[2.3, 0.2], [6.5, 4.45]]))
    corridor = scenario.by_name("IfcSpace", "Corridor")
    assert scenario.mesh(corridor).bounds[:, :2] == pytest.approx(np.array([[0.2, 0.2], [2.2, 8.8]]))


def test_spaces_tile_the_inside_without_overlapping(scenario):
    footprints = [plan_cut(scenario.mesh(s), 1.0) for s in scenario.model.by_type("IfcSpace")]
    walls = shapely.union_all([plan_cut(scenario.mesh(w), 2.5) for w in scenario.model.by_type("IfcWall")])
    for i, a in enumerate(footprints):
        assert a.intersection(walls).area < 1e-6
        for b in footprints[i + 1 :]:
            assert a.intersection(b).area < 1e-6
    inside = box(0.2, 0.2, 11.8, 8.8)
    assert shapely.union_all(footprints + [walls]).intersection(inside).area == pytest.approx(inside.area, rel=1e-6)


def test_walls_holding_doors_have_their_openings_cut(scenario):
    for door in scenario.model.by_type("IfcDoor"):
        wall = door.FillsVoids[0].RelatingOpeningElement.VoidsElements[0].RelatingBuildingElement
        door_mesh = scenario.mesh(door)
        centre = door_mesh.bounds.mean(axis=0)
        at_robot_height = plan_cut(scenario.mesh(wall), 1.0)
        above_the_door = plan_cut(scenario.mesh(wall), 2.4)
        assert not at_robot_height.contains(Point(centre[:2])), f"{wall.Name} is not cut for {door.Name}"
        assert above_the_door.contains(Point(centre[:2])), f"{wall.Name} has no lintel above {door.Name}"
        # The gap in the wall is the door's width.
        missing = above_the_door.difference(at_robot_height)
        lo, hi = np.array(missing.bounds[:2]), np.array(missing.bounds[2:])
        assert max(hi - lo) == pytest.approx(0.915, abs=1e-6)
        # The door body sits in the gap: leaf and frame inside the opening, casing slightly beyond.
        assert door_mesh.bounds[1][2] == pytest.approx(2.134 + 0.035, abs=0.01)


def placement_heading(entity) -> float:
    """The heading (degrees, CCW from +x) of an object's local x axis, read from its IFC placement."""
    matrix = placement_util.get_local_placement(entity.ObjectPlacement)
    return math.degrees(math.atan2(matrix[1][0], matrix[0][0]))


def test_chair_is_seen_as_four_legs_at_robot_height(scenario):
    (chair,) = scenario.model.by_type("IfcFurniture")
    mesh = scenario.mesh(chair)
    legs = plan_cut(mesh, 0.2)
    assert legs.geom_type == "MultiPolygon" and len(legs.geoms) == 4
    assert all(leg.area == pytest.approx(0.03 * 0.03, rel=1e-3) for leg in legs.geoms)
    # The legs stand at the corners of a 0.44 x 0.43 m rectangle, whatever the chair's heading.
    centres = shapely.MultiPoint([leg.centroid for leg in legs.geoms])
    spacing = oriented_rectangle(centres)
    assert spacing[:2] == pytest.approx((0.43, 0.44), abs=1e-3)
    seat = plan_cut(mesh, 0.44)
    assert seat.geom_type == "Polygon" and seat.area == pytest.approx(0.50 * 0.52, rel=1e-3)
    # Sizes as an oriented footprint: the chair may be turned, so an axis-aligned box would be too big.
    short, long, heading = oriented_rectangle(outline(mesh))
    assert (short, long) == pytest.approx((0.50, 0.55), abs=0.02)
    assert angle_between_axes(heading, placement_heading(chair) + 90.0) < 1.0  # the back is along local y
    assert mesh.bounds[1][2] == pytest.approx(0.85)


@pytest.mark.parametrize(
    ("family", "size"),
    [("Other Robot", (0.5, 1.1, 0.6)), ("Grinder", (0.6, 1.2, 1.1))],
)
def test_robot_and_grinder_are_sized_like_the_real_things(scenario, family, size):
    (obj,) = [e for e in scenario.model.by_type("IfcBuildingElementProxy") if element_util.get_type(e).Name == family]
    mesh = scenario.mesh(obj)
    short, long, heading = oriented_rectangle(outline(mesh))
    assert [short, long, mesh.extents[2]] == pytest.approx(size, abs=0.02)
    # The long side follows the heading in the IFC placement (the machine's local x axis).
    assert angle_between_axes(heading, placement_heading(obj)) < 1.0
    assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-3)  # stands on the floor (wheels are tessellated)
    # At robot height a wheeled machine shows several separate parts (wheels, body), not one box.
    low = plan_cut(mesh, 0.05)
    assert low.geom_type == "MultiPolygon" and len(low.geoms) >= 2
    assert low.area < 0.8 * short * long
