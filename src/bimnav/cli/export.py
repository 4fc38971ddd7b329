"""``bimnav export``: a storey as Nav2-ready files (map, danger mask, filter parameters, objects).

``bimnav plan ... --export nav2`` calls :func:`export_mission` to add the planned path
(``path_nav2.yaml`` / ``.json``, ``waypoints.csv``, ``path.geojson``). See docs/nav2.md.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..fields import FieldParams
from ..grid import Grid
from ..io import geojson, nav2
from ..pipeline import object_coefficients
from ..report.files import ensure_dir
from .common import add_model_options, add_planner_options, field_params, load_floorplan, progress_printer

DEFAULT_MIN_SPEED_PERCENT = 30.0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export", help="write a storey as Nav2 files: map, danger mask, costmap filters, objects",
                       description="Write map.yaml/.pgm (map_server), danger_mask.yaml/.pgm with filter_info.yaml "
                                   "and costmap_filters.yaml (Nav2 KeepoutFilter / SpeedFilter) and "
                                   "objects.geojson for one storey of a model. See docs/nav2.md.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--out", default="bimnav-out/nav2", help="output folder (default bimnav-out/nav2)")
    p.add_argument("--min-speed-percent", type=float, default=DEFAULT_MIN_SPEED_PERCENT,
                   help="SpeedFilter: speed limit at the most dangerous mask value, %% of maximum (default 30)")
    add_model_options(p)
    add_planner_options(p)
    try:
        from .assess import add_assessor_options
    except ModuleNotFoundError as exc:  # the assess command is optional: uniform dangers without it
        if exc.name != f"{__package__}.assess":
            raise
    else:
        add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    fp = field_params(args)
    nav2.filter_info_params(min_speed_percent=args.min_speed_percent)  # refuse a bad value before loading
    scene, grid = load_floorplan(args, say)
    dangers: dict[str, float] | None = None
    families: list[dict[str, Any]] = []
    if hasattr(args, "assessor"):
        from .mission import assess_floor

        dangers, families = assess_floor(args, scene, grid, say)
    say(f"writing Nav2 files to {args.out}")
    files = export_floor(args.out, grid, dangers, fp, families, min_speed_percent=args.min_speed_percent)
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0


def export_floor(out_dir: str | Path, grid: Grid, dangers: Mapping[str, float] | None,
                 params: FieldParams = FieldParams(), families: Sequence[Mapping[str, Any]] = (), *,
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
    """
    if coefficients is None:
        coefficients = object_coefficients(grid, dangers, params.default_danger, params.boundary_danger)
    if potential is None:
        potential = nav2.danger_potential(grid, coefficients, params)
    out = ensure_dir(out_dir)
    files: dict[str, Path] = {}
    with nav2.output_errors(out):
        files.update(nav2.write_map(out, grid))
        files.update(nav2.write_danger_mask(out, grid, potential, params.k_rep, min_speed_percent=min_speed_percent))
        files["objects_geojson"] = geojson.write_objects(out / "objects.geojson", grid, coefficients, families)
    return files


def export_mission(out_dir: str | Path, grid: Grid, plan: Any, families: Sequence[Mapping[str, Any]],
                   dangers: Mapping[str, float] | None) -> dict[str, Path]:
    """:func:`export_floor` plus the plan's path as nav_msgs/Path (YAML, JSON), waypoints.csv and path.geojson.

    The mask is the field the plan searched (its coefficients, smoothing and ``k_rep``); a plan
    without a field (naive A*) gets the mask of ``dangers`` with default field settings.
    """
    fields = getattr(plan, "fields", None)
    if fields is not None:
        files = export_floor(out_dir, grid, dangers, fields.params, families,
                             potential=fields.repulsive_smoothed, coefficients=plan.coefficients)
    else:
        stored = plan.params.get("fields") if isinstance(getattr(plan, "params", None), dict) else None
        files = export_floor(out_dir, grid, dangers, FieldParams(**stored) if stored else FieldParams(), families)
    out = Path(out_dir)
    waypoints = np.asarray(plan.waypoints, dtype=np.float64)
    props = {"planner": plan.planner, "storey": grid.storey, "waypoints": int(len(waypoints)),
             "length_m": round(float(plan.metrics["path_length_m"]), 6) if "path_length_m" in plan.metrics else None}
    with nav2.output_errors(out):
        files.update(nav2.write_path(out, waypoints))
        files["path_geojson"] = geojson.write_path(out / "path.geojson", waypoints, props)
    return files
