"""One planner on one mission on a grid: fields, search and metrics.

The searches (:data:`bimnav.mission.registry.PLANNERS` names the variants):

``astar``
    Naive A*, Euclidean heuristic, geometric cost: the paper's baseline.
``mha``
    Shared Multi-Heuristic A*: an admissible anchor plus two inadmissible guides built from
    the potential field (:func:`bimnav.fields.mha_guides`). By default the anchor is the
    walking distance to the goal and D_goal the danger-weighted walking distance;
    ``SearchParams.anchor`` and ``FieldParams.attraction`` set to ``"euclidean"`` give the
    paper's straight lines. Path cost stays geometric length, so the result is within
    ``w1 * w2`` of the shortest path.
``cost``
    Cost-aware A*: the repulsive potential enters the edge cost,
    ``length x (1 + alpha x U_rep)``, as Nav2's Smac 2D planner does; optimal for that cost.
``budget``
    The least-exposure path within the detour budget (:func:`bimnav.search.budget_astar`):
    cost-aware A* on the exposure field ``sum c_i exp(-d_i / lambda)`` with its weight bisected
    until the length bound binds.
``nav2``
    What a Nav2 integrator gets: Smac Planner 2D's travel cost
    ``length x (1 + cost_travel_multiplier x cost / 252)`` on the inflation layer's costmap
    (:class:`Nav2Params`), blind to what the objects are.

Every planner searches the same configuration space: the robot radius and the keep-out zones
(:mod:`bimnav.mission.safety`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import Any, Literal

import numpy as np
from pydantic import Field

from .. import search
from .._settings import Settings
from ..errors import InputError, NoPathError
from ..fields import (
    FieldParams,
    PotentialFields,
    build_fields,
    emitter_labels,
    mha_guides,
    object_coefficients,
)
from ..floorplan import clearance_map, configuration_space, mission_cells
from ..grid import Grid
from ..metrics import closest_approaches, exposure_field, hazard_clearance, path_exposure_m, path_metrics
from ..search import SearchResult
from .registry import PlannerSpec, planner_spec
from .safety import KeepOut, SafetyConfig, keep_out_constraint, keep_out_rows, keep_out_setting, object_margins


class Nav2Params(Settings):
    """Nav2's parameters for the ``nav2`` planner, defaults as a Nav2 integrator gets them.

    ``inflation_radius_m`` 0.55 and ``cost_scaling_factor`` 3.0 are nav2_bringup's
    ``params/nav2_params.yaml`` (the InflationLayer itself declares 0.55 and 10.0);
    ``cost_travel_multiplier`` 2.0 is what nav2_smac_planner's ``smac_planner_2d.cpp`` declares.
    The inscribed radius is the robot radius.
    """

    inflation_radius_m: float = Field(0.55, ge=0, le=50, description="Nav2 inflation_radius, m")
    cost_scaling_factor: float = Field(3.0, ge=0, le=1000, description="Nav2 inflation cost_scaling_factor, 1/m")
    cost_travel_multiplier: float = Field(2.0, ge=0, le=1000, description="Smac 2D cost_travel_multiplier")


def inflation_costmap(clearance: np.ndarray, robot_radius: float, params: Nav2Params) -> np.ndarray:
    """Nav2's inflation-layer costs from the distance to the nearest obstacle cell (metres).

    254 on obstacles, 253 within the inscribed radius, ``252 exp(-cost_scaling_factor (d - r))``
    out to ``inflation_radius``, 0 beyond (as ``InflationLayer::computeCost``).

    Examples
    --------
    >>> inflation_costmap(np.array([[0.0, 0.1, 0.3, 1.0]]), 0.2, Nav2Params()).round(1).tolist()
    [[254.0, 253.0, 186.7, 0.0]]
    """
    d = clearance.astype(np.float64)
    cost = np.where(d <= params.inflation_radius_m, 252.0 * np.exp(-params.cost_scaling_factor * (d - robot_radius)), 0.0)
    cost = np.where(d <= robot_radius, 253.0, cost)
    return np.where(d <= 0, 254.0, cost)

FieldSource = Callable[[PlannerSpec, FieldParams, tuple[int, int]], PotentialFields]


class SearchParams(Settings):
    """Search settings shared by the planners (frozen; ``model_copy(update=...)`` for a variant)."""

    w1: float = Field(1.5, ge=1.0, le=100.0, description="MHA* inflation of each heuristic")
    w2: float = Field(1.5, ge=1.0, le=100.0, description="MHA* factor of inadmissible over anchor keys")
    variant: Literal["shared", "independent"] = "shared"
    anchor: Literal["euclidean", "geodesic"] = Field("geodesic", description="MHA* anchor heuristic: the paper's straight line or the walking distance (same bound, far fewer expansions on floors of rooms)")
    apf_weight: float = Field(6.0, ge=0.0, le=1e4, description="weight of U_rep in the D_goal+potential MHA* heuristic (the APF guide itself weighs it 2/k_att)")
    alpha: float = Field(1.0, ge=0.0, le=1e4, description="cost-aware A*: edge cost = length * (1 + alpha * U_rep)")
    heuristic: Literal["euclidean", "octile", "geodesic"] = Field("euclidean", description="A* and cost-aware A* heuristic: the paper's straight line, octile, or the walking distance (same optimal path, far fewer expansions on floors of rooms)")
    allow_corner_cutting: bool = False
    max_expansions: int | None = Field(None, gt=0)
    time_budget_s: float | None = Field(None, gt=0)


DEFAULT_MAX_DETOUR = 0.15
"""The ``budget`` planner's detour budget when none is set."""


