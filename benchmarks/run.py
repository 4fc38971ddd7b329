"""Benchmark the bimnav planners against pyastar2d and scipy's Dijkstra.

    python -m benchmarks.run                 # everything, issue 18's targets with PASS/FAIL at the end
    python -m benchmarks.run --quick         # the same targets at smaller sizes (a couple of minutes)
    python -m benchmarks.run --size 2000 --no-targets

Prints one JSON line per measurement and a table at the end. Times are the median
(and min) of ``--repeat`` wall-clock runs after one warm-up run, all in this
process; ratios compare medians from the same run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from . import targets as T
from .fields import bench_fields
from .grids import Case, benchmark_cases
from .planners import PLANNERS, inputs_for
from .probes import first_call_costs, peak_memory

RATIOS = [
    ("astar-unit", "pyastar2d", "A* (pyastar2d model) / pyastar2d", 1.0),
    ("astar", "pyastar2d", "A* (sqrt2, no cutting) / pyastar2d", 1.5),
    ("mhastar-shared", "astar", "SMHA* (2 guides) / A*", 2.0),
    ("mhastar-independent", "astar", "IMHA* (2 guides) / A*", None),
    ("mhastar-paper", "astar", "SMHA*, paper's straight lines / A*", None),
    ("mission-mha", "astar", "fields + guides + SMHA* / A*", None),
    ("cost_astar", "astar", "cost-aware A* / A*", None),
    ("astar-geodesic", "astar", "A*, walking-distance heuristic / A*", None),
    ("cost_astar-geodesic", "cost_astar", "cost-aware A*, walking distance / itself", None),
    ("astar", "scipy-dijkstra", "A* / scipy Dijkstra", None),
]


def time_planners(runs: dict, repeat: int) -> dict[str, dict]:
    """Warm each planner up once, then time ``repeat`` rounds, every planner once per round.

    Interleaving the planners spreads any load from other processes over all of
    them, so ratios of medians from one run stay fair on a shared machine.
    """
    first = {name: run() for name, run in runs.items()}
    times: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            t = time.perf_counter()
            run()
            times[name].append(time.perf_counter() - t)
    return {
        name: {
            "median_s": statistics.median(times[name]),
            "min_s": min(times[name]),
            "found": bool(first[name][0]),
            "length": float(first[name][1]),
            "expansions": int(first[name][2]),
        }
        for name in runs
    }


def bench_case(case: Case, repeat: int, dijkstra_max: int, emit) -> list[dict]:
    inputs = inputs_for(case)
    inputs.extra["dijkstra_max"] = dijkstra_max
    runs, models = {}, {}
    for planner in PLANNERS:
        run = planner.prepare(case, inputs)
        if run is None:
            print(f"note: {planner.name} skipped on {case.name}", file=sys.stderr)
            continue
        runs[planner.name], models[planner.name] = run, planner.model
    rows = []
    for name, timing in time_planners(runs, repeat).items():
        row = {"kind": "plan", "case": case.name, "planner": name, "model": models[name], **timing}
        rows.append(row)
        emit(row)
    optimum = {r["model"]: r["length"] for r in rows if r["planner"].startswith("scipy-dijkstra")}
    for r in rows:
        if r["model"] in optimum and r["found"]:
            r["length_vs_optimal"] = r["length"] / optimum[r["model"]]
    by_name = {r["planner"]: r for r in rows}
    for a, b, label, target in RATIOS:
        if a in by_name and b in by_name:
            ratio = {"kind": "ratio", "case": case.name, "ratio": label, "value": by_name[a]["median_s"] / by_name[b]["median_s"],
                     "target": target}  # fmt: skip
            rows.append(ratio)
            emit(ratio)
    rows.extend(bench_fields(case, repeat) if case.name.startswith("office") else [])
    return rows


def print_table(rows: list[dict]) -> None:
    plans = [r for r in rows if r["kind"] == "plan"]
    print()
    print(f"{'case':<15} {'planner':<21} {'median ms':>10} {'min ms':>9} {'expansions':>11} {'length':>10} {'/opt':>7}")
    for r in plans:
        opt = f"{r['length_vs_optimal']:.4f}" if "length_vs_optimal" in r else ""
        exp = str(r["expansions"]) if r["expansions"] >= 0 else "-"
        print(f"{r['case']:<15} {r['planner']:<21} {r['median_s'] * 1e3:>10.1f} {r['min_s'] * 1e3:>9.1f} "
              f"{exp:>11} {r['length']:>10.2f} {opt:>7}")  # fmt: skip
    ratios = [r for r in rows if r["kind"] == "ratio"]
    if ratios:
        print()
        print(f"{'case':<15} {'ratio (medians)':<38} {'value':>7} {'target':>7}")
        for r in ratios:
            target = f"<= {r['target']:g}" if r["target"] else ""
            print(f"{r['case']:<15} {r['ratio']:<38} {r['value']:>7.2f} {target:>7}")
    memory = [r for r in rows if r["kind"] == "memory" and not r.get("skipped")]
    if memory:
        print()
        print(f"{'case':<15} {'planner':<21} {'peak RSS MiB':>13} {'before MiB':>11}"
              "  (whole process during one plan, incl. interpreter and inputs)")  # fmt: skip
        for r in memory:
            print(f"{r['case']:<15} {r['planner']:<21} {r['peak_rss_mib']:>13.0f} {r['rss_before_plan_mib'] or 0:>11.0f}")
    first = [r for r in rows if r["kind"] == "first_call"]
    if first:
        print()
        print(f"{'compile cache':<14} {'import s':>9} " + " ".join(f"{k + ' 1st/2nd s':>30}" for k in first[0]["calls"]))
        for r in first:
            calls = " ".join(f"{v['first_s']:>20.3f} / {v['second_s']:<7.4f}" for v in r["calls"].values())
            print(f"{r['cache']:<14} {r['import_s']:>9.3f} {calls}")


def _targets(rows: list[dict], args, emit) -> list[dict]:
    """Issue 18's targets; the search ones come from the planner rows already measured."""
    from .endtoend import shared_models

    out: list[dict] = []

    def add(new: list[dict] | dict) -> None:
        for r in new if isinstance(new, list) else [new]:
            out.append(r)
            emit(r)

    quick = args.quick
    add(T.search_targets(rows))
    add(T.fields_targets([2000] if quick else [2000, 4000], args.repeat))
    add(T.raster_target())
    models = shared_models()
    if models:
        stage_rows, e2e = T.end_to_end(models[:1] if quick else models, repeat=2 if quick else 3)
        add(stage_rows)
        add(e2e)
        add(T.cold_load_target(models[-1] if quick else models[0]))
    else:
        print("note: no shared IFC models found; end-to-end and load targets skipped", file=sys.stderr)
    add(T.first_demo_target(runs=2 if quick else 3))
    growth_rows, growth_targets = T.growth([500, 1000, 2000] if quick else [500, 1000, 2000, 4000])
    add(growth_rows)
    add(growth_targets)
    memory = T.memory_target(args.memory_size or (2000 if quick else 4000))
    add(memory)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, help="one office floor size (cells per side)")
    parser.add_argument("--sizes", default="400,1000,2000", help="comma-separated office sizes (default 400,1000,2000)")
    parser.add_argument("--random-size", type=int, default=1000,
                        help="side of the 20%%-random grid, used when that size is benchmarked (0: none)")  # fmt: skip
    parser.add_argument("--repeat", type=int, default=5, help="timed runs per planner after one warm-up (>= 5 advised)")
    parser.add_argument("--dijkstra-max", type=int, default=1000, help="largest size to run scipy's Dijkstra on")
    parser.add_argument("--memory-size", type=int, default=None,
                        help="office size for the peak-memory probes (default: the largest size; 0: skip)")  # fmt: skip
    parser.add_argument("--no-first-call", action="store_true", help="skip the fresh-process JIT cost probes")
    parser.add_argument("--live", type=int, default=0, metavar="SIZE",
                        help="also time LiveMap: move one object + replan on a SIZE x SIZE floor (0: skip)")
    parser.add_argument("--json", metavar="FILE", help="also write the JSON lines to FILE")
    parser.add_argument("--quick", action="store_true",
                        help="smaller and fewer runs: offices 1000 and 2000, 3 repeats, growth over 500..2000, "
                             "fields at 2000 only, the largest shared model only, memory at 2000")
    parser.add_argument("--no-targets", action="store_true", help="only the planner table (no issue-18 targets)")
    args = parser.parse_args(argv)
    if args.quick:
        args.sizes, args.repeat, args.random_size, args.dijkstra_max = "1000,2000", min(args.repeat, 3), 0, 0
        args.memory_size = 2000 if args.memory_size is None else args.memory_size
        args.no_first_call = True

    sizes = [args.size] if args.size else [int(s) for s in args.sizes.split(",") if s]
    random_size = args.random_size if args.random_size and args.random_size in sizes else None
    sink = open(args.json, "w") if args.json else None

    def emit(row: dict) -> None:
        line = json.dumps(row)
        print(line, flush=True)
        if sink:
            sink.write(line + "\n")
            sink.flush()

    rows: list[dict] = []
    if not args.no_first_call:
        for probe in first_call_costs():
            row = {"kind": "first_call", "cache": probe.pop("cache"), "import_s": probe.pop("import_s"), "calls": probe}
            rows.append(row)
            emit(row)
    for case in benchmark_cases(sizes=tuple(sizes), random_size=random_size):
        rows.extend(bench_case(case, args.repeat, args.dijkstra_max, emit))
    if args.live:
        from .live import bench_live

        for planner in ("mha", "cost"):
            for row in bench_live(args.live, max(2, args.repeat // 2), planner):
                rows.append(row)
                emit(row)
    if not args.no_targets:
        rows.extend(_targets(rows, args, emit))
    memory_size = max(sizes) if args.memory_size is None else args.memory_size
    if memory_size and args.no_targets:
        for planner in ["astar", "astar-unit", "pyastar2d", "mhastar-shared", "mhastar-independent", "cost_astar",
                        "mission-mha"]:
            row = {"kind": "memory", **peak_memory(f"office-{memory_size}", planner)}
            rows.append(row)
            emit(row)
    print_table(rows)
    T.print_targets(rows)
    if sink:
        sink.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
