"""``bimnav compare``: several planners on one mission, printed as a table like the paper's."""

from __future__ import annotations

import argparse
import json

from ..errors import InputError
from ..mission import BASELINE, COMPARE_PLANNERS, PLANNERS, plan_floor
from ..mission.compare import ratios, results_table
from ..mission.run import MissionResult
from ..report.write import write_outputs
from .common import (add_mission_options, add_model_options, add_output_options, add_planner_options,
                     mission_config, print_plan_warnings, progress_printer)
from .mission import prepare, print_families

DEFAULT_SET = ",".join(COMPARE_PLANNERS)


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("compare", help="run several planners on one mission and print a results table",
                       description="Plan the same mission with several planners and compare length, ADO and clearance.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--planners", default=DEFAULT_SET,
                   help=f"comma-separated planners from {', '.join(PLANNERS)} (default {DEFAULT_SET}); "
                        f"{BASELINE} is always run first, as the baseline")
    p.add_argument("--out", default=None, help="also write report.json, path.json (last planner), plan.png here")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    add_mission_options(p)
    add_model_options(p)
    add_output_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def parse_planners(text: str) -> tuple[str, ...]:
    """``"mha,cost"`` -> ``("mha", "cost")``, each checked against the planner table."""
    names = tuple(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))
    unknown = [n for n in names if n not in PLANNERS]
    if unknown or not names:
        raise InputError(f"unknown planner(s) {', '.join(unknown) or '(none)'}", f"choose from {', '.join(PLANNERS)}")
    return names


def with_budget(planners: tuple[str, ...], args: argparse.Namespace) -> tuple[str, ...]:
    """``planners`` plus ``budget`` when ``--max-detour`` is given."""
    if getattr(args, "max_detour", None) is not None and "budget" not in planners:
        return (*planners, "budget")
    return planners


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    config = mission_config(args, planners=with_budget(parse_planners(args.planners), args))
    floor = prepare(args, config, say)
    result = MissionResult(config=config, floor=floor, start=args.start, goal=args.goal,
                           plans=plan_floor(floor, args.start, args.goal, config, say))
    plans = result.plans
    if args.out:
        write_outputs(args.out, result, field_figures=True)
    print_plan_warnings(plans)
    if args.json:
        rows = [{**p.summary(), **ratios(p, plans[0])} for p in plans]
        print(json.dumps({"results": rows, "families": floor.danger_rows}, indent=2, allow_nan=False))
        return 0
    print_families(floor.danger_rows)
    print()
    print(results_table(plans))
    return 0