@dataclass
class Plan:
    """The outcome of one planner on one mission.

    ``field_params`` and ``search_params`` are the settings this planner actually ran with
    (an unsmoothed variant's sigma is 0, cost-aware A* measures D_goal as a straight line).
    """

    planner: str  # registry key
    label: str
    path: np.ndarray  # (N, 2) cells, start to goal
    waypoints: np.ndarray  # (N, 2) world metres
    metrics: dict[str, Any]
    closest: list[dict[str, Any]]
    fields: PotentialFields | None
    coefficients: Mapping[int, float]
    search: SearchResult
    robot_radius: float
    resolution: float
    field_params: FieldParams | None
    search_params: SearchParams
    keep_out: list[dict[str, Any]] = dataclass_field(default_factory=list)
    warnings: list[str] = dataclass_field(default_factory=list)
    budget: dict[str, Any] | None = None
    nav2_params: dict[str, Any] | None = None

    @property
    def params(self) -> dict[str, Any]:
        """The settings this plan ran with, JSON-ready (``report.json``'s ``params``)."""
        out: dict[str, Any] = {"robot_radius_m": self.robot_radius, "resolution_m": self.resolution}
        if self.field_params is not None:
            out["fields"] = self.field_params.model_dump()
        out["search"] = self.search_params.model_dump()
        if self.nav2_params is not None:
            out["nav2"] = self.nav2_params
        out["label"] = self.label
        return out

    def summary(self) -> dict[str, Any]:
        """JSON-ready numbers of this plan (what ``report.json`` holds per planner)."""
        out: dict[str, Any] = {"planner": self.planner}
        out.update({k: _round(v) for k, v in self.metrics.items()})
        out["closest_approach"] = self.closest
        out["keep_out"] = self.keep_out
        if self.budget is not None:
            out.update({k: _round(v) for k, v in self.budget.items()})
        out["params"] = self.params
        return out


def _round(v: Any) -> Any:
    if isinstance(v, float):
        return round(v, 6) if np.isfinite(v) else None
    return v


def check_robot_radius(robot_radius: float) -> float:
    """``robot_radius`` as a float, or an :class:`InputError` when it is not in [0, 10] m."""
    if not (isinstance(robot_radius, (int, float)) and np.isfinite(robot_radius) and 0 <= robot_radius <= 10):
        raise InputError(f"robot radius must be between 0 and 10 m, got {robot_radius!r}")
    return float(robot_radius)


