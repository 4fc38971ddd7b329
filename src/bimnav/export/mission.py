"""A floor, or a planned mission, as Nav2-ready files: map, danger mask and filters, objects, path.

See docs/nav2.md.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._files import moved, staged_output
from ..fields import FieldParams, object_coefficients
from ..grid import Grid
from ..mission import Plan
from . import geojson, nav2

DEFAULT_MIN_SPEED_PERCENT = 30.0


def export_floor(out_dir: str | Path, grid: Grid, dangers: Mapping[str, float] | None,
                 params: FieldParams | None = None, families: Sequence[Mapping[str, Any]] = (), *,
                 potential: np.ndarray | None = None, coefficients: Mapping[int, float] | None = None,
                 min_speed_percent: float = DEFAULT_MIN_SPEED_PERCENT) -> dict[str, Path]:
    """Write the map, the danger mask with its filter parameters, and objects.geojson.

    Parameters
    ----------
    out_dir
        Output folder (created).
    grid
        The floor plan.
    dangers
        ``{family: danger}``; None gives every object ``params.default_danger`` (uniform).
    params
        Field settings: ``k_rep`` scales the mask, ``decay_m`` and smoothing shape it.
    families
        Danger table rows (``family``, ``danger``, ``reason``, ``source``) for objects.geojson.
    potential, coefficients
        A repulsive potential and its coefficients already computed (e.g. a plan's), instead of
        computing them from ``dangers``.

    Returns
    -------
    dict
        ``map_yaml``, ``map_pgm``, ``mask_yaml``, ``mask_pgm``, ``filter_info``,
        ``costmap_filters``, ``objects_geojson`` -> path.

    The files are staged and moved in together (:func:`bimnav._files.staged_output`), so a
    failed export leaves no map without its mask.
    """
    with staged_output(out_dir, last=("map.yaml",)) as stage:
        files = write_floor_files(stage, grid, dangers, params, families, potential=potential,
                                  coefficients=coefficients, min_speed_percent=min_speed_percent)
    return moved(files, stage, out_dir)


def write_floor_files(out: Path, grid: Grid, dangers: Mapping[str, float] | None,
                      params: FieldParams | None = None, families: Sequence[Mapping[str, Any]] = (), *,
                      potential: np.ndarray | None = None, coefficients: Mapping[int, float] | None = None,
                      min_speed_percent: float = DEFAULT_MIN_SPEED_PERCENT) -> dict[str, Path]:
    """:func:`export_floor`'s files written straight into an existing folder (no staging)."""
    params = params or FieldParams()
    if coefficients is None:
        coefficients = object_coefficients(grid, dangers, params.default_danger, params.boundary_danger)
    if potential is None:
        potential = nav2.danger_potential(grid, coefficients, params)
    files: dict[str, Path] = {}
    with nav2.output_errors(out):
        files.update(nav2.write_map(out, grid))
        files.update(nav2.write_danger_mask(out, grid, potential, params.k_rep, min_speed_percent=min_speed_percent))
        files["objects_geojson"] = geojson.write_objects(out / "objects.geojson", grid, coefficients, families)
    return files


def export_mission(out_dir: str | Path, grid: Grid, plan: Plan, families: Sequence[Mapping[str, Any]],
                   dangers: Mapping[str, float] | None, field_params: FieldParams | None = None) -> dict[str, Path]:
    """:func:`export_floor` plus the plan's path as nav_msgs/Path (YAML, JSON), waypoints.csv and path.geojson.

    The mask is the field the plan searched (its coefficients, smoothing and ``k_rep``); a plan
    without a field (naive A*) gets the mask of ``dangers`` with ``field_params`` (the mission's).
    Staged like :func:`export_floor`.
    """
    with staged_output(out_dir, last=("map.yaml",)) as stage:
        files = write_mission_files(stage, grid, plan, families, dangers, field_params)
    return moved(files, stage, out_dir)


def write_mission_files(out: Path, grid: Grid, plan: Plan, families: Sequence[Mapping[str, Any]],
                        dangers: Mapping[str, float] | None, field_params: FieldParams | None = None
                        ) -> dict[str, Path]:
    """:func:`export_mission`'s files written straight into an existing folder (no staging)."""
    if plan.fields is not None:
        files = write_floor_files(out, grid, dangers, plan.fields.params, families,
                                  potential=plan.fields.repulsive_smoothed, coefficients=plan.coefficients)
    else:
        files = write_floor_files(out, grid, dangers, field_params, families)
    waypoints = np.asarray(plan.waypoints, dtype=np.float64)
    props = {"planner": plan.planner, "storey": grid.storey, "waypoints": int(len(waypoints)),
             "length_m": round(float(plan.metrics["path_length_m"]), 6)}
    with nav2.output_errors(out):
        files.update(nav2.write_path(out, waypoints))
        files["path_geojson"] = geojson.write_path(out / "path.geojson", waypoints, props)
    return files
