"""``bimnav plan``: one planner on one mission; writes report.json, path.json, plan.png, explanation.md."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..mission import PLANNERS, run_mission
from ..report.write import write_outputs
from .common import (
    add_mission_options,
    add_model_options,
    add_output_options,
    add_planner_options,
    add_route_options,
    mission_config,
    print_plan_warnings,
    progress_printer,
)
from .mission import prepare


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("plan", help="plan a path on a model and write its report, path and picture",
                       description="Plan a safe path from --start to --goal (world metres) on a model's storey.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--planner", choices=list(PLANNERS), default=None,
                   help="mha: danger-weighted Multi-Heuristic A* (default; 'budget' when --max-detour is given); "
                        "astar: naive A*; cost: cost-aware A*; budget: least exposure within --max-detour; "
                        "nav2: Nav2's inflation costmap + Smac 2D; "
                        "mha_smoothed / mha_unsmoothed: MHA* with every object at the default danger")
    p.add_argument("--out", default="bimnav-out/plan", help="output folder (default bimnav-out/plan)")
    p.add_argument("--json", action="store_true", help="print report.json to stdout instead of a summary")
    add_mission_options(p)
    add_route_options(p)
    add_model_options(p)
    add_output_options(p, exports=True)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    planner = args.planner or ("budget" if getattr(args, "max_detour", None) is not None else "mha")
    config = mission_config(args, planners=(planner,))
    if across_storeys(args):
        return run_across(args, config, say)
    if args.start_storey is not None:
        config = config.with_(floor={"storey": args.start_storey})
    floor = prepare(args, config, say)
    result = run_mission(floor, config, start=args.start, goal=args.goal, progress=say)
    files = write_outputs(args.out, result)
    print_plan_warnings(result.plans)
    if args.json:
        print(files["report"].read_text(encoding="utf-8"), end="")
        return 0
    chosen = result.chosen
    m = chosen.metrics
    hz = "none" if m.get("hazard_clearance_m") is None else f"{m['hazard_clearance_m']:.2f} m"
    print(f"{chosen.label}: {m['path_length_m']:.2f} m, ADO {m['ado_m']:.2f} m, min clearance "
          f"{m['min_clearance_m']:.2f} m, exposure {m['exposure']:.3f}, hazard clearance {hz}, "
          f"{m['expansions']} expansions, bound {m['bound']:.2f}, {m['time_s']:.3f} s")
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0


def across_storeys(args: argparse.Namespace) -> bool:
    """Whether the mission is a route across storeys (start and goal storeys given and different)."""
    s, g = getattr(args, "start_storey", None), getattr(args, "goal_storey", None)
    return (s is not None or g is not None) and s != g


def run_across(args: argparse.Namespace, config, say) -> int:
    """A route across storeys: legs, transitions; report.json, path.json, plan.png, Nav2 per storey."""
    from ..mission.route import run_route
    from ..report.write import write_route_outputs

    route = run_route(args.model, config, start=(*args.start, args.start_storey),
                      goal=(*args.goal, args.goal_storey), progress=None if args.quiet else say)
    for note in route.notes:
        print(f"bimnav: note: {note}", file=sys.stderr)
    files = write_route_outputs(args.out, route)
    if args.json:
        print(files["report"].read_text(encoding="utf-8"), end="")
        return 0
    for leg in route.legs:
        m = leg.chosen.metrics
        print(f"{leg.storey}: {leg.chosen.label} {m['path_length_m']:.2f} m, min clearance {m['min_clearance_m']:.2f} m")
    for r in route.rides:
        print(f"  {r['kind']} {r['name']!r}: {r['from_storey']} -> {r['to_storey']} (cost {r['cost_m']:.1f} m)")
    print(f"route: {route.path_length_m:.2f} m walked, cost {route.cost_m:.2f} m-equivalent")
    print("wrote " + ", ".join(str(p) for p in files.values() if p.parent == Path(args.out)))
    return 0
