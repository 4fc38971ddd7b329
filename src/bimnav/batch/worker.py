"""What runs on a worker: one mission task -> its rows, with the heavy per-model work cached.

A task is a plain dict (:func:`bimnav.batch.jobs.expand_jobs`): the model path, the mission
settings as JSON, and one mission. :func:`run_task` is pure and idempotent — the same task
gives the same rows on any worker, at any time — so Dask may run it again after a worker dies.

The heavy part of a mission (load, floor plan, clearance, configuration space, danger
assessment: :func:`bimnav.mission.prepare_floor`) is kept in a per-process cache keyed by
``(model path, file size and mtime, robot/floor/danger settings)`` (the danger field for
``exposure`` also by the field settings), so a worker prepares each model once and every
mission of that model it runs shares it.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
import traceback
from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import BimnavError
from ..fields import emitter_labels, object_coefficients, repulsive_potential
from ..metrics import closest_approaches
from ..mission import MissionConfig, Plan, plan, planner_spec, prepare_floor
from ..mission.evaluate import evaluation_missions, mission_record
from ..mission.run import Floor

#: Objects at or above this danger count as hazards for ``hazard_clearance_m``.
HAZARD_DANGER = 0.5
#: How many prepared floors a worker keeps (least recently used dropped first).
CACHE_SIZE = 8

_FLOORS: OrderedDict[str, Floor] = OrderedDict()
_POTENTIALS: dict[tuple[str, str], np.ndarray] = {}
_SAMPLES: dict[tuple[str, int, int], list[dict[str, Any]]] = {}
STATS = {"prepared": 0, "reused": 0, "tasks": 0}


def config_hash(data: Any) -> str:
    """A short stable hash of JSON-able data (sorted keys).

    >>> config_hash({"b": 1, "a": [1, 2]}) == config_hash({"a": [1, 2], "b": 1})
    True
    """
    text = json.dumps(data, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha1(text.encode("utf-8")).hexdigest()[:16]


def floor_key(model: str, config: MissionConfig) -> str:
    """The cache key of a prepared floor: the file (path, size, mtime) and what prepare_floor reads."""
    p = Path(model)
    try:
        st = p.stat()
        ident = [str(p.resolve()), st.st_size, st.st_mtime_ns]
    except OSError:
        ident = [str(p), None, None]
    sections = {k: getattr(config, k).model_dump(mode="json") for k in ("robot", "floor", "danger")}
    return config_hash([ident, sections])


def cached_floor(model: str, config: MissionConfig) -> tuple[Floor, np.ndarray]:
    """The prepared floor of ``model`` and its danger potential (for the fields of ``config``), cached."""
    key = floor_key(model, config)
    floor = _FLOORS.get(key)
    if floor is not None:
        _FLOORS.move_to_end(key)
        STATS["reused"] += 1
    else:
        floor = prepare_floor(model, config)
        _FLOORS[key] = floor
        STATS["prepared"] += 1
        while len(_FLOORS) > CACHE_SIZE:
            _FLOORS.popitem(last=False)
    fkey = (key, config_hash(config.fields.model_dump(mode="json")))
    potential = _POTENTIALS.get(fkey)
    if potential is None:
        coefficients = object_coefficients(floor.grid, floor.danger_of, config.fields.default_danger,
                                           config.fields.boundary_danger)
        potential = repulsive_potential(emitter_labels(floor.grid), coefficients, floor.grid.resolution,
                                        config.fields)[1]
        _POTENTIALS[fkey] = potential
        while len(_POTENTIALS) > CACHE_SIZE:
            _POTENTIALS.pop(next(iter(_POTENTIALS)))
    return floor, potential


def clear_cache() -> None:
    """Forget every prepared floor of this process."""
    _FLOORS.clear()
    _POTENTIALS.clear()
    _SAMPLES.clear()


def sampled_mission(model: str, config: MissionConfig, index: int, n: int, seed: int) -> dict[str, Any] | None:
    """Mission ``index`` of the ``n`` seeded random missions :func:`bimnav.mission.evaluate.evaluate` samples."""
    floor, _ = cached_floor(model, config)
    key = (floor_key(model, config), n, seed)
    if key not in _SAMPLES:
        _SAMPLES[key] = evaluation_missions(floor, n, seed)
    missions = _SAMPLES[key]
    return missions[index] if index < len(missions) else None


def exposure(plan_: Plan, potential: np.ndarray, k_rep: float) -> float:
    """Danger-metres: the path integral of the danger-weighted repulsive potential over ``k_rep``.

    One metre driven at the surface of an object of danger 1 counts 1; a path that never
    comes near a dangerous object scores 0. The potential is the floor's (its assessed
    dangers, smoothed as the fields say), the same for every planner, so naive A* and the
    safe planners are measured alike.
    """
    path = plan_.path
    if len(path) < 2 or k_rep <= 0:
        return 0.0
    u = potential[path[:, 0], path[:, 1]] / k_rep
    steps = np.hypot(*np.diff(path.astype(np.float64), axis=0).T) * plan_.resolution
    return float(((u[:-1] + u[1:]) * 0.5 * steps).sum())


def hazard_clearance(floor: Floor, plan_: Plan) -> float:
    """The closest the path comes to an object of danger >= :data:`HAZARD_DANGER` (m; NaN: none within 10 m)."""
    danger_of = floor.danger_of
    ids = [i for i, o in enumerate(floor.grid.objects) if danger_of.get(o.family, 0.0) >= HAZARD_DANGER]
    if not ids:
        return math.nan
    rows = closest_approaches(floor.grid, plan_.path, ids, {i: danger_of[floor.grid.objects[i].family] for i in ids})
    return min((r["closest_m"] for r in rows), default=math.nan)


def _base_row(task: dict[str, Any]) -> dict[str, Any]:
    m = task.get("resolved") or {}
    start, goal = m.get("start") or [None, None], m.get("goal") or [None, None]
    return {"task_id": task["task_id"], "job": task["job"], "model": task["model"], "storey": task.get("storey"),
            "mission": task["mission"], "planner": None, "status": "ok", "error": None,
            "start_x": start[0], "start_y": start[1], "goal_x": goal[0], "goal_y": goal[1],
            "path_length_m": math.nan, "ado_m": math.nan, "min_clearance_m": math.nan, "exposure": math.nan,
            "hazard_clearance_m": math.nan, "time_s": math.nan, "expansions": None,
            "from_region": m.get("from"), "to_region": m.get("to")}


def _rounded(v: float, nd: int = 6) -> float:
    return round(float(v), nd) if v is not None and math.isfinite(v) else math.nan


def run_task(task: dict[str, Any]) -> list[dict[str, Any]]:
    """Plan one mission task with each of its planners; one row per planner, never an exception.

    A user-level failure (:class:`bimnav.errors.BimnavError`: no path, start in a wall, a model
    that does not load) gives rows with ``status`` ``"failed"`` and the message in ``error``;
    anything else (a bug) gives ``status`` ``"error"`` and the exception's last line.
    """
    STATS["tasks"] += 1
    config = MissionConfig.checked(task["config"])
    if task.get("kind") == "evaluation":
        return _evaluation_record(task, config)
    keys = config.planner_keys
    try:
        floor, potential = cached_floor(task["model"], config)
        spec = task["spec"]
        if "random" in spec:
            mission = sampled_mission(task["model"], config, spec["random"], spec["n"], spec["seed"])
            if mission is None:
                raise BimnavError(f"only fewer than {spec['n']} random missions could be sampled on this floor")
        else:
            mission = {"start": list(spec["start"]), "goal": list(spec["goal"]), "from": None, "to": None}
        task = {**task, "resolved": mission, "storey": floor.grid.storey}
    except BimnavError as exc:
        return [{**_base_row(task), "planner": k, "status": "failed", "error": str(exc)} for k in keys]
    except Exception as exc:
        line = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return [{**_base_row(task), "planner": k, "status": "error", "error": line} for k in keys]
    rows = []
    start, goal = tuple(mission["start"]), tuple(mission["goal"])
    for key in keys:
        row = {**_base_row(task), "planner": key}
        t0 = time.perf_counter()
        try:
            p = plan(floor.grid, start, goal, planner=planner_spec(key), robot_radius=config.robot.radius_m,
                     dangers=floor.danger_of, field_params=config.fields, search_params=config.search,
                     traversable=floor.traversable, clearance=floor.clearance)
        except BimnavError as exc:
            row.update(status="failed", error=str(exc), time_s=_rounded(time.perf_counter() - t0))
            rows.append(row)
            continue
        except Exception as exc:
            row.update(status="error", error=traceback.format_exception_only(type(exc), exc)[-1].strip())
            rows.append(row)
            continue
        m = p.metrics
        row.update(path_length_m=_rounded(m["path_length_m"]), ado_m=_rounded(m["ado_m"]),
                   min_clearance_m=_rounded(m["min_clearance_m"]),
                   exposure=_rounded(m["exposure"] if "exposure" in m else exposure(p, potential, config.fields.k_rep)),
                   hazard_clearance_m=_rounded(m["hazard_clearance_m"] if "hazard_clearance_m" in m
                                               else hazard_clearance(floor, p)),
                   time_s=_rounded(m["time_s"]), expansions=int(m["expansions"]))
        rows.append(row)
    return rows


def _evaluation_record(task: dict[str, Any], config: MissionConfig) -> list[dict[str, Any]]:
    """``[(row, planned)]`` of :func:`bimnav.mission.evaluate.mission_record` (``[]`` past the sampled missions)."""
    spec = task["spec"]
    floor, _ = cached_floor(task["model"], config)
    mission = sampled_mission(task["model"], config, spec["random"], spec["n"], spec["seed"])
    if mission is None:
        return []
    row, planned = mission_record(floor, mission, config)
    return [{"record": row, "planned": planned, "storey": floor.grid.storey}]


def worker_stats() -> dict[str, int]:
    """How many tasks this process ran, floors it prepared and times it reused one (tests, benchmarks)."""
    return dict(STATS, cached=len(_FLOORS))
