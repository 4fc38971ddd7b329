"""Random missions on any model: how much a safe planner gains over naive A*, and what it costs."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import ndimage

from ..errors import BimnavError, StoreyError
from ..floorplan import plan_area
from ..geometry.rasterize import rasterize
from ..grid import Grid
from ..scene import SceneObject
from .compare import ratios
from .config import MissionConfig
from .registry import BASELINE, planner_label
from .run import Floor, plan_floor


@dataclass
class Evaluation:
    """Per-mission rows and their distribution per safe planner."""

    missions: list[dict[str, Any]]
    failures: list[dict[str, Any]]
    planners: dict[str, dict[str, Any]] = field(default_factory=dict)
    baseline: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """JSON form: ``missions`` and ``failures`` are counts; the rows are under ``mission_results``
        and ``failure_details``."""
        return {"missions": len(self.missions), "failures": len(self.failures), "planners": self.planners,
                "baseline": self.baseline,
                "mission_results": self.missions, "failure_details": self.failures}


def region_masks(grid: Grid, spaces: Sequence[SceneObject], traversable: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """Traversable cells of each space (by name), largest first; without spaces, the connected regions."""
    out = []
    for s in spaces:
        geom = plan_area(s)
        if geom is None or geom.is_empty:
            continue
        mask = rasterize(geom, grid.origin, grid.shape, grid.resolution) & traversable
        if mask.sum() >= 4:
            out.append((s.name or s.family, mask))
    if len(out) < 2:
        labels, n = ndimage.label(traversable, structure=np.ones((3, 3), bool))
        if n == 0:
            raise StoreyError("the floor plan has no cell a robot of this radius can stand on")
        sizes = ndimage.sum(traversable, labels, range(1, n + 1))
        biggest = int(np.argmax(sizes)) + 1
        out = [("free floor", labels == biggest)]
    return sorted(out, key=lambda kv: -int(kv[1].sum()))


def sample_missions(grid: Grid, regions: list[tuple[str, np.ndarray]], traversable: np.ndarray, n: int,
                    seed: int, min_distance_m: float = 1.0) -> list[dict[str, Any]]:
    """``n`` seeded start/goal pairs on traversable cells, in different regions when there are several,
    connected to each other, at least ``min_distance_m`` apart."""
    rng = np.random.default_rng(seed)
    components, _ = ndimage.label(traversable, structure=np.ones((3, 3), bool))
    cells = [np.argwhere(mask) for _, mask in regions]
    missions: list[dict[str, Any]] = []
    tries = 0
    while len(missions) < n and tries < 200 * n:
        tries += 1
        if len(regions) > 1:
            a, b = rng.choice(len(regions), size=2, replace=False)
        else:
            a = b = 0
        s = cells[a][rng.integers(len(cells[a]))]
        g = cells[b][rng.integers(len(cells[b]))]
        if components[tuple(s)] != components[tuple(g)]:
            continue
        if np.hypot(*(s - g)) * grid.resolution < min_distance_m:
            continue
        sx, sy = grid.cell_to_world(s)
        gx, gy = grid.cell_to_world(g)
        missions.append({"start": [round(float(sx), 3), round(float(sy), 3)],
                         "goal": [round(float(gx), 3), round(float(gy), 3)],
                         "from": regions[a][0], "to": regions[b][0]})
    return missions


def _r4(v: float) -> float | None:
    return round(v, 4) if np.isfinite(v) else None


def _distribution(values: Sequence[float]) -> dict[str, float | None]:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"median": None, "p10": None, "p90": None}
    return {"median": round(float(np.median(v)), 4), "p10": round(float(np.percentile(v, 10)), 4),
            "p90": round(float(np.percentile(v, 90)), 4)}


DEFAULT_EVALUATED: tuple[str, ...] = ("mha_smoothed", "mha", "cost", "nav2")


def evaluation_missions(floor: Floor, missions: int, seed: int) -> list[dict[str, Any]]:
    """The seeded random missions :func:`evaluate` plans on a floor (``start``, ``goal``, ``from``, ``to``)."""
    spaces = [o for o in floor.scene.on_storey(floor.grid.storey) if o.role == "space"]
    regions = region_masks(floor.grid, spaces, floor.traversable)
    return sample_missions(floor.grid, regions, floor.traversable, missions, seed)


def evaluation_config(floor: Floor, config: MissionConfig | None = None) -> MissionConfig:
    """The config :func:`evaluate` plans with: the floor's (or ``config``), with a baseline."""
    config = config or floor.config
    return config.with_(baseline=BASELINE) if config.baseline is None else config


