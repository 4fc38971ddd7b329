"""The files a planning run leaves: report.json, path.json, plan.png, explanation.md, field figures."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._files import moved, staged_output, write_json, write_text
from .._version import __version__
from ..grid import Grid
from ..mission import MissionResult, Plan
from ..mission.route import RouteResult
from .explain import explain
from .figures import field_figure, plan_figure, save

TIME_KEYS = ("time_s", "search_time_s")


def _summary(plan: Plan, reproducible: bool) -> dict[str, Any]:
    s = plan.summary()
    if reproducible:
        for k in TIME_KEYS:
            if k in s:
                s[k] = 0.0
    return s


def build_report(result: MissionResult) -> dict[str, Any]:
    """The ``report.json`` document: the chosen plan's numbers at top level, every plan in ``results``."""
    grid, plans, chosen = result.grid, result.plans, result.chosen
    mission = result.mission_info()
    results = [_summary(p, result.config.outputs.reproducible) for p in plans]
    top = next(r for r, p in zip(results, plans) if p is chosen)
    report: dict[str, Any] = {
        "bimnav_version": __version__,
        "model": mission.get("model"),
        "storey": grid.storey,
        "mission": {k: mission[k] for k in ("start", "goal", "robot_radius_m") if k in mission},
        "grid": {"resolution_m": grid.resolution, "origin": list(grid.origin), "shape": list(grid.shape)},
    }
    for key in ("planner", "path_length_m", "ado_m", "min_clearance_m", "exposure", "hazard_clearance_m", "detour",
                "max_detour", "weight", "expansions", "time_s", "bound", "cost", "cells", "closest_approach",
                "keep_out", "params"):
        if key in top:
            report[key] = top.get(key)
    safety = result.config.safety
    report["safety"] = {"keep_out_rules": [{"danger": d, "metres": m} for d, m in safety.keep_out],
                        "keep_out_families": [{"family": f, "metres": m} for f, m in safety.keep_out_families],
                        "max_detour": safety.max_detour}
    report["warnings"] = sorted({w for p in plans for w in p.warnings})
    report["results"] = results
    report["families"] = result.floor.danger_rows
    return report


def path_document(grid: Grid, plan: Plan) -> dict[str, Any]:
    """``path.json``: waypoints in world metres (map frame) and the cells they come from."""
    return {
        "frame_id": "map",
        "planner": plan.planner,
        "storey": grid.storey,
        "resolution_m": grid.resolution,
        "origin": list(grid.origin),
        "length_m": round(float(plan.metrics["path_length_m"]), 6),
        "waypoints": np.round(plan.waypoints, 4).tolist(),
        "cells": plan.path.astype(int).tolist(),
    }


def danger_intervals(dangers: Sequence[Any]) -> dict[str, tuple[float, float]]:
    """``{family: (low, high)}`` of the dangers that carry a credible interval (for plan.png)."""
    return {d.family: (d.low, d.high) for d in dangers if d.low is not None and d.high is not None}


def _walk_contours(fields: Any) -> dict[str, Any]:
    """plan_figure's contour arguments: the walking distance, when the attraction measured one."""
    if fields is None or fields.reached is None:
        return {}
    return {"goal_distance": fields.goal_distance, "reached": fields.reached}


def write_outputs(out_dir: str | Path, result: MissionResult, *, field_figures: bool = False) -> dict[str, Path]:
    """Write a mission's files into ``out_dir`` and return their paths by kind.

    The files are written into a staging folder and moved in only when all are complete, the
    report last (:func:`bimnav._files.staged_output`): a run that fails or is interrupted
    half-way leaves the previous complete set, or nothing new.
    """
    with staged_output(out_dir) as stage:
        files = _write_all(stage, result, field_figures)
    return moved(files, stage, out_dir)


