"""``bimnav export``: a storey as Nav2-ready files (map, danger mask, filter parameters, objects).

``bimnav plan ... --export nav2`` adds the planned path (``path_nav2.yaml`` / ``.json``,
``waypoints.csv``, ``path.geojson``). See docs/nav2.md.
"""

from __future__ import annotations

import argparse

from ..export import nav2
from ..export.mission import DEFAULT_MIN_SPEED_PERCENT, export_floor
from .common import add_model_options, add_planner_options, mission_config, progress_printer
from .mission import prepare


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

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
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    config = mission_config(args)
    nav2.filter_info_params(min_speed_percent=args.min_speed_percent)  # refuse a bad value before loading
    floor = prepare(args, config, say)
    say(f"writing Nav2 files to {args.out}")
    files = export_floor(args.out, floor.grid, floor.danger_of, config.fields, floor.danger_rows,
                         min_speed_percent=args.min_speed_percent)
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0
