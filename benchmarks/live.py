"""Replanning after a scene change: LiveMap.apply + plan against rebuilding everything.

    python -m benchmarks.live --size 2000          # standalone
    python -m benchmarks.run --size 400 --live 2000 # with the search benchmarks

A seeded floor of rooms (walls every 10 m with 1 m doors, ``--objects`` boxes and discs) at
5 cm cells, ``size`` x ``size`` cells. One object (a 1.0 x 0.8 m pallet) is moved by 0.5 m.
Measured in ``--repeat`` interleaved rounds after a warm-up, all in one process (ratios: the
median of the per-round ratios, so load from other processes hits both sides alike):

``field-full``      the danger-weighted repulsive field + smoothing built from scratch (what
                    every plan did before LiveMap)
``update``          ``LiveMap.apply([move])``: cells, clearance, configuration space and every
                    kept field updated in the windows the move touches
``cold-plan``       ``prepare_floor`` + one planner (load excluded: the scene is in memory)
``change+replan``   ``apply([move])`` + ``LiveMap.plan`` with the same planner

Targets (issue 16): update <= 5 % of field-full; change+replan <= 25 % of cold-plan. After the
timed rounds the live arrays are checked against a from-scratch build.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import shapely

from bimnav import LiveMap, MissionConfig
from bimnav.fields import emitter_labels, object_coefficients, repulsive_potential
from bimnav.floorplan import Band, floorplan
from bimnav.mission import plan_floor, prepare_floor
from bimnav.scene import Scene, SceneObject, Storey

RES = 0.05
FAMILIES = ["Pallet", "Grinder", "Chair", "Cabinet", "Welding machine", "Shelf", "Column"]


def rooms_scene(size: int = 2000, n_objects: int = 300, seed: int = 0) -> Scene:
    """A floor of ``size`` x ``size`` cells at 5 cm: 10 m rooms, 1 m doors, seeded objects."""
    rng = np.random.default_rng(seed)
    side = size * RES - 0.5  # floorplan() adds a 0.25 m margin on each side
    objs: list[SceneObject] = []

    def add(family, geom, role="obstacle", name=""):
        objs.append(SceneObject(id=len(objs), family=family, role=role, name=name or f"o{len(objs)}",
                                storey="Level 1", footprint=geom))

    add("Floor", shapely.box(0, 0, side, side), role="space", name="floor")
    step = 10.0
    for k in np.arange(step, side - 1, step):
        for a in np.arange(0, side, step):
            b = min(side, a + step)
            mid = (a + b) / 2
            for lo, hi in ((a, mid - 0.5), (mid + 0.5, b)):  # a 1 m door in every wall segment
                if hi > lo:
                    add("Basic Wall", shapely.box(k - 0.1, lo, k + 0.1, hi))
                    add("Basic Wall", shapely.box(lo, k - 0.1, hi, k + 0.1))
    for _ in range(n_objects):
        x, y = rng.uniform(1, side - 1, 2)
        if min(abs(x % step), abs(step - x % step), abs(y % step), abs(step - y % step)) < 0.8:
            continue
        fam = FAMILIES[int(rng.integers(len(FAMILIES)))]
        if rng.random() < 0.6:
            w, d = rng.uniform(0.3, 1.2, 2)
            add(fam, shapely.box(x - w / 2, y - d / 2, x + w / 2, y + d / 2))
        else:
            add(fam, shapely.Point(x, y).buffer(float(rng.uniform(0.15, 0.4))))
    add("Pallet", shapely.box(14.6, 14.6, 15.6, 15.4), name="pallet")
    return Scene(objects=objs, storeys=[Storey("Level 1", 0.0)], source="rooms", format="bimnav-scene")


def bench_live(size: int = 2000, repeat: int = 3, planner: str = "mha", n_objects: int = 300) -> list[dict]:
    scene = rooms_scene(size, n_objects)
    cfg = MissionConfig(planners=(planner,), baseline=None, outputs={"figures": False})
    start, goal = (2.0, 2.0), (size * RES - 3.0, size * RES - 3.0)
    live = LiveMap(scene, cfg)
    live.plan(start, goal, planner)
    grid = live.grid
    fp = cfg.fields
    coef = object_coefficients(grid, live.danger_of, fp.default_danger, fp.boundary_danger)
    labels = emitter_labels(grid)
    sign = [1.0]

    def move():
        sign[0] = -sign[0]
        live.apply([{"op": "move", "id": "pallet", "dx": 0.5 * sign[0], "dy": 0.0}])

    def change_replan():
        move()
        live.plan(start, goal, planner)

    def cold():
        floor = prepare_floor(scene, cfg)
        plan_floor(floor, start, goal, cfg)

    # interleaved rounds: each measures all four, so load from other processes hits them alike;
    # the ratios are medians of the per-round ratios
    steps = {"field": lambda: repulsive_potential(labels, coef, grid.resolution, fp), "update": move,
             "replan": change_replan, "cold": cold}
    for fn in steps.values():
        fn()  # warm-up
    times: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(repeat):
        for k, fn in steps.items():
            t = time.perf_counter()
            fn()
            times[k].append(time.perf_counter() - t)
    field_s, update_s, replan_s, cold_s = (statistics.median(times[k]) for k in ("field", "update", "replan", "cold"))
    update_ratio = statistics.median(u / f for u, f in zip(times["update"], times["field"]))
    replan_ratio = statistics.median(r / c for r, c in zip(times["replan"], times["cold"]))
    # correctness: the incremental state against a from-scratch build of the moved scene
    full = floorplan(live.scene, storey="Level 1", resolution=RES, band=Band(), door_states=None)
    same = bool(np.array_equal(full.walkable, live.grid.walkable) and np.array_equal(full.labels, live.grid.labels))
    rep_full = repulsive_potential(emitter_labels(full), object_coefficients(full, live.danger_of, fp.default_danger,
                                                                             fp.boundary_danger), RES, fp)[1]
    err = float(np.abs(rep_full - live.repulsive(planner)[1]).max())
    case = f"live-{size}"
    rows = [{"kind": "live", "case": case, "planner": planner, "cells": int(grid.walkable.size),
             "objects": len(scene.objects), "field_full_s": field_s, "update_s": update_s, "cold_plan_s": cold_s,
             "change_replan_s": replan_s, "grid_equal": same, "field_max_abs_error": err},
            {"kind": "ratio", "case": case, "ratio": "update / full field build", "value": update_ratio,
             "target": 0.05},
            {"kind": "ratio", "case": case, "ratio": f"change+replan / cold plan ({planner})", "value": replan_ratio,
             "target": 0.25}]
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.live", description=__doc__.splitlines()[0])
    p.add_argument("--size", type=int, default=2000, help="cells per side (default 2000)")
    p.add_argument("--repeat", type=int, default=3, help="timed rounds after a warm-up (default 3)")
    p.add_argument("--planners", default="mha,cost", help="planners to replan with (default mha,cost)")
    p.add_argument("--objects", type=int, default=300, help="objects on the floor (default 300)")
    args = p.parse_args(argv)
    rows = []
    for planner in args.planners.split(","):
        for row in bench_live(args.size, args.repeat, planner, args.objects):
            print(json.dumps(row), flush=True)
            rows.append(row)
    print()
    for r in rows:
        if r["kind"] == "live":
            print(f"{r['case']} {r['planner']}: field build {r['field_full_s'] * 1e3:.0f} ms, update "
                  f"{r['update_s'] * 1e3:.1f} ms, cold plan {r['cold_plan_s'] * 1e3:.0f} ms, change+replan "
                  f"{r['change_replan_s'] * 1e3:.0f} ms; grid equal {r['grid_equal']}, field error "
                  f"{r['field_max_abs_error']:.1e}")
        else:
            print(f"  {r['ratio']:<40} {r['value']:.3f} (target <= {r['target']:g})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
