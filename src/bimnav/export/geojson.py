"""GeoJSON of a floor plan's objects and of a path, in the map frame's local metres.

Coordinates are world metres (x right, y up) of the map frame, not WGS84 longitude/latitude;
each collection says so in a foreign member ``"bimnav_frame"``. Objects are the polygons of the
cells they occupy on the floor plan (what the planner saw, the same for every input format).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.geometry import mapping

from .._files import write_text
from ..grid import Grid

FRAME = {"frame_id": "map", "units": "m", "note": "local map-frame metres, not WGS84"}
DIGITS = 6


def cells_geometry(mask: np.ndarray, grid: Grid, offset: tuple[int, int] = (0, 0)):
    """The union of the cells set in ``mask`` as a shapely (Multi)Polygon in metres.

    ``mask`` is the window of the grid whose top-left cell is ``offset`` (row, col) (the whole
    grid by default). Each row's runs of cells become one box; boxes share exact corner
    coordinates, so their union is clean.

    Examples
    --------
    >>> g = Grid(1.0, (0.0, 0.0), np.ones((2, 3), bool), np.full((2, 3), -1))
    >>> m = np.array([[True, True, False], [True, False, False]])
    >>> cells_geometry(m, g).area
    3.0
    """
    m = np.asarray(mask, dtype=bool)
    rows = grid.shape[0]
    padded = np.zeros((m.shape[0], m.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = m
    edges = np.diff(padded, axis=1)
    r_start, c_start = np.nonzero(edges == 1)
    r_stop, c_stop = np.nonzero(edges == -1)  # same order: row-major, runs alternate start/stop
    if r_start.size == 0:
        return shapely.Polygon()
    r_start, r_stop = r_start + offset[0], r_stop + offset[0]
    c_start, c_stop = c_start + offset[1], c_stop + offset[1]
    res = grid.resolution
    x0, y0 = grid.origin
    boxes = shapely.box(x0 + c_start * res, y0 + (rows - r_start - 1) * res,
                        x0 + c_stop * res, y0 + (rows - r_stop) * res)
    return shapely.simplify(shapely.union_all(boxes), 0.0)


def _rounded(coords: Any) -> Any:
    if isinstance(coords, (list, tuple)):
        if coords and isinstance(coords[0], (int, float)):
            return [round(float(v), DIGITS) + 0.0 for v in coords]
        return [_rounded(c) for c in coords]
    return coords


def geometry_dict(geom) -> dict[str, Any]:
    """A GeoJSON geometry object with coordinates rounded to micrometres."""
    g = mapping(geom)
    return {"type": g["type"], "coordinates": _rounded(g["coordinates"])}


def collection(features: Sequence[Mapping[str, Any]], **members: Any) -> dict[str, Any]:
    """A FeatureCollection with the frame note and any extra foreign members."""
    return {"type": "FeatureCollection", "bimnav_frame": FRAME, **members, "features": list(features)}


def object_features(grid: Grid, coefficients: Mapping[int, float],
                    families: Sequence[Mapping[str, Any]] = ()) -> list[dict[str, Any]]:
    """One Feature per object present on the floor plan (cells labelled with it), in id order.

    Properties: id, family, name, role, ifc_class, global_id, storey, state, ``danger`` (the
    coefficient its repulsive potential used; None when it emits none, e.g. an open door),
    and the family's assessed ``family_danger``, ``reason`` and ``source`` when ``families`` has them.
    """
    by_family = {str(f.get("family")): f for f in families}
    labels = grid.labels
    present = np.unique(labels[labels >= 0]).tolist()
    boxes = _label_boxes(labels, present)
    out = []
    for obj_id in present:
        if obj_id >= len(grid.objects):
            continue
        obj = grid.objects[obj_id]
        rs, cs = boxes[obj_id]
        window = labels[rs, cs] == obj_id
        geom = cells_geometry(window, grid, (rs.start, cs.start))
        fam = by_family.get(obj.family, {})
        danger = coefficients.get(obj_id)
        out.append({"type": "Feature", "id": int(obj_id), "geometry": geometry_dict(geom), "properties": {
            "id": int(obj_id), "family": obj.family, "name": obj.name, "role": obj.role,
            "ifc_class": obj.ifc_class, "global_id": obj.global_id, "storey": obj.storey, "state": obj.state,
            "danger": None if danger is None else round(float(danger), 6),
            "family_danger": fam.get("danger"), "reason": fam.get("reason"), "source": fam.get("source"),
            "cells": int(window.sum()), "area_m2": round(float(geom.area), DIGITS)}})
    return out


def _label_boxes(labels: np.ndarray, ids: Sequence[int]) -> dict[int, tuple[slice, slice]]:
    from scipy import ndimage

    boxes = ndimage.find_objects(np.where(labels >= 0, labels + 1, 0))
    return {i: boxes[i] for i in ids if i < len(boxes) and boxes[i] is not None}


def path_features(waypoints: np.ndarray, properties: Mapping[str, Any] | None = None) -> list[dict[str, Any]]:
    """The path as a LineString Feature, plus Point Features for its start and goal."""
    p = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    line = p if len(p) > 1 else np.vstack([p, p])
    coords = _rounded(line.tolist())
    props = dict(properties or {})
    return [
        {"type": "Feature", "geometry": {"type": "LineString", "coordinates": coords},
         "properties": {"kind": "path", **props}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": coords[0]}, "properties": {"kind": "start"}},
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": coords[-1]}, "properties": {"kind": "goal"}},
    ]


def geojson_text(doc: Mapping[str, Any]) -> str:
    """A FeatureCollection as JSON text with one feature per line (compact, yet diff-friendly)."""
    head = {k: v for k, v in doc.items() if k != "features"}
    lines = [json.dumps(f, ensure_ascii=False, allow_nan=False) for f in doc.get("features", [])]
    opening = json.dumps(head, ensure_ascii=False, allow_nan=False)[:-1]
    return opening + ', "features": [\n' + ",\n".join(lines) + "\n]}\n"


def write_objects(path: str | Path, grid: Grid, coefficients: Mapping[int, float],
                  families: Sequence[Mapping[str, Any]] = ()) -> Path:
    """``objects.geojson``: every object on the floor plan with its danger."""
    doc = collection(object_features(grid, coefficients, families), storey=grid.storey, resolution_m=grid.resolution)
    return write_text(path, geojson_text(doc))


def write_path(path: str | Path, waypoints: np.ndarray, properties: Mapping[str, Any] | None = None) -> Path:
    """``path.geojson``: the path LineString with its start and goal."""
    return write_text(path, geojson_text(collection(path_features(waypoints, properties))))
