"""Path metrics: length, ADO, clearance, closest approach to each object."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from .grid import Grid


def path_length_cells(path: np.ndarray) -> float:
    """Sum of step lengths (1 or sqrt 2) along a (N, 2) cell path.

    Examples
    --------
    >>> round(path_length_cells(np.array([[0, 0], [1, 1], [1, 2]])), 4)
    2.4142
    """
    if len(path) < 2:
        return 0.0
    return float(np.hypot(*np.diff(path.astype(np.float64), axis=0).T).sum())


def average_distance_to_obstacle(path: np.ndarray, clearance: np.ndarray) -> float:
    """ADO as the paper defines it: the mean over path cells of the distance (m) to the nearest
    non-walkable cell. ``clearance`` is :func:`bimnav.floorplan.clearance_map` of the *real*
    (not inflated) walkable mask.

    Examples
    --------
    >>> c = np.array([[1.0, 2.0, 3.0]])
    >>> average_distance_to_obstacle(np.array([[0, 0], [0, 2]]), c)
    2.0
    """
    if len(path) == 0:
        return float("nan")
    return float(clearance[path[:, 0], path[:, 1]].mean())


def closest_approaches(grid: Grid, path: np.ndarray, object_ids: list[int], dangers: Mapping[int, float],
                       within_m: float = 10.0) -> list[dict[str, Any]]:
    """For each object, the closest the path comes to it (metres between cell centres).

    Objects farther than ``within_m`` from every path cell are left out. Sorted by danger,
    most dangerous first, then by distance.
    """
    if len(path) == 0 or not object_ids:
        return []
    wanted = np.zeros(len(grid.objects) + 1, dtype=bool)
    wanted[[i for i in object_ids if 0 <= i < len(grid.objects)]] = True
    # only cells within within_m of the path's bounding box can count: look there, not over the whole floor
    pad = int(np.ceil(within_m / grid.resolution)) + 1
    r0, c0 = np.maximum(path.min(axis=0) - pad, 0)
    r1, c1 = np.minimum(path.max(axis=0) + pad + 1, grid.shape)
    window = grid.labels[r0:r1, c0:c1]
    cells = np.argwhere((window >= 0) & wanted[np.clip(window, 0, len(grid.objects))]) + np.array([r0, c0])
    if len(cells) == 0:
        return []
    tree = cKDTree(path)
    dist, idx = tree.query(cells, distance_upper_bound=within_m / grid.resolution)
    labels = grid.labels[cells[:, 0], cells[:, 1]]
    found = np.isfinite(dist)
    out = []
    for obj_id in np.unique(labels[found]):
        sel = np.flatnonzero(found & (labels == obj_id))
        best = sel[np.argmin(dist[sel])]
        obj = grid.objects[int(obj_id)]
        x, y = grid.cell_to_world(path[idx[best]])
        out.append({
            "id": int(obj_id),
            "family": obj.family,
            "name": obj.name,
            "ifc_class": obj.ifc_class,
            "danger": round(float(dangers.get(int(obj_id), 0.0)), 4),
            "closest_m": round(float(dist[best]) * grid.resolution, 4),
            "at": [round(float(x), 4), round(float(y), 4)],
        })
    out.sort(key=lambda r: (-r["danger"], r["closest_m"]))
    return out


def path_metrics(grid: Grid, path: np.ndarray, clearance: np.ndarray) -> dict[str, float]:
    """Length (m), ADO (m) and minimum clearance (m) of a cell path."""
    if len(path) == 0:
        return {"path_length_m": math.nan, "ado_m": math.nan, "min_clearance_m": math.nan, "cells": 0}
    along = clearance[path[:, 0], path[:, 1]]
    return {
        "path_length_m": path_length_cells(path) * grid.resolution,
        "ado_m": float(along.mean()),
        "min_clearance_m": float(along.min()),
        "cells": int(len(path)),
    }


HAZARD_DANGER = 0.7
"""Objects at least this dangerous count for ``hazard_clearance_m``."""


def exposure_field(grid: Grid, coefficients: dict[int, float], decay_m: float, epsilon: float = 1e-4) -> np.ndarray:
    """``sum_i c_i exp(-d_i / decay)`` per cell over the objects of ``coefficients`` (metres to each object).

    Unsmoothed, ``k_rep = 1``; the floor boundary (id ``len(grid.objects)``) is left out: exposure
    measures what the objects' dangers say, not the edge of the map.

    Examples
    --------
    >>> g = Grid(1.0, (0.0, 0.0), np.ones((1, 4), bool), np.array([[0, -1, -1, -1]]), objects=[None])
    >>> np.round(exposure_field(g, {0: 1.0}, 1.0).astype(float), 3).tolist()
    [[1.0, 0.368, 0.135, 0.05]]
    """
    from .fields import repulsive_field

    coeffs = {i: c for i, c in coefficients.items() if 0 <= i < len(grid.objects) and c > 0}
    return repulsive_field(grid.labels, coeffs, grid.resolution, k_rep=1.0, decay=decay_m, epsilon=epsilon)


def path_exposure_m(path: np.ndarray, field: np.ndarray, resolution: float) -> float:
    """Exposure of a cell path in metres: ``sum(step_m * field[entered cell])``, the integral of the
    field along the path (what the detour-budget search minimises).

    Examples
    --------
    >>> path_exposure_m(np.array([[0, 0], [0, 1], [0, 2]]), np.array([[0.0, 1.0, 2.0]]), 0.5)
    1.5
    """
    from .search.budget import path_exposure

    return path_exposure(path, field) * resolution


def hazard_clearance(grid: Grid, path: np.ndarray, coefficients: Mapping[int, float],
                     threshold: float = HAZARD_DANGER) -> float | None:
    """Smallest distance (m, cell centres) from the path to any object with danger >= ``threshold``; None if none.

    Examples
    --------
    >>> g = Grid(1.0, (0.0, 0.0), np.ones((1, 4), bool), np.array([[0, -1, -1, -1]]), objects=[None])
    >>> hazard_clearance(g, np.array([[0, 2], [0, 3]]), {0: 0.9}), hazard_clearance(g, np.array([[0, 3]]), {0: 0.1})
    (2.0, None)
    """
    ids = [i for i, c in coefficients.items() if 0 <= i < len(grid.objects) and c >= threshold]
    if not ids or len(path) == 0:
        return None
    wanted = np.zeros(len(grid.objects) + 1, dtype=bool)
    wanted[ids] = True
    cells = np.argwhere((grid.labels >= 0) & wanted[np.clip(grid.labels, 0, len(grid.objects))])
    if len(cells) == 0:
        return None
    dist, _ = cKDTree(path).query(cells)
    return float(dist.min()) * grid.resolution
