"""``bimnav plan``: one planner on one mission; writes report.json, path.json, plan.png."""

from __future__ import annotations

import argparse


from ..compare import VARIANTS, run_variants
from ..report.write import write_outputs
from .common import (add_mission_options, add_model_options, add_planner_options, field_params, load_floorplan,
                     progress_printer, search_params)
from .mission import assess_floor

PLANNER_VARIANT = {"astar": "astar", "mha": "mha_danger", "cost": "cost"}


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("plan", help="plan a path on a model and write its report, path and picture",
                       description="Plan a safe path from --start to --goal (world metres) on a model's storey.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--planner", choices=sorted(PLANNER_VARIANT), default="mha",
                   help="astar: naive A*; mha: danger-weighted Multi-Heuristic A* (default); cost: cost-aware A*")
    p.add_argument("--out", default="bimnav-out/plan", help="output folder (default bimnav-out/plan)")
    p.add_argument("--json", action="store_true", help="print report.json to stdout instead of a summary")
    p.add_argument("--reproducible", action="store_true", help="write timings as 0 so repeated runs are byte-identical")
    p.add_argument("--export", choices=["nav2"], action="append", default=[], help="also write Nav2-ready files")
    add_mission_options(p)
    add_model_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    fp, sp = field_params(args), search_params(args)
    scene, grid = load_floorplan(args, say)
    dangers, families = assess_floor(args, scene, grid, say)
    variant = VARIANTS[PLANNER_VARIANT[args.planner]]
    wanted = [variant] if variant.name == "astar" else [VARIANTS["astar"], variant]
    plans = run_variants(grid, args.start, args.goal, wanted, dangers=dangers, robot_radius=args.robot_radius,
                         field_params=fp, search_params=sp, progress=say)
    chosen = plans[-1]
    mission = {"model": str(args.model), "start": list(args.start), "goal": list(args.goal),
               "robot_radius_m": args.robot_radius}
    files = {}
    if args.export:  # before the report, so a failed export leaves no complete-looking report behind
        from .export import export_mission

        files.update(export_mission(args.out, grid, chosen, families, dangers))
    files.update(write_outputs(args.out, grid, plans, chosen, families, mission, reproducible=args.reproducible))
    if args.json:
        print(files["report"].read_text(encoding="utf-8"), end="")
        return 0
    m = chosen.metrics
    print(f"{variant.label}: {m['path_length_m']:.2f} m, ADO {m['ado_m']:.2f} m, min clearance "
          f"{m['min_clearance_m']:.2f} m, {m['expansions']} expansions, bound {m['bound']:.2f}, {m['time_s']:.3f} s")
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0