def mission_record(floor: Floor, mission: dict[str, Any], config: MissionConfig) -> tuple[dict[str, Any], bool]:
    """Plan one mission of :func:`evaluation_missions`; returns (row, planned).

    ``row`` is an :attr:`Evaluation.missions` row (``results`` per planner, ratios against the
    first and, when the ``nav2`` planner ran, ``vs_nav2``) when ``planned``, else an
    :attr:`Evaluation.failures` row (with ``error``).
    """
    t0 = time.perf_counter()
    try:
        plans = plan_floor(floor, (mission["start"][0], mission["start"][1]),
                           (mission["goal"][0], mission["goal"][1]), config)
    except BimnavError as exc:
        return {**mission, "error": str(exc)}, False
    row = {**mission, "time_s": round(time.perf_counter() - t0, 4), "results": {},
           "warnings": sorted({w for p in plans for w in p.warnings})}
    nav2 = next((p for p in plans if p.planner == "nav2"), None)
    for p in plans:
        hz = p.metrics.get("hazard_clearance_m")
        row["results"][p.planner] = {"path_length_m": round(p.metrics["path_length_m"], 4),
                                     "ado_m": round(p.metrics["ado_m"], 4),
                                     "min_clearance_m": round(p.metrics["min_clearance_m"], 4),
                                     "exposure": round(p.metrics["exposure"], 4),
                                     "hazard_clearance_m": None if hz is None else round(hz, 4),
                                     "detour": round(p.metrics.get("detour", 0.0), 4),
                                     "time_s": round(p.metrics["time_s"], 4),
                                     **({k2: _r4(v2) for k2, v2 in ratios(p, plans[0]).items()}
                                        if p is not plans[0] else {})}
        if nav2 is not None and p is not nav2 and p is not plans[0]:
            row["results"][p.planner]["vs_nav2"] = {k2: _r4(v2) for k2, v2 in ratios(p, nav2).items()}
    return row, True


def summarize(rows: list[dict[str, Any]], failures: list[dict[str, Any]], keys: Sequence[str]) -> Evaluation:
    """The :class:`Evaluation` of planned ``rows`` and ``failures`` for planners ``keys`` (baseline first)."""
    summary: dict[str, dict[str, Any]] = {}
    for key in keys[1:]:
        rs = [r["results"][key] for r in rows]
        summary[key] = {
            "label": planner_label(key),
            "length_ratio": _distribution([r["length_ratio"] for r in rs]),
            "ado_ratio": _distribution([r["ado_ratio"] for r in rs]),
            "exposure_ratio": _distribution([r["exposure_ratio"] for r in rs]),
            "hazard_clearance_gain_m": _distribution([r["hazard_clearance_gain_m"] for r in rs]),
            "min_clearance_gain_m": _distribution([r["min_clearance_gain_m"] for r in rs]),
            "detour": _distribution([r["detour"] for r in rs]),
            "time_s": _distribution([r["time_s"] for r in rs]),
        }
        if all("vs_nav2" in r for r in rs) and rs:
            summary[key]["vs_nav2"] = {k2: _distribution([r["vs_nav2"][k2] for r in rs])
                                       for k2 in ("length_ratio", "ado_ratio", "exposure_ratio",
                                                  "hazard_clearance_gain_m")}
    return Evaluation(missions=rows, failures=failures, planners=summary,
                      baseline={"planner": keys[0],
                                "time_s": _distribution([r["results"][keys[0]]["time_s"] for r in rows])})


def evaluate(floor: Floor, *, missions: int = 20, seed: int = 0, config: MissionConfig | None = None,
             progress: Callable[[str], None] | None = None) -> Evaluation:
    """Plan ``missions`` seeded random missions with the baseline and each of the config's planners.

    Missions join walkable points in different spaces of the floor (:func:`region_masks`).
    This is the serial, in-process run; :func:`bimnav.batch.evaluate_on` runs the same
    missions on a Dask cluster and gives the same :class:`Evaluation`.

    Returns
    -------
    Evaluation
        ``planners[key]`` has ``length_ratio``, ``ado_ratio``, ``exposure_ratio``,
        ``hazard_clearance_gain_m`` (each ``median``, ``p10``, ``p90`` over the missions),
        ``min_clearance_gain_m``, ``detour`` and ``time_s``, and ``vs_nav2`` (the same four
        against the ``nav2`` planner) when it ran.
    """
    config = evaluation_config(floor, config)
    chosen = evaluation_missions(floor, missions, seed)
    rows: list[dict[str, Any]] = []
    failures: list[dict[str, Any]] = []
    for k, m in enumerate(chosen):
        if progress:
            progress(f"mission {k + 1}/{len(chosen)}: {m['from']} -> {m['to']}")
        row, planned = mission_record(floor, m, config)
        (rows if planned else failures).append(row)
    return summarize(rows, failures, config.planner_keys)


def evaluation_table(ev: Evaluation) -> str:
    """Plain-text distribution table (median [p10, p90])."""
    def fmt(d):
        return "n/a" if d["median"] is None else f"{d['median']:.3f} [{d['p10']:.3f}, {d['p90']:.3f}]"

    cols = ("length_ratio", "ado_ratio", "exposure_ratio", "hazard_clearance_gain_m")
    names = ("length ratio", "ADO ratio", "exposure ratio", "hazard-clearance gain (m)")
    head = f"{'Planner':<30} {'vs':<8}" + "".join(f" {n:>26}" for n in names)
    lines = [head, "-" * len(head)]
    for s in ev.planners.values():
        lines.append(f"{s['label']:<30} {'A*':<8}" + "".join(f" {fmt(s[c]):>26}" for c in cols))
        if "vs_nav2" in s:
            lines.append(f"{'':<30} {'nav2':<8}" + "".join(f" {fmt(s['vs_nav2'][c]):>26}" for c in cols))
    lines.append(f"{len(ev.missions)} missions planned, {len(ev.failures)} failed; values are median [p10, p90] "
                 "over missions, against naive A* (and the nav2 planner)")
    return "\n".join(lines)