def plan(grid: Grid, start_xy: tuple[float, float], goal_xy: tuple[float, float], *,
         planner: str | PlannerSpec = "mha", robot_radius: float = 0.2, dangers: Mapping[str, float] | None = None,
         field_params: FieldParams | None = None, search_params: SearchParams | None = None,
         traversable: np.ndarray | None = None, clearance: np.ndarray | None = None,
         keep_out: Mapping[float | str, float] | None = None, max_detour: float | None = None,
         safety: SafetyConfig | None = None, nav2: Nav2Params | None = None,
         family_margins: Mapping[str, float] | None = None, constraint: KeepOut | None = None,
         exposure: np.ndarray | None = None, coefficients: Mapping[int, float] | None = None,
         fields_source: FieldSource | None = None) -> Plan:
    """Plan one mission on a grid with one planner of the registry.

    Parameters
    ----------
    grid
        The floor plan (:func:`bimnav.floorplan`).
    start_xy, goal_xy
        World (x, y) in metres.
    planner
        A key of :data:`bimnav.mission.registry.PLANNERS` (``astar``, ``mha``, ``cost``, ``budget``, ``nav2``, ...).
    robot_radius
        Metres; obstacles are inflated by it (configuration space).
    dangers
        ``{family: coefficient}`` from :func:`bimnav.assess`, used by danger-weighted planners;
        objects of other families get ``field_params.default_danger``.
    traversable, clearance
        Precomputed configuration space (for this ``robot_radius``) and real clearance map,
        to reuse across planners; a ``traversable`` of another shape is an error.
    keep_out
        Keep-out margins in metres from the robot's body: ``{0.8: 1.0}`` keeps every object of
        danger >= 0.8 one metre away, ``{"Grinder": 2.0}`` a family; the strictest rule wins.
        None: ``safety``'s rules (default: :data:`bimnav.mission.safety.DEFAULT_KEEP_OUT`);
        ``{}``: none.
    max_detour
        The ``budget`` planner's detour budget (default ``safety.max_detour``, else 0.15).
    safety, nav2
        The safety settings and the ``nav2`` planner's Nav2 parameters.
    family_margins
        ``{family: metres}`` from the danger file's ``keep_out_m``.
    constraint, exposure
        The mission's keep-out constraint and exposure field, to reuse across planners.
    coefficients, fields_source
        Kept state to reuse (:class:`bimnav.mission.LiveMap` passes them): the emitter
        coefficients of this planner, and a callable ``(spec, field_params, goal) ->
        PotentialFields`` that returns the fields without rebuilding them.

    Raises
    ------
    InputError
        An unknown planner, a radius outside [0, 10] m, a ``traversable`` of the wrong shape.
    MissionError
        Start or goal off the map, inside an obstacle or closer to one than the radius.
    NoPathError
        The goal cannot be reached.

    Examples
    --------
    >>> from bimnav.grid import Grid
    >>> g = Grid(0.1, (0.0, 0.0), np.ones((20, 40), bool), np.full((20, 40), -1))
    >>> p = plan(g, (0.5, 1.0), (3.5, 1.0), planner="astar", robot_radius=0.0)
    >>> round(p.metrics["path_length_m"], 2), p.label
    (3.0, 'Naive A*')
    """
    spec = planner if isinstance(planner, PlannerSpec) else planner_spec(planner)
    robot_radius = check_robot_radius(robot_radius)
    fp = field_params if field_params is not None else FieldParams()
    sp = search_params if search_params is not None else SearchParams()
    cfg = safety if safety is not None else SafetyConfig()
    if keep_out is not None:
        cfg = SafetyConfig.checked({**cfg.model_dump(), **keep_out_setting(keep_out)})
    if clearance is None:
        clearance = clearance_map(grid.walkable, grid.resolution)
    if traversable is None:
        traversable = configuration_space(clearance, robot_radius, grid.walkable)
    elif traversable.shape != grid.shape:
        raise InputError(f"traversable mask of shape {traversable.shape} for a grid of shape {grid.shape}")
    start0, goal0 = mission_cells(grid, traversable, start_xy, goal_xy, sp.allow_corner_cutting)
    assessed = object_coefficients(grid, dict(dangers or {}), fp.default_danger, fp.boundary_danger)
    if exposure is None:
        exposure = exposure_field(grid, assessed, fp.decay_m)
    if constraint is None:
        constraint = keep_out_constraint(grid, traversable, object_margins(grid, assessed, cfg, family_margins),
                                         robot_radius, start0, goal0, allow_corner_cutting=sp.allow_corner_cutting,
                                         tolerance_m=cfg.relax_tolerance_m)
    region, start, goal = constraint.region, constraint.start, constraint.goal
    if not spec.smoothing:
        fp = fp.model_copy(update={"smoothing_sigma_m": 0.0})
    if spec.search in ("cost", "budget", "nav2"):  # they read only the repulsive potential: skip the walk
        fp = fp.model_copy(update={"attraction": "euclidean"})
    if coefficients is None:
        # a danger-weighted planner's coefficients are the assessed ones computed above
        coefficients = (assessed if spec.danger_weighted and dangers is not None else
                        object_coefficients(grid, dangers if spec.danger_weighted else None, fp.default_danger,
                                            fp.boundary_danger))
    common: dict[str, Any] = dict(allow_corner_cutting=sp.allow_corner_cutting, max_expansions=sp.max_expansions,
                                  time_budget_s=sp.time_budget_s)
    t0 = time.perf_counter()
    fields = None
    budget = None
    if spec.search == "astar":
        result = search.astar(region, start, goal, heuristic=sp.heuristic, **common)
    elif spec.search == "budget":
        f = max_detour if max_detour is not None else (cfg.max_detour if cfg.max_detour is not None
                                                       else DEFAULT_MAX_DETOUR)
        b = search.budget_astar(region, start, goal, exposure, f, iterations=cfg.budget_iterations,
                                heuristic=sp.heuristic, **common)
        result = b.result
        ends = len_cells(constraint.exit_path) + len_cells(constraint.entry_path)
        budget = {"max_detour": float(f), "weight": b.weight, "shortest_m": (b.shortest + ends) * grid.resolution,
                  "exposure_lower_bound": (b.lower_bound * grid.resolution
                                           + (path_exposure_m(constraint.exit_path, exposure, grid.resolution)
                                              + path_exposure_m(constraint.entry_path, exposure, grid.resolution))),
                  "budget_searches": b.searches}
    elif spec.search == "nav2":
        n2 = nav2 if nav2 is not None else Nav2Params()
        costmap = inflation_costmap(clearance, robot_radius, n2)
        result = search.cost_astar(region, start, goal, np.minimum(costmap, 252.0) / 252.0,
                                   alpha=n2.cost_travel_multiplier, heuristic=sp.heuristic, **common)
    else:
        if fields_source is not None:
            fields = fields_source(spec, fp, goal)
        else:
            fields = build_fields(emitter_labels(grid), goal, coefficients, grid.resolution, fp,
                                  walkable=region, allow_corner_cutting=sp.allow_corner_cutting)
        if spec.search == "mha":
            result = search.mhastar(region, start, goal,
                                    heuristics=mha_guides(fields, start, grid.resolution, sp.apf_weight),
                                    w1=sp.w1, w2=sp.w2, variant=sp.variant, anchor_heuristic=sp.anchor, **common)
        else:
            result = search.cost_astar(region, start, goal, fields.repulsive_smoothed, alpha=sp.alpha,
                                       heuristic=sp.heuristic, **common)
    elapsed = time.perf_counter() - t0
    if not result.found:
        why = {"max_expansions": "the expansion limit was reached", "time_budget": "the time budget ran out"}
        raise NoPathError(f"{spec.key}: no path found ({why.get(result.status, 'the goal is unreachable')})",
                          "raise --max-expansions / --time-budget, or check doors and the robot radius")
    path = constraint.join(result.path)
    waypoints = grid.cell_to_world(path)
    metrics: dict[str, Any] = path_metrics(grid, path, clearance)
    metrics.update({"exposure": path_exposure_m(path, exposure, grid.resolution),
                    "hazard_clearance_m": hazard_clearance(grid, path, assessed)})
    if budget is not None:
        metrics["detour"] = metrics["path_length_m"] / budget["shortest_m"] - 1.0 if budget["shortest_m"] else 0.0
    metrics.update({"expansions": int(result.expansions), "time_s": elapsed, "search_time_s": float(result.time_s),
                    "bound": float(result.bound), "cost": float(result.cost)})
    return Plan(planner=spec.key, label=spec.label, path=path, waypoints=waypoints,
                metrics=metrics,
                closest=closest_approaches(grid, path, [i for i in coefficients if i < len(grid.objects)],
                                           coefficients),
                fields=fields, coefficients=coefficients, search=result, robot_radius=robot_radius,
                resolution=grid.resolution, field_params=None if spec.search in ("astar", "budget", "nav2") else fp,
                search_params=sp, keep_out=keep_out_rows(grid, waypoints, constraint),
                warnings=list(constraint.warnings), budget=budget,
                nav2_params=(nav2 if nav2 is not None else Nav2Params()).model_dump() if spec.search == "nav2" else None)


def len_cells(path: np.ndarray) -> float:
    """Length in cells of a cell path (0 for one cell)."""
    return search.path_length(path)
