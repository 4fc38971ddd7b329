"""The trade-off front of one mission: path length against danger exposure (and hazard clearance).

Cost-aware A* on the exposure field with weights from 0 (the shortest path that keeps the
margins) to 10^4 gives paths optimal for ``length + w x exposure``; the ones no other point
beats on both length and exposure form the front a user picks a detour budget from.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import search
from ..fields import object_coefficients
from ..metrics import hazard_clearance, path_exposure_m, path_metrics
from .config import MissionConfig
from .run import Floor, mission_constraint

POINT_KEYS = ("detour", "length_m", "exposure", "ado_m", "hazard_clearance_m", "weight")


@dataclass
class TradeoffPoint:
    """One path of the front (``as_dict`` gives the keys of ``tradeoff.json``)."""

    detour: float
    length_m: float
    exposure: float
    ado_m: float
    hazard_clearance_m: float | None
    weight: float
    waypoints: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 2)))

    def as_dict(self) -> dict[str, Any]:
        out = {k: getattr(self, k) for k in POINT_KEYS}
        return {k: (round(v, 6) if isinstance(v, float) else v) for k, v in out.items()}


def pareto(points: list[TradeoffPoint]) -> list[TradeoffPoint]:
    """The points no other point beats on both length and exposure, by length (duplicates dropped).

    >>> P = lambda L, X: TradeoffPoint(0.0, L, X, 0.0, None, 0.0)
    >>> [(p.length_m, p.exposure) for p in pareto([P(1, 5), P(2, 3), P(2.5, 4), P(3, 1), P(3, 1)])]
    [(1, 5), (2, 3), (3, 1)]
    """
    out: list[TradeoffPoint] = []
    for p in sorted(points, key=lambda p: (p.length_m, p.exposure)):
        if not out or p.exposure < out[-1].exposure - 1e-12:
            out.append(p)
    return out


def tradeoff_front(floor: Floor, start: tuple[float, float], goal: tuple[float, float],
                   config: MissionConfig | None = None, weights: Any = None) -> list[TradeoffPoint]:
    """The length/exposure front of one mission (every point keeps the config's keep-out margins)."""
    config = config or floor.config
    grid = floor.grid
    constraint = mission_constraint(floor, start, goal, config)
    rate = floor.exposure_field()
    assessed = object_coefficients(grid, floor.danger_of, config.fields.default_danger, config.fields.boundary_danger)
    sweep = search.tradeoff_sweep(constraint.region, constraint.start, constraint.goal, rate, weights=weights,
                                  heuristic=config.search.heuristic,
                                  allow_corner_cutting=config.search.allow_corner_cutting)
    points = []
    shortest = None
    for w, r, _ in sweep:
        if not r.found:
            continue
        path = constraint.join(r.path)
        m = path_metrics(grid, path, floor.clearance)
        if shortest is None:
            shortest = m["path_length_m"]
        points.append(TradeoffPoint(
            detour=m["path_length_m"] / shortest - 1.0 if shortest else 0.0, length_m=m["path_length_m"],
            exposure=path_exposure_m(path, rate, grid.resolution), ado_m=m["ado_m"],
            hazard_clearance_m=hazard_clearance(grid, path, assessed), weight=float(w),
            waypoints=grid.cell_to_world(path)))
    return pareto(points)
