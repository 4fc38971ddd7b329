"""``bimnav evaluate``: random missions on a model, safe planners against naive A*."""

from __future__ import annotations

import argparse
import json

from .._files import staged_output, write_json, write_text
from ..errors import InputError
from ..mission import PLANNERS
from ..mission.evaluate import DEFAULT_EVALUATED, evaluate, evaluation_table
from .common import add_model_options, add_planner_options, add_robot_option, mission_config, progress_printer
from .compare import parse_planners, with_budget
from .mission import prepare

DEFAULT_SAFE = ",".join(DEFAULT_EVALUATED)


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
                   help=f"safe planners from {', '.join(k for k in PLANNERS if k != 'astar')} (default {DEFAULT_SAFE})")
    add_robot_option(p)
    p.add_argument("--out", default=None, help="write evaluation.json, evaluation.txt and evaluation.png here")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    add_model_options(p)
    from .batch import add_scheduler_options

    add_scheduler_options(p, default="serial")
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if not 1 <= args.missions <= 10000:
        raise InputError("--missions must be between 1 and 10000")
    say = progress_printer(args.quiet)
    config = mission_config(args, planners=with_budget(parse_planners(args.planners), args))
    families = None
    if args.scheduler == "serial":
        floor = prepare(args, config, say)
        storey = floor.grid.storey
        families = floor.danger_rows
        ev = evaluate(floor, missions=args.missions, seed=args.seed, progress=say)
    else:
        from ..batch import evaluate_on

        say(f"planning {args.missions} missions on {args.scheduler}")
        ev, storey = evaluate_on(args.model, config, missions=args.missions, seed=args.seed,
                                 scheduler=args.scheduler, workers=args.workers)
    doc = ev.as_dict()
    doc.update({"model": str(args.model), "storey": storey, "seed": args.seed,
                "robot_radius_m": config.robot.radius_m})
    if families is not None:
        doc["families"] = families
    table = evaluation_table(ev)
    if args.out:
        from ..report.figures import evaluation_figure, save

        with staged_output(args.out, last=("evaluation.json",)) as stage:
            save(evaluation_figure(ev), stage / "evaluation.png")
            write_text(stage / "evaluation.txt", table + "\n")
            write_json(stage / "evaluation.json", doc)
    if args.json:
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(f"{args.model} — storey {storey!r}, {args.missions} missions, seed {args.seed}")
        print(table)
    return 0
