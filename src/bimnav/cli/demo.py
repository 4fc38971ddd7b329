"""``bimnav demo``: the paper's experiment end to end on the bundled suite of rooms (IFC)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..examples import example_path, load_missions
from ..mission import PAPER_PLANNERS, run_mission
from ..mission.compare import ratios, results_table
from ..report.write import write_outputs
from .common import (
    add_model_options,
    add_output_options,
    add_planner_options,
    mission_config,
    print_plan_warnings,
    progress_printer,
)
from .mission import prepare, print_families


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("demo", help="run the paper's experiment on the bundled suite of rooms",
                       description="Plan the paper's mission on the bundled IFC suite with naive A*, MHA* without "
                                   "and with smoothing, and danger-weighted MHA*; print the danger and results "
                                   "tables and write figures, report.json and explanation.md.")
    p.add_argument("--scenario", type=int, choices=[1, 2], default=1,
                   help="1: objects near the direct route; 2: objects clustered at the nearest door")
    p.add_argument("--out", default=None, help="output folder (default bimnav-demo/scenarioN)")
    add_model_options(p)
    add_output_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    mission = load_missions()[f"scenario{args.scenario}"]
    args.model = example_path(mission["ifc"])
    out = Path(args.out or f"bimnav-demo/scenario{args.scenario}")
    config = mission_config(args, planners=PAPER_PLANNERS[1:])
    scenario: dict[str, dict[str, object]] = {"robot": {"radius_m": mission["robot_radius"]}}
    if config.floor.storey is None:
        scenario["floor"] = {"storey": mission["storey"]}
    if not hasattr(args, "keep_out") and "keep_out" not in config.safety.model_fields_set:
        # the paper's experiment has no keep-out margins; --keep-out D=M adds them
        scenario["safety"] = {"keep_out": ()}
    # the scenario's site notes are the prompt the paper gave GPT: they go to the LLM assessors;
    # the rules rate the names as the paper's table lists them (pass --context to apply notes)
    if config.danger.context is None and mission.get("context") and config.danger.assessor != "rules":
        scenario["danger"] = {"context": mission["context"]}
    config = config.with_(**scenario)
    floor = prepare(args, config, say)
    floor.model = Path(args.model).name
    start, goal = (mission["start"][0], mission["start"][1]), (mission["goal"][0], mission["goal"][1])
    result = run_mission(floor, config, start=start, goal=goal, progress=say)
    say(f"writing figures and reports to {out}")
    files = write_outputs(out, result, field_figures=True)
    print_plan_warnings(result.plans)
    plans = result.plans
    print(f"Scenario {args.scenario}: {Path(args.model).name}, storey {floor.grid.storey!r}, "
          f"from {tuple(mission['start'])} to {tuple(mission['goal'])}, robot radius {mission['robot_radius']} m\n")
    print_families(floor.danger_rows)
    print()
    print(results_table(plans))
    print()
    for p in plans[1:]:
        r = ratios(p, plans[0])
        print(f"{p.label:<26} length x{r['length_ratio']:.3f}  ADO x{r['ado_ratio']:.2f}  "
              f"min clearance {r['min_clearance_gain_m']:+.2f} m")
    print(f"\nwrote {len(files)} files to {out}/ (explanation.md tells the story in words)")
    return 0
