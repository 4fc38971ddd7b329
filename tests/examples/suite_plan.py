"""Independent geometry helpers for the suite tests: IfcOpenShell meshes, plan cuts, a raster.

Deliberately does not use bimnav's own loader or planners: the suite files are checked with
IfcOpenShell, trimesh, shapely and scipy directly.
"""

from __future__ import annotations

import math
from pathlib import Path

import ifcopenshell
import ifcopenshell.geom
import numpy as np
import scipy.sparse
import scipy.sparse.csgraph
import shapely
import trimesh
from shapely.geometry import Polygon
from shapely.ops import unary_union


def world_meshes(path: Path) -> tuple[ifcopenshell.file, dict[int, trimesh.Trimesh], list[str]]:
    """Triangulate every product with world coordinates; return the file, meshes by step id, errors."""
    ifcopenshell.get_log()  # reading the log clears it: keep only what opening and meshing report
    model = ifcopenshell.open(str(path))
    settings = ifcopenshell.geom.settings()
    settings.set("use-world-coords", True)
    iterator = ifcopenshell.geom.iterator(settings, model, 1)
    meshes: dict[int, trimesh.Trimesh] = {}
    if iterator.initialize():
        while True:
            shape = iterator.get()
            verts = np.asarray(shape.geometry.verts, dtype=float).reshape(-1, 3)
            faces = np.asarray(shape.geometry.faces, dtype=np.int64).reshape(-1, 3)
            meshes[shape.id] = trimesh.Trimesh(verts, faces, process=False)
            if not iterator.next():
                break
    errors = [str(line) for line in ifcopenshell.get_log().splitlines() if "ERROR" in line.upper()]
    return model, meshes, errors


def plan_cut(mesh: trimesh.Trimesh, z: float) -> shapely.Geometry:
    """The horizontal section of ``mesh`` at height ``z`` as shapely polygons (empty if none)."""
    lines = trimesh.intersections.mesh_plane(mesh, plane_normal=[0, 0, 1], plane_origin=[0, 0, z])
    if len(lines) == 0:
        return Polygon()
    # Round so that the ends of neighbouring segments coincide exactly before polygonising.
    segments = shapely.linestrings(np.round(lines[:, :, :2], 6))
    return unary_union(list(shapely.ops.polygonize(unary_union(segments))))


def band_footprint(mesh: trimesh.Trimesh, z_low: float, z_high: float) -> shapely.Geometry:
    """What a robot moving between ``z_low`` and ``z_high`` bumps into: the union of plan cuts.

    Cuts at 9 evenly spaced heights and just below and above every vertex height inside the band:
    a section only changes shape at a vertex height, so thin horizontal parts (the chair's 3 cm
    seat at 0.42-0.45 m) cannot fall between two samples.
    """
    levels = np.unique(np.round(mesh.vertices[:, 2], 6))
    levels = levels[(levels > z_low) & (levels < z_high)]
    heights = np.concatenate([np.linspace(z_low, z_high, 9), levels - 1e-4, levels + 1e-4])
    heights = np.unique(np.clip(heights, z_low, z_high))
    return unary_union([plan_cut(mesh, float(z)) for z in heights])


def outline(mesh: trimesh.Trimesh) -> shapely.Geometry:
    """The plan outline of ``mesh`` at any height: the convex hull of its vertices seen from above."""
    return shapely.MultiPoint(mesh.vertices[:, :2]).convex_hull


def oriented_rectangle(geometry: shapely.Geometry) -> tuple[float, float, float]:
    """Short side, long side and heading of the long side (degrees in [-90, 90)) of the
    minimum rotated rectangle around ``geometry`` -- a size that does not depend on rotation."""
    rect = shapely.minimum_rotated_rectangle(geometry)
    edges = np.diff(np.asarray(rect.exterior.coords)[:3], axis=0)
    lengths = np.hypot(*edges.T)
    dx, dy = edges[int(np.argmax(lengths))]
    heading = (math.degrees(math.atan2(dy, dx)) + 90.0) % 180.0 - 90.0
    return float(lengths.min()), float(lengths.max()), heading


def angle_between_axes(a: float, b: float, period: float = 180.0) -> float:
    """Smallest difference (degrees) between two axis directions, which repeat every ``period``."""
    d = (a - b) % period
    return min(d, period - d)


def rasterise(geometry: shapely.Geometry, extent: tuple[float, float, float, float], resolution: float) -> np.ndarray:
    """Boolean mask (row 0 = north) of cells whose centre lies in ``geometry``."""
    x0, y0, x1, y1 = extent
    xs = x0 + (np.arange(round((x1 - x0) / resolution)) + 0.5) * resolution
    ys = y1 - (np.arange(round((y1 - y0) / resolution)) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    return shapely.contains_xy(geometry, gx, gy)


def cell_of(point, extent: tuple[float, float, float, float], resolution: float) -> tuple[int, int]:
    """(row, col) of the cell holding world ``point`` (row 0 = north)."""
    x0, _, _, y1 = extent
    return int((y1 - point[1]) / resolution), int((point[0] - x0) / resolution)


def dijkstra_8(cost: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """Shortest 8-connected path (scipy's Dijkstra); a step costs its length times its cells' mean cost.

    ``cost`` is ``inf`` on blocked cells; diagonal steps may not cut a blocked corner. A plain
    reference, independent of bimnav's planners.
    """
    rows, cols = cost.shape
    free = np.isfinite(cost)
    index = np.arange(rows * cols).reshape(rows, cols)
    sources, targets, weights = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = max(0, -dr), rows - max(0, dr)
        c0, c1 = max(0, -dc), cols - max(0, dc)
        a = (slice(r0, r1), slice(c0, c1))
        b = (slice(r0 + dr, r1 + dr), slice(c0 + dc, c1 + dc))
        ok = free[a] & free[b]
        if dr and dc:  # both orthogonal neighbours must be free too
            ok &= free[r0 + dr : r1 + dr, c0:c1] & free[r0:r1, c0 + dc : c1 + dc]
        w = math.hypot(dr, dc) * 0.5 * (cost[a] + cost[b])
        sources.append(index[a][ok])
        targets.append(index[b][ok])
        weights.append(w[ok])
    graph = scipy.sparse.coo_matrix(
        (np.concatenate(weights), (np.concatenate(sources), np.concatenate(targets))), shape=(rows * cols,) * 2
    ).tocsr()
    s, g = index[start], index[goal]
    dist, pred = scipy.sparse.csgraph.dijkstra(graph, directed=False, indices=s, return_predecessors=True)
    if not np.isfinite(dist[g]):
        return None
    path = [g]
    while path[-1] != s:
        path.append(pred[path[-1]])
    return [divmod(int(i), cols) for i in path[::-1]]


def path_length(path: list[tuple[int, int]], resolution: float) -> float:
    cells = np.asarray(path, dtype=float)
    return float(np.hypot(*np.diff(cells, axis=0).T).sum() * resolution)
