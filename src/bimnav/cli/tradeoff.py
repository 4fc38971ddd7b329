"""``bimnav tradeoff``: the Pareto front of path length against danger exposure for one mission."""

from __future__ import annotations

import argparse
import csv
import io
from pathlib import Path

from .._files import staged_output, write_json, write_text
from ..mission import plan_floor
from ..mission.tradeoff import POINT_KEYS, tradeoff_front
from ..report.figures import save, tradeoff_figure
from .common import (
    add_mission_options,
    add_model_options,
    add_planner_options,
    mission_config,
    print_plan_warnings,
    progress_printer,
)
from .mission import prepare


def register(sub: argparse._SubParsersAction) -> None:
    from .assess import add_assessor_options

    p = sub.add_parser("tradeoff", help="the trade-off front of path length against danger exposure",
                       description="Plan one mission with cost-aware A* on the exposure field at weights from 0 "
                                   "to 10^4 and keep the Pareto front of length against exposure; write "
                                   "tradeoff.json, tradeoff.csv and tradeoff.png (the default plan and each "
                                   "--max-detour point marked). Every point keeps the keep-out margins.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--out", default="bimnav-out/tradeoff", help="output folder (default bimnav-out/tradeoff)")
    p.add_argument("--mark-detour", action="append", type=float, default=[], metavar="F",
                   help="also mark the budget plan of this detour (repeatable; --max-detour is marked too)")
    add_mission_options(p)
    add_model_options(p)
    add_planner_options(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    config = mission_config(args, planners=("mha",))
    floor = prepare(args, config, say)
    say("sweeping the weight of the exposure term")
    front = tradeoff_front(floor, args.start, args.goal, config)
    plans = plan_floor(floor, args.start, args.goal, config)
    chosen = plans[-1]
    marks = [(f"default plan ({chosen.label})", chosen.metrics["path_length_m"], chosen.metrics["exposure"], "o")]
    budgets = list(dict.fromkeys([*(() if config.safety.max_detour is None else (config.safety.max_detour,)),
                                  *args.mark_detour]))
    marked = []
    for f in budgets:
        b = plan_floor(floor, args.start, args.goal,
                       config.with_(planners=("budget",), baseline=None, safety={"max_detour": f}))[-1]
        marks.append((f"--max-detour {f:g}: +{100 * b.metrics['detour']:.1f}%", b.metrics["path_length_m"],
                      b.metrics["exposure"], "D"))
        marked.append({"max_detour": f, "detour": round(b.metrics["detour"], 6),
                       "length_m": round(b.metrics["path_length_m"], 6), "exposure": round(b.metrics["exposure"], 6),
                       "weight": b.budget["weight"] if b.budget else None})
    with staged_output(args.out, last=("tradeoff.json",)) as stage:
        doc = {"model": str(args.model), "storey": floor.grid.storey, "start": list(args.start), "goal": list(args.goal),
               "points": [p.as_dict() for p in front],
               "default_plan": {"planner": chosen.planner, "length_m": round(chosen.metrics["path_length_m"], 6),
                                "exposure": round(chosen.metrics["exposure"], 6),
                                "detour": round(chosen.metrics["detour"], 6)},
               "budgets": marked}
        write_json(stage / "tradeoff.json", doc)
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(POINT_KEYS)
        for p in front:
            d = p.as_dict()
            w.writerow(["" if d[k] is None else d[k] for k in POINT_KEYS])
        write_text(stage / "tradeoff.csv", buf.getvalue())
        save(tradeoff_figure(floor.grid, front, _assessed(floor, config), marks,
                             title=f"{Path(args.model).name} — ({args.start[0]:g}, {args.start[1]:g}) to "
                                   f"({args.goal[0]:g}, {args.goal[1]:g})"), stage / "tradeoff.png")
    print_plan_warnings(plans)
    print(f"{'detour':>8} {'length (m)':>11} {'exposure':>9} {'ADO (m)':>8} {'hazard clear. (m)':>18} {'weight':>8}")
    for p in front:
        hz = "-" if p.hazard_clearance_m is None else f"{p.hazard_clearance_m:.2f}"
        print(f"{100 * p.detour:>7.1f}% {p.length_m:>11.2f} {p.exposure:>9.3f} {p.ado_m:>8.2f} {hz:>18} {p.weight:>8.3g}")
    print(f"wrote {args.out}/tradeoff.json, tradeoff.csv, tradeoff.png")
    return 0


def _assessed(floor, config):
    from ..fields import object_coefficients

    return object_coefficients(floor.grid, floor.danger_of, config.fields.default_danger, config.fields.boundary_danger)