def _write_all(out: Path, result: MissionResult, field_figures: bool) -> dict[str, Path]:
    grid, plans, chosen = result.grid, result.plans, result.chosen
    outputs = result.config.outputs
    families = result.floor.danger_rows
    files: dict[str, Path] = {}
    if "nav2" in outputs.exports:
        from ..export.mission import write_mission_files

        files.update(write_mission_files(out, grid, chosen, families, result.floor.danger_of, result.config.fields))
    report = build_report(result)
    mission = result.mission_info()
    baseline = next((r for r in report["results"] if r["planner"] == result.config.baseline), None)
    fields = chosen.fields or next((p.fields for p in plans if p.fields is not None), None)
    if outputs.figures:
        field = fields.repulsive_smoothed if fields is not None else None
        title = f"{mission.get('model', '')} {('— ' + grid.storey) if grid.storey else ''}".strip()
        fig = plan_figure(grid, [(p.label, p.waypoints) for p in plans], chosen.coefficients,
                          field=field, title=title, intervals=danger_intervals(result.floor.dangers),
                          **_walk_contours(fields))
        files["plan"] = save(fig, out / "plan.png")
    files["explanation"] = write_text(out / "explanation.md",
                                      explain(next(r for r in report["results"] if r["planner"] == chosen.planner),
                                              baseline, families, {**mission, "storey": grid.storey}))
    if outputs.figures and field_figures and fields is not None:
        files.update(_field_figures(out, grid, plans))
    files["path"] = write_json(out / "path.json", path_document(grid, chosen))
    files["report"] = write_json(out / "report.json", report)
    return files


def _field_figures(out: Path, grid: Grid, plans: Sequence[Plan]) -> dict[str, Path]:
    files: dict[str, Path] = {}
    raw = next((p.fields for p in plans if p.fields is not None and p.fields.params.smoothing_sigma_m == 0), None)
    smooth = next((p.fields for p in plans if p.fields is not None and p.fields.params.smoothing_sigma_m > 0), None)
    vmax = float(max(f.repulsive.max() for f in (raw, smooth) if f is not None)) or 1.0
    if raw is not None:
        files["field_raw"] = save(field_figure(grid, raw.repulsive, "repulsive potential before smoothing", vmax),
                                  out / "field_before_smoothing.png")
    if smooth is not None:
        files["field_smooth"] = save(field_figure(grid, smooth.repulsive_smoothed,
                                                  f"after Gaussian smoothing (sigma {smooth.params.smoothing_sigma_m} m)",
                                                  vmax),
                                     out / "field_after_smoothing.png")
    for p in plans:
        f = plan_figure(grid, [(p.label, p.waypoints)], p.coefficients, title=p.label)
        files[f"path_{p.planner}"] = save(f, out / f"path_{p.planner}.png")
    return files


# --- routes across storeys -------------------------------------------------------------------


def _slug(text: str) -> str:
    """A folder name for a storey: letters, digits, ``-`` and ``_``.

    >>> _slug("Upper Floor (2)")
    'Upper_Floor_2'
    """
    import re

    return re.sub(r"[^A-Za-z0-9_-]+", "_", text).strip("_") or "storey"


def build_route_report(route: RouteResult) -> dict[str, Any]:
    """The ``report.json`` of a route: totals at top level, ``legs`` and ``transitions``.

    ``legs`` holds, per walk, its ``storey``, ``elevation_m``, ``planner`` (the chosen one),
    ``path`` (waypoints, world metres), ``metrics`` (the chosen plan's numbers) and ``results``
    (every planner's); ``transitions`` the lifts, ramps and stairs ridden, in order, with their
    cost; ``transitions_considered`` every transition of the model and its state.
    """
    reproducible = route.config.outputs.reproducible
    legs = []
    for leg in route.legs:
        chosen = _summary(leg.chosen, reproducible)
        legs.append({"storey": leg.storey, "elevation_m": leg.elevation_m, "planner": leg.chosen_key,
                     "start": [round(v, 4) for v in leg.start], "goal": [round(v, 4) for v in leg.goal],
                     "path": np.round(leg.chosen.waypoints, 4).tolist(),
                     "metrics": {k: v for k, v in chosen.items() if k not in ("planner", "params")},
                     "results": [_summary(p, reproducible) for p in leg.plans]})
    families: dict[str, dict[str, Any]] = {}
    for leg in route.legs:
        for row in leg.floor.danger_rows:
            families.setdefault(row["family"], row)
    metrics = [leg["metrics"] for leg in legs]
    return {
        "bimnav_version": __version__,
        "model": route.model,
        "storey": route.start[2],
        "storeys": route.storeys,
        "mission": route.mission_info(),
        "planner": route.config.planners[-1],
        "route_cost_m": round(route.cost_m, 4),
        "path_length_m": round(route.path_length_m, 6),
        "min_clearance_m": min((m["min_clearance_m"] for m in metrics if m.get("min_clearance_m") is not None),
                               default=None),
        "time_s": 0.0 if reproducible else round(sum(m.get("time_s") or 0.0 for m in metrics), 6),
        "legs": legs,
        "transitions": route.rides,
        "transitions_considered": [t.as_dict() for t in route.transitions],
        "notes": route.notes,
        "families": list(families.values()),
    }


