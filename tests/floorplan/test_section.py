"""Band footprints of meshes against shapes whose answer is known exactly (areas in m²)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
import trimesh
from shapely.geometry import Point, box

from bimnav.geometry.section import band_footprint, plan_footprint
from bimnav.scene import Mesh


def _box(x0, y0, z0, x1, y1, z1) -> trimesh.Trimesh:
    extents = (x1 - x0, y1 - y0, z1 - z0)
    centre = ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)
    return trimesh.creation.box(extents=extents, transform=trimesh.transformations.translation_matrix(centre))


def _mesh(*parts: trimesh.Trimesh) -> Mesh:
    """Several solids in one mesh, not merged (as IFC and glTF exporters often deliver them)."""
    joined = trimesh.util.concatenate(parts)
    return Mesh(np.asarray(joined.vertices, float), np.asarray(joined.faces, np.int64))


def _table(top_z=0.75, leg=0.05) -> Mesh:
    legs = [_box(x, y, 0, x + leg, y + leg, top_z - 0.03) for x in (0, 0.95) for y in (0, 0.55)]
    return _mesh(_box(0, 0, top_z - 0.03, 1.0, 0.6, top_z), *legs)


def test_box_inside_band_is_its_plan():
    fp = band_footprint(_mesh(_box(0, 0, 0, 2, 1, 0.5)), 0.05, 1.0)
    assert fp.area == pytest.approx(2.0, abs=1e-6)
    assert fp.equals_exact(box(0, 0, 2, 1), tolerance=1e-6) or fp.symmetric_difference(box(0, 0, 2, 1)).area < 1e-9


def test_mesh_outside_band_gives_none():
    assert band_footprint(_mesh(_box(0, 0, 2.2, 1, 1, 2.5)), 0.05, 1.0) is None  # a ceiling beam
    assert band_footprint(_mesh(_box(0, 0, -0.3, 1, 1, 0.0)), 0.05, 1.0) is None  # a floor slab


def test_table_blocks_top_for_tall_robot_and_only_legs_for_low_robot():
    table = _table()
    tall = band_footprint(table, 0.05, 1.0)
    assert tall.area == pytest.approx(0.6, abs=1e-6)  # the whole top is inside the band
    low = band_footprint(table, 0.05, 0.5)
    assert low.area == pytest.approx(4 * 0.05 * 0.05, abs=1e-6)  # four legs only
    assert low.contains(Point(0.025, 0.025)) and not low.contains(Point(0.5, 0.3))


def test_wall_runs_through_band_and_keeps_its_door_gap():
    # a 4 m wall, 0.2 m thick, 2.5 m high, with a 0.9 m door gap from the floor to 2.1 m:
    # two wall pieces plus a lintel, one mesh of three solids
    wall = _mesh(_box(0, 0, 0, 1.5, 0.2, 2.5), _box(2.4, 0, 0, 4.0, 0.2, 2.5), _box(1.5, 0, 2.1, 2.4, 0.2, 2.5))
    fp = band_footprint(wall, 0.05, 1.0)
    assert fp.area == pytest.approx((4.0 - 0.9) * 0.2, abs=1e-6)
    assert not fp.contains(Point(1.95, 0.1))  # the robot passes through the door gap
    assert plan_footprint(wall).area == pytest.approx(4.0 * 0.2, abs=1e-6)  # the lintel closes the plan


def test_window_sill_inside_band_blocks_the_whole_wall():
    # the wall below a window at 0.9 m: the sill top lies inside a 1 m band
    wall = _mesh(_box(0, 0, 0, 3, 0.2, 0.9), _box(0, 0, 2.0, 3, 0.2, 2.5))
    assert band_footprint(wall, 0.05, 1.0).area == pytest.approx(0.6, abs=1e-6)
    assert band_footprint(wall, 1.0, 1.8) is None


def test_hollow_column_keeps_its_hole():
    outer = trimesh.creation.cylinder(radius=0.5, height=2.0, sections=64)
    inner = trimesh.creation.cylinder(radius=0.3, height=2.0, sections=64)
    inner.invert()  # a tube: outer skin outwards, inner skin inwards (still one closed shell pair)
    tube = _mesh(outer, inner)
    tube.vertices[:, 2] += 1.0
    fp = band_footprint(tube, 0.05, 1.0)
    ring = np.pi * (0.5**2 - 0.3**2)
    assert fp.area == pytest.approx(ring, rel=0.01)
    assert not fp.contains(Point(0, 0))


def test_room_of_walls_does_not_fill_the_room():
    # four walls in one mesh enclose a room: the section ring's inside is a hole, not solid
    walls = _mesh(_box(0, 0, 0, 5, 0.2, 2.5), _box(0, 3.8, 0, 5, 4, 2.5),
                  _box(0, 0.2, 0, 0.2, 3.8, 2.5), _box(4.8, 0.2, 0, 5, 3.8, 2.5))
    fp = band_footprint(walls, 0.05, 1.0)
    assert not fp.contains(Point(2.5, 2.0))
    assert fp.area == pytest.approx(5 * 4 - 4.6 * 3.6, abs=1e-4)


def test_open_vertical_surface_becomes_a_thin_strip():
    # a single glass pane modelled as one vertical quad (no thickness, not watertight)
    v = np.array([[0, 0, 0], [2, 0, 0], [2, 0, 2], [0, 0, 2]], float)
    pane = Mesh(v, np.array([[0, 1, 2], [0, 2, 3]]))
    fp = band_footprint(pane, 0.05, 1.0)
    assert fp is not None and fp.intersects(shapely.LineString([(1, -0.1), (1, 0.1)]))
    assert 0 < fp.area < 2 * 0.05
    assert plan_footprint(pane) is None  # no plan area at all


def test_open_box_without_top_still_blocks():
    # a bin: bottom and four sides, no lid (not watertight); the band cuts only its sides
    bin_ = _box(0, 0, 0, 1, 1, 1.2)
    keep = bin_.face_normals[:, 2] < 0.9  # drop the top faces
    mesh = Mesh(np.asarray(bin_.vertices, float), np.asarray(bin_.faces[keep], np.int64))
    fp = band_footprint(mesh, 0.05, 1.0)
    assert fp.area == pytest.approx(1.0, abs=0.05)
    assert fp.contains(Point(0.5, 0.5))


def test_sloped_ramp_blocks_where_it_is_inside_the_band():
    # a solid wedge rising 2 m over 4 m along x, 1 m wide in y
    corners = [(x, y, z) for (x, z) in ((0, 0), (4, 0), (4, 2)) for y in (0, 1)]
    ramp = trimesh.convex.convex_hull(np.array(corners, float))
    fp = band_footprint(Mesh(np.asarray(ramp.vertices, float), np.asarray(ramp.faces, np.int64)), 0.05, 1.0)
    xmin, ymin, xmax, ymax = fp.bounds
    assert xmin == pytest.approx(0.1, abs=1e-6)  # height 0.05 at x = 0.1: nothing below it
    assert xmax == pytest.approx(4.0, abs=1e-6)  # a solid wedge: under the high end it is still solid
    assert (ymax - ymin) == pytest.approx(1.0, abs=1e-6)
