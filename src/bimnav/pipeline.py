"""A mission on a grid: configuration space, fields, search and metrics, in one call.

Planners (``planner=``):

``astar``
    Naive A*, Euclidean heuristic, geometric cost: the paper's baseline.
``mha``
    Shared Multi-Heuristic A*: an admissible anchor plus two inadmissible heuristics built
    from the potential field (the APF ``U_att + sum U_rep`` rescaled to distance units, and
    D_goal + ``apf_weight`` x ``U_rep``). By default the anchor is the walking distance to the
    goal and D_goal the danger-weighted walking distance; ``SearchParams.anchor`` and
    ``FieldParams.attraction`` set to ``"euclidean"`` give the paper's straight lines. Path
    cost stays geometric length, so the result is within ``w1 * w2`` of the shortest path.
``cost``
    Cost-aware A*: the repulsive potential enters the edge cost,
    ``length x (1 + alpha x U_rep)``, as Nav2's Smac 2D planner does; optimal for that cost.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy import ndimage

from .errors import InputError, MissionError, NoPathError
from .fields import FieldParams, PotentialFields, build_fields
from .floorplan.inflate import clearance_map
from .grid import Grid
from .report.metrics import closest_approaches, path_metrics

PlannerName = Literal["astar", "mha", "cost"]
PLANNERS: tuple[str, ...] = ("astar", "mha", "cost")
EMITTING_ROLES = ("obstacle", "stair", "door")


class SearchParams(BaseModel):
    """Search settings shared by the planners."""

    model_config = ConfigDict(extra="forbid")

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


@dataclass
class Plan:
    """The outcome of one planner on one mission."""

    planner: str
    path: np.ndarray  # (N, 2) cells, start to goal
    waypoints: np.ndarray  # (N, 2) world metres
    metrics: dict[str, Any]
    closest: list[dict[str, Any]]
    fields: PotentialFields | None
    coefficients: dict[int, float]
    search: Any  # bimnav.search.SearchResult
    params: dict[str, Any] = field(default_factory=dict)

    def summary(self) -> dict[str, Any]:
        """JSON-ready numbers of this plan (what ``report.json`` holds per planner)."""
        out = {"planner": self.planner}
        out.update({k: _round(v) for k, v in self.metrics.items()})
        out["closest_approach"] = self.closest
        out["params"] = self.params
        return out


def _round(v: Any) -> Any:
    if isinstance(v, float):
        return round(v, 6) if np.isfinite(v) else None
    return v


BOUNDARY_FAMILY = "Floor boundary"


def boundary_id(grid: Grid) -> int:
    """The label the pipeline gives to non-walkable cells that belong to no object (outside the floor)."""
    return len(grid.objects)


def emitter_labels(grid: Grid) -> np.ndarray:
    """Labels for the repulsive field: open doors emit nothing; unlabelled non-walkable cells (the edge
    of the floor, unknown map cells) form one extra 'floor boundary' emitter so paths do not hug it."""
    labels = grid.labels.copy()
    for door in grid.metadata.get("open_door_ids", []):
        labels[labels == door] = -1
    labels[(labels < 0) & ~grid.walkable] = boundary_id(grid)
    return labels


def object_coefficients(grid: Grid, dangers: Mapping[str, float] | None = None,
                        default: float = 0.5, boundary: float = 0.2) -> dict[int, float]:
    """Danger coefficient of every object present in the grid that emits a repulsive potential.

    Open doors stay passable and emit nothing. With ``dangers=None`` every object gets
    ``default`` (the paper's uniform scaling factor); otherwise an object's coefficient is its
    family's assessed danger, else a danger given in the model itself, else ``default``.
    The floor boundary (:func:`emitter_labels`) counts as static structure: ``boundary`` when
    danger-weighted, ``default`` when uniform.
    """
    open_doors = set(grid.metadata.get("open_door_ids", []))
    present = np.unique(grid.labels[grid.labels >= 0])
    out: dict[int, float] = {}
    for obj_id in present.tolist():
        obj = grid.objects[obj_id]
        if obj_id in open_doors or obj.role not in EMITTING_ROLES:
            continue
        if dangers is None:
            c = default
        elif obj.family in dangers:
            c = dangers[obj.family]
        elif obj.danger is not None:
            c = obj.danger
        else:
            c = default
        out[obj_id] = float(min(1.0, max(0.0, c)))
    if ((grid.labels < 0) & ~grid.walkable).any():
        out[boundary_id(grid)] = default if dangers is None else boundary
    return out


def _nearest_free_hint(grid: Grid, traversable: np.ndarray, cell: tuple[int, int]) -> str:
    if not traversable.any():
        return "no cell is far enough from obstacles for this robot radius; try a smaller --robot-radius"
    _, (rows, cols) = ndimage.distance_transform_edt(~traversable, return_indices=True)
    near = (int(rows[cell]), int(cols[cell]))
    x, y = grid.cell_to_world(near)
    return f"the nearest free point is ({x:.2f}, {y:.2f})"


def configuration_space(grid: Grid, clearance: np.ndarray, robot_radius: float) -> np.ndarray:
    """Cells where the centre of a round robot of ``robot_radius`` metres may be."""
    return clearance > robot_radius if robot_radius > 0 else grid.walkable.copy()


def mission_cells(grid: Grid, traversable: np.ndarray, start_xy: tuple[float, float],
                  goal_xy: tuple[float, float], allow_corner_cutting: bool = False
                  ) -> tuple[tuple[int, int], tuple[int, int]]:
    """Start and goal cells, checked: on the map, on free floor, reachable by the robot.

    Reachable as the planners move: without corner cutting a diagonal step needs both
    orthogonal cells free, so the floor is 4-connected; with it, 8-connected.
    """
    cells = []
    for what, xy in (("start", start_xy), ("goal", goal_xy)):
        rc = grid.cell_of(xy, what)
        if not grid.walkable[rc]:
            obj = grid.object_at(rc)
            inside = f"inside {obj.family!r}" if obj is not None else "outside the walkable floor"
            raise MissionError(f"{what} ({xy[0]:.2f}, {xy[1]:.2f}) is {inside}", _nearest_free_hint(grid, traversable, rc))
        if not traversable[rc]:
            raise MissionError(f"{what} ({xy[0]:.2f}, {xy[1]:.2f}) is closer to an obstacle than the robot radius",
                               _nearest_free_hint(grid, traversable, rc))
        cells.append(rc)
    structure = np.ones((3, 3), bool) if allow_corner_cutting else None  # None: 4-connected
    components, _ = ndimage.label(traversable, structure=structure)
    if components[cells[0]] != components[cells[1]]:
        raise NoPathError(f"the goal ({goal_xy[0]:.2f}, {goal_xy[1]:.2f}) cannot be reached from the start",
                          "they lie in separate areas: check closed doors, the storey and the robot radius")
    return cells[0], cells[1]


def mha_heuristics(fields: PotentialFields, start: tuple[int, int], resolution: float,
                   apf_weight: float) -> list[np.ndarray]:
    """The two inadmissible MHA* heuristics of a mission from ``start``, in cells.

    1. the APF itself rescaled so its attractive part is a distance to the goal
       (``U_total / (0.5 k_att)`` = ``D_goal + U_rep / (0.5 k_att)``; with ``k_att = 0`` the
       potential alone);
    2. the distance to the goal + ``apf_weight`` x the (smoothed) repulsive potential: with the
       default weight 6 a more cautious guide than the APF's 2 (at ``k_att = 1``). With equal
       weights the two guides would be one (the search then shares their queue).

    Both measure the distance to the goal as the fields do (``FieldParams.attraction``). A
    danger-weighted walking distance counts cost, not metres, and MHA* lets a guide expand
    only while its keys stay within ``w2`` of the anchor's, so a guide worth more than the
    walk would be shut out exactly on the dangerous floors it should lead round. It is
    therefore scaled so that at the start it equals the length of the walk it prefers
    (``walk_length / goal_distance`` at the start); the order it ranks cells in is unchanged.
    """
    p = fields.params
    d_start = float(fields.goal_distance[start])
    ratio = np.float32(fields.walk_length[start] / d_start if d_start > 0 else 1.0)
    attractive = ratio * fields.attractive
    total = attractive + fields.repulsive_smoothed if p.sign == "standard" else fields.repulsive_smoothed - attractive
    scale = 0.5 * p.k_att if p.k_att > 0 else 1.0
    apf = total / np.float32(scale * resolution)
    mix = (ratio * fields.goal_distance + np.float32(apf_weight) * fields.repulsive_smoothed) / np.float32(resolution)
    return [apf.astype(np.float32), mix.astype(np.float32)]


def plan(grid: Grid, start_xy: tuple[float, float], goal_xy: tuple[float, float], *,
         planner: str = "mha", robot_radius: float = 0.2, dangers: Mapping[str, float] | None = None,
         field_params: FieldParams = FieldParams(), search_params: SearchParams = SearchParams(),
         traversable: np.ndarray | None = None, clearance: np.ndarray | None = None) -> Plan:
    """Plan one mission on a grid.

    Parameters
    ----------
    grid
        The floor plan (:func:`bimnav.floorplan`).
    start_xy, goal_xy
        World (x, y) in metres.
    planner
        ``astar``, ``mha`` or ``cost`` (see the module docstring).
    robot_radius
        Metres; obstacles are inflated by it (configuration space).
    dangers
        ``{family: coefficient}`` from :func:`bimnav.assess`; objects of other families get
        ``field_params.default_danger``. None: every object gets the default (uniform).
    traversable, clearance
        Precomputed configuration space and real clearance map, to reuse across planners.

    Raises
    ------
    MissionError
        Start or goal off the map, inside an obstacle or closer to one than the radius.
    NoPathError
        The goal cannot be reached.

    Examples
    --------
    >>> from bimnav.grid import Grid
    >>> g = Grid(0.1, (0.0, 0.0), np.ones((20, 40), bool), np.full((20, 40), -1))
    >>> p = plan(g, (0.5, 1.0), (3.5, 1.0), planner="astar", robot_radius=0.0)
    >>> round(p.metrics["path_length_m"], 2)
    3.0
    """
    from . import search

    if planner not in PLANNERS:
        raise InputError(f"unknown planner {planner!r}", f"choose one of {', '.join(PLANNERS)}")
    if not (np.isfinite(robot_radius) and 0 <= robot_radius <= 10):
        raise InputError(f"robot radius must be between 0 and 10 m, got {robot_radius!r}")
    if clearance is None:
        clearance = clearance_map(grid.walkable, grid.resolution)
    if traversable is None:
        traversable = configuration_space(grid, clearance, robot_radius)
    start, goal = mission_cells(grid, traversable, start_xy, goal_xy, search_params.allow_corner_cutting)
    coefficients = object_coefficients(grid, dangers, field_params.default_danger, field_params.boundary_danger)
    common = dict(allow_corner_cutting=search_params.allow_corner_cutting,
                  max_expansions=search_params.max_expansions, time_budget_s=search_params.time_budget_s)
    t0 = time.perf_counter()
    fields = None
    if planner == "astar":
        result = search.astar(traversable, start, goal, heuristic=search_params.heuristic, **common)
    else:
        # cost-aware A* reads only the repulsive potential: skip the walking-distance transform
        build_params = field_params if planner == "mha" else field_params.model_copy(update={"attraction": "euclidean"})
        fields = build_fields(emitter_labels(grid), goal, coefficients, grid.resolution, build_params,
                              walkable=traversable, allow_corner_cutting=search_params.allow_corner_cutting)
        if planner == "mha":
            result = search.mhastar(traversable, start, goal,
                                    heuristics=mha_heuristics(fields, start, grid.resolution, search_params.apf_weight),
                                    w1=search_params.w1, w2=search_params.w2, variant=search_params.variant,
                                    anchor_heuristic=search_params.anchor, **common)
        else:
            result = search.cost_astar(traversable, start, goal, fields.repulsive_smoothed, alpha=search_params.alpha,
                                       heuristic=search_params.heuristic, **common)
    elapsed = time.perf_counter() - t0
    if not result.found:
        why = {"max_expansions": "the expansion limit was reached", "time_budget": "the time budget ran out"}
        raise NoPathError(f"{planner}: no path found ({why.get(result.status, 'the goal is unreachable')})",
                          "raise --max-expansions / --time-budget, or check doors and the robot radius")
    metrics = path_metrics(grid, result.path, clearance)
    metrics.update({"expansions": int(result.expansions), "time_s": elapsed, "search_time_s": float(result.time_s),
                    "bound": float(result.bound), "cost": float(result.cost)})
    params: dict[str, Any] = {"robot_radius_m": robot_radius, "resolution_m": grid.resolution}
    if planner != "astar":
        params["fields"] = field_params.model_dump()
    params["search"] = search_params.model_dump()
    return Plan(planner=planner, path=result.path, waypoints=grid.cell_to_world(result.path), metrics=metrics,
                closest=closest_approaches(grid, result.path, [i for i in coefficients if i < len(grid.objects)],
                                           coefficients),
                fields=fields, coefficients=coefficients, search=result, params=params)
