"""``bimnav demo``: the paper's experiment end to end on the bundled suite of rooms (IFC)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..compare import PAPER_VARIANTS, ratios, results_table, run_variants
from ..examples import example_path, load_missions
from ..report.write import write_outputs
from .common import add_model_options, add_planner_options, field_params, load_floorplan, progress_printer, search_params
from .mission import assess_floor, print_families


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("demo", help="run the paper's experiment on the bundled suite of rooms",
                       description="Plan the paper's mission on the bundled IFC suite with naive A*, MHA* without "
                                   "and with smoothing, and danger-weighted MHA*; print the danger and results "
                                   "tables and write figures, report.json and explanation.md.")
    p.add_argument("--scenario", type=int, choices=[1, 2], default=1,
                   help="1: objects near the direct route; 2: objects clustered at the nearest door")
    p.add_argument("--out", default=None, help="output folder (default bimnav-demo/scenarioN)")
    p.add_argument("--reproducible", action="store_true", help="write timings as 0 so repeated runs are byte-identical")
    add_model_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    mission = load_missions()[f"scenario{args.scenario}"]
    args.model = example_path(mission["ifc"])
    args.storey = args.storey or mission["storey"]
    if not getattr(args, "context", None) and not getattr(args, "context_file", None):
        args.context = mission.get("context")
    out = Path(args.out or f"bimnav-demo/scenario{args.scenario}")
    fp, sp = field_params(args), search_params(args)
    scene, grid = load_floorplan(args, say)
    dangers, families = assess_floor(args, scene, grid, say)
    plans = run_variants(grid, tuple(mission["start"]), tuple(mission["goal"]), PAPER_VARIANTS, dangers=dangers,
                         robot_radius=mission["robot_radius"], field_params=fp, search_params=sp, progress=say)
    say(f"writing figures and reports to {out}")
    run_info = {"model": Path(args.model).name, "start": mission["start"], "goal": mission["goal"],
                "robot_radius_m": mission["robot_radius"]}
    files = write_outputs(out, grid, plans, plans[-1], families, run_info, reproducible=args.reproducible,
                          field_figures=True)
    print(f"Scenario {args.scenario}: {Path(args.model).name}, storey {grid.storey!r}, "
          f"from {tuple(mission['start'])} to {tuple(mission['goal'])}, robot radius {mission['robot_radius']} m\n")
    print_families(families)
    print()
    print(results_table(plans))
    base = plans[0]
    print()
    for p in plans[1:]:
        r = ratios(p, base)
        print(f"{p.params['label']:<26} length x{r['length_ratio']:.3f}  ADO x{r['ado_ratio']:.2f}  "
              f"min clearance {r['min_clearance_gain_m']:+.2f} m")
    print(f"\nwrote {len(files)} files to {out}/ (explanation.md tells the story in words)")
    return 0
