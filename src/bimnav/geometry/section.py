"""Triangle meshes to 2-D plan footprints: the part inside a height band, or the whole plan.

A plain plane cut is not enough for a robot of some height: a table whose top lies inside
the band blocks its whole top, one whose top is above the band blocks only at its legs, and a
wall blocks its footprint minus the openings that cross the whole band. For a closed mesh the
footprint of the part between ``z_lo`` and ``z_hi`` is exactly

* the plan projection of the non-vertical triangles clipped to the band (tops, bottoms,
  slopes, sills and lintels inside the band), united with
* a horizontal cross-section taken anywhere inside the band (the solid parts that run through
  the whole band and so have only vertical faces there).

A few extra cross-sections make this robust to the non-watertight meshes common in IFC and
glTF files. Cuts are filled by the non-zero winding rule of their segments oriented by the face
normals, so a room enclosed by walls stays empty while overlapping solids merge; open section
lines (a single-surface glass panel) are kept as thin strips.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import shapely
import trimesh

from ..scene import Mesh

#: Section lines are snapped to this grid (metres) before noding, so cut rings close exactly.
GRID_SIZE = 1e-4
#: Half-width (metres) of the strip an open section line (a surface without thickness) becomes.
OPEN_LINE_HALF_WIDTH = 0.01
#: How many horizontal cross-sections to take inside the band (at least 1 is exact for closed meshes).
SECTION_LEVELS = 3
_MIN_AREA = 1e-9  # m^2: projected triangles smaller than this are vertical or degenerate
#: Identifies this algorithm in cache keys: a change to this file invalidates cached footprints.
ALGORITHM_ID = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()[:12]


def _projected_triangles(vertices: np.ndarray, faces: np.ndarray):
    """The union of the plan projections of the non-vertical triangles (None if there are none)."""
    if len(faces) == 0:
        return None
    tri = vertices[faces][:, :, :2]  # (M, 3, 2)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    keep = np.abs(area2) > 2 * _MIN_AREA
    if not keep.any():
        return None
    rings = np.concatenate([tri[keep], tri[keep][:, :1]], axis=1)  # closed rings (K, 4, 2)
    # a floating-point union is several times faster than a snapped one and robust in GEOS >= 3.9
    return shapely.union_all(shapely.polygons(rings))


def _winding_numbers(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Winding number of oriented segments ``(S, 2, 2)`` around each point ``(P, 2)`` (ray casting to +x)."""
    a, b = segments[:, 0], segments[:, 1]
    out = np.zeros(len(points), dtype=np.int64)
    for start in range(0, len(points), 256):  # chunks bound the (P, S) temporaries
        px = points[start:start + 256, 0:1]
        py = points[start:start + 256, 1:2]
        up = (a[:, 1] <= py) & (b[:, 1] > py)
        down = (b[:, 1] <= py) & (a[:, 1] > py)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_cross = a[:, 0] + (py - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
        right = x_cross > px
        out[start:start + 256] = (up & right).sum(axis=1) - (down & right).sum(axis=1)
    return out


def _solid_faces(segments: np.ndarray):
    """The plan area inside a cut, from segments oriented with the solid on their left.

    The cut lines are noded and polygonised; a face is solid where the oriented cut winds
    around it (non-zero rule), so a room enclosed by walls and the hole of a tube stay empty
    while overlapping solids merge. Lines that close no face (open surfaces) become thin strips.
    """
    lines = shapely.linestrings(segments)
    noded = shapely.union_all(lines, grid_size=GRID_SIZE)
    faces, cuts, dangles, invalid = shapely.polygonize_full([noded])
    parts = []
    face_list = np.asarray(shapely.get_parts(faces))
    if len(face_list):
        face_list = face_list[shapely.area(face_list) > _MIN_AREA]
    if len(face_list):
        probes = shapely.get_coordinates(shapely.point_on_surface(face_list))
        solid = face_list[_winding_numbers(probes, segments) != 0]
        if len(solid):
            parts.append(shapely.union_all(solid, grid_size=GRID_SIZE))
    loose = [g for g in (cuts, dangles, invalid) if not shapely.is_empty(g)]
    if loose:
        parts.append(shapely.buffer(shapely.union_all(loose), OPEN_LINE_HALF_WIDTH, quad_segs=2))
    return parts


def _cross_section(tmesh: trimesh.Trimesh, z: float):
    """The plan area enclosed by the mesh's cut at height ``z`` (list of geometries, maybe empty)."""
    segments, face_index = trimesh.intersections.mesh_plane(
        tmesh, plane_normal=[0.0, 0.0, 1.0], plane_origin=[0.0, 0.0, z], return_faces=True)
    if len(segments) == 0:
        return []
    seg = np.asarray(segments, dtype=float)[:, :, :2]
    direction = seg[:, 1] - seg[:, 0]
    keep = np.hypot(direction[:, 0], direction[:, 1]) > 0
    seg, direction, normal = seg[keep], direction[keep], tmesh.face_normals[np.asarray(face_index)[keep]][:, :2]
    if len(seg) == 0:
        return []
    # orient each segment so the face's outward normal is on its right: the solid is on its left
    flip = direction[:, 1] * normal[:, 0] - direction[:, 0] * normal[:, 1] < 0
    seg[flip] = seg[flip][:, ::-1]
    return _solid_faces(seg)


def _section_levels(z_lo: float, z_hi: float, vertex_z: np.ndarray) -> list[float]:
    """Cut heights inside the band, nudged off vertex heights so cuts are not degenerate."""
    span = z_hi - z_lo
    eps = min(1e-3, span / 10)
    levels = np.linspace(z_lo + eps, z_hi - eps, SECTION_LEVELS) if span > 2 * eps else np.array([0.5 * (z_lo + z_hi)])
    out = []
    for z in levels:
        for _ in range(5):
            if not np.any(np.abs(vertex_z - z) < 1e-6):
                break
            z += 1.3e-5
        out.append(float(z))
    return out


def _clip_to_band(vertices: np.ndarray, faces: np.ndarray, z_lo: float, z_hi: float):
    """The triangles of the mesh cut to ``z_lo <= z <= z_hi`` (vertices, faces)."""
    v, f = vertices, faces
    if v[:, 2].min() < z_lo:
        v, f = trimesh.intersections.slice_faces_plane(v, f, plane_normal=[0.0, 0.0, 1.0],
                                                       plane_origin=[0.0, 0.0, z_lo])[:2]
    if len(f) and v[:, 2].max() > z_hi:
        v, f = trimesh.intersections.slice_faces_plane(v, f, plane_normal=[0.0, 0.0, -1.0],
                                                       plane_origin=[0.0, 0.0, z_hi])[:2]
    return np.asarray(v, dtype=float), np.asarray(f, dtype=np.int64).reshape(-1, 3)


def _clean(geometry):
    if geometry is None or shapely.is_empty(geometry):
        return None
    geometry = shapely.make_valid(geometry)
    polys = [g for g in shapely.get_parts(geometry) if g.geom_type in ("Polygon", "MultiPolygon")]
    if not polys:
        return None
    merged = polys[0] if len(polys) == 1 else shapely.union_all(polys)
    return None if shapely.is_empty(merged) or merged.area <= _MIN_AREA else merged


def band_footprint(mesh: Mesh, z_lo: float, z_hi: float):
    """The plan footprint of the part of ``mesh`` between heights ``z_lo`` and ``z_hi``.

    Parameters
    ----------
    mesh
        Triangles in world metres (z up); need not be watertight.
    z_lo, z_hi
        The height band in world metres (``z_lo < z_hi``).

    Returns
    -------
    shapely Polygon / MultiPolygon or None
        None when no part of the mesh lies inside the band.

    Examples
    --------
    A 1 m cube standing on the floor, seen by a robot band 0.05..0.5 m:

    >>> import numpy as np, trimesh
    >>> box = trimesh.creation.box(extents=(1, 1, 1), transform=trimesh.transformations.translation_matrix((0, 0, 0.5)))
    >>> fp = band_footprint(Mesh(box.vertices, box.faces), 0.05, 0.5)
    >>> round(fp.area, 6)
    1.0
    >>> band_footprint(Mesh(box.vertices, box.faces), 1.5, 2.0) is None
    True
    """
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3)
    if len(faces) == 0 or not z_lo < z_hi:
        return None
    z_min, z_max = float(vertices[:, 2].min()), float(vertices[:, 2].max())
    if z_max < z_lo or z_min > z_hi:
        return None
    parts = []
    clipped_v, clipped_f = _clip_to_band(vertices, faces, z_lo, z_hi)
    projected = _projected_triangles(clipped_v, clipped_f)
    if projected is not None:
        parts.append(projected)
    tmesh = trimesh.Trimesh(vertices, faces, process=False, validate=False)
    for z in _section_levels(max(z_lo, z_min), min(z_hi, z_max), vertices[:, 2]):
        parts.extend(_cross_section(tmesh, z))
    if not parts:
        # only vertical surfaces without a closed outline: keep their traces as thin strips
        return _clean(_vertical_traces(clipped_v, clipped_f))
    return _clean(shapely.union_all(parts))


def _vertical_traces(vertices: np.ndarray, faces: np.ndarray):
    if len(faces) == 0:
        return None
    tri = vertices[faces][:, :, :2]
    lines = shapely.linestrings(np.concatenate([tri, tri[:, :1]], axis=1))
    return shapely.buffer(shapely.union_all(lines, grid_size=GRID_SIZE), OPEN_LINE_HALF_WIDTH, quad_segs=2)


def plan_footprint(mesh: Mesh):
    """The full plan projection of a mesh (for spaces and slabs), or None if it has no plan area.

    Examples
    --------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(2, 3, 0.2))
    >>> round(plan_footprint(Mesh(box.vertices, box.faces)).area, 6)
    6.0
    """
    vertices = np.asarray(mesh.vertices, dtype=float)
    faces = np.asarray(mesh.faces, dtype=np.int64).reshape(-1, 3)
    return _clean(_projected_triangles(vertices, faces))
