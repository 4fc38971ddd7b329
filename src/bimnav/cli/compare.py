"""``bimnav compare``: several planners on one mission, printed as a table like the paper's."""

from __future__ import annotations

import argparse
import json

from ..compare import VARIANTS, ratios, results_table, run_variants
from ..report.write import write_outputs
from .common import (add_mission_options, add_model_options, add_planner_options, field_params, load_floorplan,
                     progress_printer, search_params)
from .mission import assess_floor, print_families

DEFAULT_SET = "astar,mha,mha_smooth,mha_danger,cost"


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("compare", help="run several planners on one mission and print a results table",
                       description="Plan the same mission with several planners and compare length, ADO and clearance.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--planners", default=DEFAULT_SET,
                   help=f"comma-separated variants from {', '.join(VARIANTS)} (default {DEFAULT_SET})")
    p.add_argument("--out", default=None, help="also write report.json, path.json (last planner), plan.png here")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--reproducible", action="store_true", help="write timings as 0 so repeated runs are byte-identical")
    add_mission_options(p)
    add_model_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def parse_variants(text: str):
    from ..errors import InputError

    names = [n.strip() for n in text.split(",") if n.strip()]
    unknown = [n for n in names if n not in VARIANTS]
    if unknown or not names:
        raise InputError(f"unknown planner(s) {', '.join(unknown) or '(none)'}", f"choose from {', '.join(VARIANTS)}")
    if "astar" not in names:
        names.insert(0, "astar")  # the baseline every ratio refers to
    return [VARIANTS[n] for n in names]


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    fp, sp = field_params(args), search_params(args)
    variants = parse_variants(args.planners)
    scene, grid = load_floorplan(args, say)
    dangers, families = assess_floor(args, scene, grid, say)
    plans = run_variants(grid, args.start, args.goal, variants, dangers=dangers, robot_radius=args.robot_radius,
                         field_params=fp, search_params=sp, progress=say)
    baseline = plans[0]
    if args.out:
        mission = {"model": str(args.model), "start": list(args.start), "goal": list(args.goal),
                   "robot_radius_m": args.robot_radius}
        write_outputs(args.out, grid, plans, plans[-1], families, mission, reproducible=args.reproducible,
                      field_figures=True)
    if args.json:
        rows = [{**p.summary(), **ratios(p, baseline)} for p in plans]
        print(json.dumps({"results": rows, "families": families}, indent=2, allow_nan=False))
        return 0
    print_families(families)
    print()
    print(results_table(plans))
    return 0
