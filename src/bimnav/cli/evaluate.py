"""``bimnav evaluate``: random missions on a model, safe planners against naive A*."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..compare import VARIANTS
from ..evaluate import evaluate, evaluation_table
from ..report.files import ensure_dir, write_json, write_text
from .common import add_model_options, add_planner_options, field_params, load_floorplan, progress_printer, search_params
from .compare import parse_variants
from .mission import assess_floor

DEFAULT_SAFE = "mha_smooth,mha_danger"


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("evaluate", help="random missions: length and ADO ratios of safe planners over naive A*",
                       description="Plan N seeded random missions between walkable points in different spaces with "
                                   "naive A* and the safe planner(s); report median, p10 and p90 of the length and "
                                   "ADO ratios, clearance gains, failures and timings.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--missions", type=int, default=20, help="number of random missions (default 20)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--planners", default=DEFAULT_SAFE,
                   help=f"safe planners from {', '.join(v for v in VARIANTS if v != 'astar')} (default {DEFAULT_SAFE})")
    p.add_argument("--robot-radius", type=float, default=0.2, help="robot radius in metres (default 0.2)")
    p.add_argument("--out", default=None, help="write evaluation.json, evaluation.txt and evaluation.png here")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    add_model_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..errors import InputError

    if not 1 <= args.missions <= 10000:
        raise InputError("--missions must be between 1 and 10000")
    say = progress_printer(args.quiet)
    variants = [v for v in parse_variants(args.planners) if v.name != "astar"]
    fp, sp = field_params(args), search_params(args)
    scene, grid = load_floorplan(args, say)
    dangers, _ = assess_floor(args, scene, grid, say)
    spaces = [o for o in scene.on_storey(grid.storey) if o.role == "space"]
    ev = evaluate(grid, spaces, missions=args.missions, seed=args.seed, variants=variants, dangers=dangers,
                  robot_radius=args.robot_radius, field_params=fp, search_params=sp, progress=say)
    doc = ev.as_dict()
    doc.update({"model": str(args.model), "storey": grid.storey, "seed": args.seed, "robot_radius_m": args.robot_radius})
    table = evaluation_table(ev)
    if args.out:
        out = ensure_dir(args.out)
        write_json(Path(out) / "evaluation.json", doc)
        write_text(Path(out) / "evaluation.txt", table + "\n")
        from ..report.figures import evaluation_figure, save

        save(evaluation_figure(ev), Path(out) / "evaluation.png")
    if args.json:
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(f"{args.model} — storey {grid.storey!r}, {args.missions} missions, seed {args.seed}")
        print(table)
    return 0