def route_path_document(route: RouteResult) -> dict[str, Any]:
    """``path.json`` of a route: per-storey waypoints ``[x, y, z]`` with the storey's elevation as z."""
    legs: list[dict[str, Any]] = []
    for leg in route.legs:
        wp = np.round(leg.chosen.waypoints, 4)
        legs.append({"storey": leg.storey, "elevation_m": leg.elevation_m, "resolution_m": leg.floor.grid.resolution,
                     "origin": list(leg.floor.grid.origin),
                     "length_m": round(float(leg.chosen.metrics["path_length_m"]), 6),
                     "waypoints": [[float(x), float(y), leg.elevation_m] for x, y in wp.tolist()]})
    return {"frame_id": "map", "planner": route.config.planners[-1], "storeys": route.storeys,
            "length_m": round(route.path_length_m, 6), "legs": legs, "transitions": route.rides,
            "waypoints": [p for leg in legs for p in leg["waypoints"]]}


def write_route_outputs(out_dir: str | Path, route: RouteResult) -> dict[str, Path]:
    """Write a route's report.json, path.json, plan.png (one panel per storey) and Nav2 files.

    The Nav2 export (``config.outputs.exports``) writes one folder per storey under
    ``nav2/<storey>/`` (map, danger mask, the leg's path) and ``nav2/transitions.yaml``, the
    lift, ramp and stair landings as waypoints (x, y, z, storey). Staged like
    :func:`write_outputs`: the set moves in whole, the report last.
    """
    with staged_output(out_dir) as stage:
        files = _write_route(stage, route)
    return moved(files, stage, out_dir)


def _write_route(out: Path, route: RouteResult) -> dict[str, Path]:
    files: dict[str, Path] = {}
    config = route.config
    if "nav2" in config.outputs.exports:
        files.update(_route_nav2(out / "nav2", route))
    if config.outputs.figures:
        from .figures import route_figure

        panels = []
        for storey in route.storeys:
            legs = [leg for leg in route.legs if leg.storey == storey]
            grid = legs[0].floor.grid
            landings = [(f"{r['name']} -> {r['to_storey']}", tuple(r["from"])) for r in route.rides
                        if r["from_storey"] == storey]
            landings += [(f"{r['name']} from {r['from_storey']}", tuple(r["to"])) for r in route.rides
                         if r["to_storey"] == storey]
            paths = [(f"{leg.chosen.label} ({storey})", leg.chosen.waypoints) for leg in legs]
            panels.append((storey, grid, paths, legs[0].chosen.coefficients, landings))
        rides = ", ".join(f"{r['name']} ({r['kind']})" for r in route.rides)
        files["plan"] = save(route_figure(panels, f"{Path(route.model).name}: {' -> '.join(route.storeys)}"
                                                  f"{' via ' + rides if rides else ''}"), out / "plan.png")
    files["path"] = write_json(out / "path.json", route_path_document(route))
    files["report"] = write_json(out / "report.json", build_route_report(route))
    return files


def _route_nav2(out: Path, route: RouteResult) -> dict[str, Path]:
    import yaml

    from ..export.mission import write_mission_files

    files: dict[str, Path] = {}
    out.mkdir(parents=True, exist_ok=True)
    for k, leg in enumerate(route.legs):
        sub = out / (_slug(leg.storey) + (f"_{k}" if [x.storey for x in route.legs].count(leg.storey) > 1 else ""))
        sub.mkdir(parents=True, exist_ok=True)
        for key, path in write_mission_files(sub, leg.floor.grid, leg.chosen, leg.floor.danger_rows, leg.floor.danger_of,
                                        route.config.fields).items():
            files[f"{sub.name}/{key}"] = path
    points = []
    for r in route.rides:
        for end, storey, z in (("from", r["from_storey"], r["from_z"]), ("to", r["to_storey"], r["to_z"])):
            points.append({"name": f"{r['name']} @ {storey}", "transition": r["name"], "kind": r["kind"],
                           "storey": storey, "map": _slug(storey),
                           "x": r[end][0], "y": r[end][1], "z": z})
    text = "# bimnav route: where the robot boards and leaves each lift, ramp or stair (map frame, metres)\n"
    files["transitions_yaml"] = write_text(out / "transitions.yaml",
                                           text + yaml.safe_dump({"waypoints": points}, sort_keys=False))
    return files
