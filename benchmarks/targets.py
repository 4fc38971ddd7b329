"""Issue 18's speed targets: each one a ratio to a reference measured in the same run.

:func:`measure_targets` returns one row per target (``kind="target"``): what was measured,
the reference, the ratio, the limit, and whether it passes. The planner rows of
:mod:`benchmarks.run` (A*, pyastar2d, the whole MHA* mission) feed the search targets; the
rest is measured here: build_fields against one EDT with many and few objects, the batched
obstacle raster, the end-to-end stages on the shared IFC models, the cold IFC load against
the bare geometry iterator, the first ``bimnav demo`` with an empty compile cache, peak
memory, and the growth exponent of every stage over the floor sizes.
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import ndimage

from .fields import RESOLUTION, object_labels
from .grids import corner_mission, office_floor

MiB = 1024 * 1024


def _median_time(step, repeat: int) -> float:
    step()  # warm-up (compile, caches)
    samples = []
    for _ in range(repeat):
        t = time.perf_counter()
        step()
        samples.append(time.perf_counter() - t)
    return statistics.median(samples)


def target(name: str, measured: float, reference: float, limit: float, what: str, ref_what: str,
           offset: float = 0.0) -> dict:
    """A target row: ``measured / (reference + offset) <= limit``."""
    denominator = reference + offset
    ratio = measured / denominator if denominator > 0 else math.inf
    return {"kind": "target", "target": name, "measured_s": measured, "reference_s": denominator,
            "what": what, "reference": ref_what, "ratio": ratio, "limit": limit, "pass": bool(ratio <= limit)}


# --- fields ------------------------------------------------------------------------------


def fields_targets(sizes: list[int], repeat: int) -> list[dict]:
    """build_fields (all objects, smoothing, walking-distance attraction) / one full-grid EDT."""
    from bimnav.fields import FieldParams, build_fields

    rows = []
    params = FieldParams()
    for size in sizes:
        free = office_floor(size)
        _, goal = corner_mission(free)
        edt = _median_time(lambda: ndimage.distance_transform_edt(free), repeat)
        for n_objects, blocks in ((50, 10), (1500, 40)):
            labels = object_labels(free, n_objects, blocks)
            count = int(labels.max()) + 1
            coefficients = {i: 0.2 + 0.7 * (i % 5) / 4 for i in range(count)}
            t = _median_time(lambda: build_fields(labels, goal, coefficients, RESOLUTION, params, walkable=free),
                             repeat)
            rows.append(target(f"build_fields {size}² {count} objects <= 1.5x EDT", t, edt, 1.5,
                               "build_fields", "distance_transform_edt"))
    return rows


# --- rasterising -------------------------------------------------------------------------


def raster_target(n: int = 100_000, side_m: float = 200.0, resolution: float = 0.05) -> dict:
    """Rasterise ``n`` small obstacles (boxes, half of them rotated) on one 4000² floor: <= 20 s."""
    import shapely
    import shapely.affinity

    from bimnav.geometry.rasterize import rasterize_objects

    rng = np.random.default_rng(0)
    xy = rng.uniform(0, side_m, (n, 2))
    wh = rng.uniform(0.2, 0.8, (n, 2))
    boxes = shapely.box(xy[:, 0], xy[:, 1], xy[:, 0] + wh[:, 0], xy[:, 1] + wh[:, 1])
    angles = rng.uniform(0, 90, n)
    geoms = [shapely.affinity.rotate(b, a) if i % 2 else b for i, (b, a) in enumerate(zip(boxes, angles, strict=True))]
    cells = int(round(side_m / resolution))
    labels = np.full((cells, cells), -1, np.int32)
    covered = np.zeros((cells, cells), bool)
    t = time.perf_counter()
    rasterize_objects(geoms, range(n), (0.0, 0.0), (cells, cells), resolution, labels, all_touched=True,
                      covered=covered)
    seconds = time.perf_counter() - t
    return target(f"rasterise {n:,} obstacles on {cells}² <= 20 s", seconds, 20.0, 1.0, "rasterize_objects",
                  "20 s budget")


# --- end to end --------------------------------------------------------------------------


def end_to_end(models, repeat: int) -> tuple[list[dict], list[dict]]:
    """Per-stage rows for each shared model and the warm `bimnav plan` target on the largest."""
    from .endtoend import cli_plan_seconds, stages

    rows, targets = [], []
    for k, model in enumerate(models):
        r = stages(model, repeat=repeat)
        r["cli_warm_s"] = cli_plan_seconds(model, r["start"], r["goal"], repeat=repeat)
        r["cli_warm_no_figures_s"] = cli_plan_seconds(model, r["start"], r["goal"], repeat=repeat,
                                                      extra=("--no-figures",))
        rows.append({"kind": "stages", **r})
        if k == 0:  # the largest model
            fs = r["stages_s"]["fields + search"]
            targets.append(target(f"warm `bimnav plan` {model.name} <= 2x (fields+search) + 1 s", r["cli_warm_s"],
                                  2 * fs, 1.0, "CLI wall time", "2 x fields+search", offset=1.0))
            targets.append(target(f"warm `bimnav plan --no-figures` {model.name} <= 2x (fields+search) + 1 s",
                                  r["cli_warm_no_figures_s"], 2 * fs, 1.0, "CLI wall time", "2 x fields+search",
                                  offset=1.0))
    return rows, targets


def cold_load_target(model) -> dict:
    from .probes import ifc_load_costs

    costs = ifc_load_costs(str(model))
    return target(f"cold IFC load {model.name} <= 1.5x bare iterator", costs["load_s"], costs["iterator_s"], 1.5,
                  "bimnav load, no cache", "ifcopenshell.geom.iterator")


def first_demo_target(runs: int = 3) -> dict:
    """`bimnav demo` with an empty numba cache (as after a fresh install) against the next, warm, run."""
    from .probes import ROOT

    with tempfile.TemporaryDirectory(prefix="bimnav-demo-") as tmp:
        env = {**os.environ, "NUMBA_CACHE_DIR": os.path.join(tmp, "numba"), "BIMNAV_CACHE_DIR": os.path.join(tmp, "cache")}
        cmd = [sys.executable, "-m", "bimnav.cli", "demo", "--out", os.path.join(tmp, "out"), "--quiet"]
        times = []
        for _ in range(runs):  # cold, then warm
            t = time.perf_counter()
            proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
            times.append(time.perf_counter() - t)
            if proc.returncode != 0:
                raise RuntimeError(f"demo failed:\n{proc.stderr[-2000:]}")
    return target("first `bimnav demo` (empty caches) <= 1.5x a warm run", times[0], min(times[1:]), 1.5,
                  "first demo", "warm demo")


def memory_target(size: int) -> dict:
    from .probes import peak_memory

    r = peak_memory(f"office-{size}", "mission-mha")
    row = target(f"peak memory of a {size}² MHA* mission <= 2 GiB", r["peak_rss_mib"], 2048.0, 1.0,
                 "peak RSS MiB", "2048 MiB")
    row["unit"] = "MiB"
    return row


# --- growth ------------------------------------------------------------------------------


def growth(sizes: list[int], repeat: int = 1) -> tuple[list[dict], list[dict]]:
    """Time each stage at every size and fit ``time ~ cells ** p``; p <= 1.15 passes (O(cells log cells))."""
    import shapely

    from bimnav.fields import FieldParams, build_fields, mha_guides
    from bimnav.floorplan.cspace import clearance_map, configuration_space
    from bimnav.geometry.rasterize import rasterize_objects
    from bimnav.search import astar, mhastar

    params = FieldParams()
    times: dict[str, list[float]] = {}
    for size in sizes:
        free = office_floor(size)
        start, goal = corner_mission(free)
        labels = object_labels(free, 50, 10)
        coefficients = {i: 0.5 for i in range(int(labels.max()) + 1)}
        pieces, count = ndimage.label(~free)
        slices = ndimage.find_objects(pieces)
        boxes = shapely.box([(s[1].start) * RESOLUTION for s in slices],
                            [(size - s[0].stop) * RESOLUTION for s in slices],
                            [(s[1].stop) * RESOLUTION for s in slices],
                            [(size - s[0].start) * RESOLUTION for s in slices])

        def raster():
            lab = np.full(free.shape, -1, np.int32)
            rasterize_objects(boxes, range(len(boxes)), (0.0, 0.0), free.shape, RESOLUTION, lab, all_touched=True)

        fields_box: dict = {}

        def fields():
            fields_box["f"] = build_fields(labels, goal, coefficients, RESOLUTION, params, walkable=free)

        steps = {
            "rasterise": raster,
            "clearance + c-space": lambda: configuration_space(clearance_map(free, RESOLUTION), 0.2, free),
            "build_fields": fields,
            "astar": lambda: astar(free, start, goal),
        }
        for name, step in steps.items():
            times.setdefault(name, []).append(_median_time(step, repeat))
        guides = mha_guides(fields_box["f"], start, RESOLUTION, 6.0)
        times.setdefault("mhastar", []).append(
            _median_time(lambda: mhastar(free, start, goal, guides, 1.5, 1.5, anchor_heuristic="geodesic"), repeat))
    cells = np.array(sizes, float) ** 2
    rows, targets = [], []
    for name, ts in times.items():
        slope = float(np.polyfit(np.log(cells), np.log(ts), 1)[0]) if len(sizes) > 1 else math.nan
        rows.append({"kind": "growth", "stage": name, "sizes": sizes, "seconds": ts, "exponent": slope})
        row = target(f"growth of {name} over {sizes[0]}²..{sizes[-1]}²: exponent <= 1.15", slope, 1.0, 1.15,
                     "fitted exponent", "1 (linear in cells)")
        row["unit"] = "exponent"
        targets.append(row)
    return rows, targets


# --- from the planner rows ---------------------------------------------------------------


def search_targets(rows: list[dict]) -> list[dict]:
    """A* / pyastar2d at 1000² and 2000², cost-aware A* / A*, the whole mission / pyastar2d at 2000²."""
    plans = {(r["case"], r["planner"]): r["median_s"] for r in rows if r["kind"] == "plan"}
    out = []
    for size in (1000, 2000):
        case = f"office-{size}"
        if (case, "astar") in plans and (case, "pyastar2d") in plans:
            out.append(target(f"default A* {size}² <= 1.2x pyastar2d", plans[case, "astar"],
                              plans[case, "pyastar2d"], 1.2, "astar", "pyastar2d"))
        if (case, "cost_astar") in plans and (case, "astar") in plans:
            out.append(target(f"cost-aware A* {size}² <= 1.3x our A*", plans[case, "cost_astar"],
                              plans[case, "astar"], 1.3, "cost_astar", "astar"))
    case = "office-2000"
    if (case, "mission-mha") in plans and (case, "pyastar2d") in plans:
        out.append(target("mission (fields + guides + MHA*) 2000² <= 3x pyastar2d", plans[case, "mission-mha"],
                          plans[case, "pyastar2d"], 3.0, "mission-mha", "pyastar2d"))
    return out


def print_targets(rows: list[dict]) -> None:
    targets = [r for r in rows if r["kind"] == "target"]
    stage_rows = [r for r in rows if r["kind"] == "stages"]
    if stage_rows:
        names = list(stage_rows[0]["stages_s"])
        print()
        print("end to end, warm, median seconds per stage (in one process) and the CLI as a user runs it")
        print(f"{'stage':<24} " + " ".join(f"{r['model'][:22]:>22}" for r in stage_rows))
        print(f"{'grid':<24} " + " ".join(f"{'x'.join(map(str, r['shape'])):>22}" for r in stage_rows))
        for n in names:
            print(f"{n:<24} " + " ".join(f"{r['stages_s'][n]:>22.3f}" for r in stage_rows))
        print(f"{'bimnav plan (CLI)':<24} " + " ".join(f"{r['cli_warm_s']:>22.3f}" for r in stage_rows))
        print(f"{'  --no-figures':<24} " + " ".join(f"{r['cli_warm_no_figures_s']:>22.3f}" for r in stage_rows))
    growth_rows = [r for r in rows if r["kind"] == "growth"]
    if growth_rows:
        sizes = growth_rows[0]["sizes"]
        print()
        print(f"{'growth: stage':<24} " + " ".join(f"{str(s) + '² s':>9}" for s in sizes) + "  exponent")
        for r in growth_rows:
            print(f"{r['stage']:<24} " + " ".join(f"{t:>9.3f}" for t in r["seconds"]) + f"  {r['exponent']:>8.2f}")
    if targets:
        print()
        print(f"{'target':<74} {'measured':>9} {'reference':>9} {'ratio':>7} {'limit':>6}  result")
        for r in targets:
            unit = r.get("unit", "s")
            fmt = ".2f" if unit == "exponent" else (".0f" if unit == "MiB" else ".3f")
            print(f"{r['target']:<74} {format(r['measured_s'], fmt):>9} {format(r['reference_s'], fmt):>9} "
                  f"{r['ratio']:>7.2f} {r['limit']:>6g}  {'PASS' if r['pass'] else 'FAIL'}")
