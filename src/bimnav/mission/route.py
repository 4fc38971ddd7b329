"""Routes across storeys: per-storey legs joined by lifts, ramps and (when allowed) stairs.

:func:`run_route` finds the transitions in the model (:func:`find_transitions`), prepares
every storey they serve (:func:`bimnav.mission.prepare_floor`, once per storey), puts a
landing cell on each storey a transition serves, and measures the walking distance
(:func:`bimnav.search.geodesic_distance`) from the start and from every landing to every
other landing and the goal on the same storey. A Dijkstra search over that small graph —
walks plus rides, each ride at its documented cost (:class:`bimnav.mission.config.RouteConfig`)
— gives the cheapest sequence of storeys and transitions, exactly for those costs. Each walk
of that sequence is then planned as an ordinary mission (:func:`plan_floor`: any planner,
any safety setting) on its storey. See docs/multistorey.md.
"""

from __future__ import annotations

import heapq
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import ndimage

from ..errors import InputError, MissionError, NoPathError, StoreyError
from ..floorplan import floor_height, plan_area, select_storey
from ..geometry.rasterize import rasterize
from ..scene import Scene, SceneObject
from ..search import geodesic_distance
from .config import MissionConfig, RouteConfig
from .plan import Plan
from .run import Floor, Progress, _quiet, load_model, plan_floor, prepare_floor

#: Words that name a lift in an element's name, family, type or ObjectType (not "forklift").
LIFT_NAME = re.compile(r"(?<![a-z])(lift|elevator|elevators|aufzug|fahrstuhl|ascenseur|ascensore)(?![a-z])", re.IGNORECASE)
RAMP_CLASSES = ("IfcRamp", "IfcRampFlight")
STAIR_CLASSES = ("IfcStair", "IfcStairFlight")
#: A storey is served by a lift whose body reaches from at most this far below its floor ...
LIFT_BELOW_M = 0.5
#: ... to at least this far above it (room for the car).
LIFT_ABOVE_M = 1.0
#: A ramp or stair end belongs to the storey whose floor is within this of the end's height.
END_TOLERANCE_M = 0.5


@dataclass
class Transition:
    """A lift, ramp or stair that joins storeys.

    Attributes
    ----------
    kind
        ``lift``, ``ramp`` or ``stair``.
    storeys
        The storeys it serves, lowest first (a ramp or stair: its two ends).
    ends
        Ramps and stairs: the world (x, y) of the end on each storey. Lifts: empty (the landing
        is the walkable cell nearest the lift's footprint on each storey).
    state
        ``on``; ``off`` (``--lift NAME=off``), ``too steep`` (a ramp over the slope limit),
        ``stairs not allowed`` (a stair without ``--stairs``).
    """

    name: str
    kind: str
    object_id: int
    global_id: str | None
    storeys: tuple[str, ...]
    elevations: tuple[float, ...]
    footprint: Any = None
    ends: dict[str, tuple[float, float]] = field(default_factory=dict)
    length_m: float = 0.0
    slope: float | None = None
    state: str = "on"

    @property
    def enabled(self) -> bool:
        return self.state == "on"

    def ride_cost(self, a: str, b: str, route: RouteConfig) -> float:
        """Metres-equivalent of going from storey ``a`` to ``b`` with this transition."""
        if self.kind == "lift":
            return route.lift_cost_m + route.lift_per_storey_m * abs(self.storeys.index(a) - self.storeys.index(b))
        return self.length_m * (route.ramp_factor if self.kind == "ramp" else route.stair_factor)

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "kind": self.kind, "global_id": self.global_id, "object_id": self.object_id,
                "storeys": list(self.storeys), "state": self.state,
                "length_m": round(self.length_m, 4) if self.kind != "lift" else None,
                "slope": None if self.slope is None else round(self.slope, 4)}


def _predefined(o: SceneObject) -> str | None:
    value = o.predefined_type or o.properties.get("Attributes.PredefinedType")
    return str(value).upper() if value else None


def is_lift(o: SceneObject) -> bool:
    """An IfcTransportElement ELEVATOR, or an element named as a lift (and not another transport kind).

    >>> is_lift(SceneObject(0, "Aufzug 3", name="Aufzug 3"))
    True
    >>> is_lift(SceneObject(0, "Forklift", name="Forklift"))
    False
    """
    kind = _predefined(o)
    if o.ifc_class == "IfcTransportElement" and kind == "ELEVATOR":
        return True
    if o.role in ("space", "slab", "door", "window", "ignore") or (kind and kind not in ("ELEVATOR", "NOTDEFINED",
                                                                                        "USERDEFINED")
                                                                  and o.ifc_class == "IfcTransportElement"):
        return False
    texts = (o.name, o.family, o.type_name or "", o.object_type or "")
    return any(LIFT_NAME.search(t or "") for t in texts)


def _storey_heights(scene: Scene) -> list[tuple[str, float]]:
    return sorted(((s.name, floor_height(scene, s)) for s in scene.storeys), key=lambda t: t[1])


def _ends(o: SceneObject) -> tuple[np.ndarray, np.ndarray, float, float] | None:
    """(low xy, high xy, z bottom, z top) of a ramp or stair body, for a straight run."""
    if o.mesh is None:
        return None
    v = o.mesh.vertices
    z = v[:, 2]
    z0, z1 = float(z.min()), float(z.max())
    rise = z1 - z0
    if rise < 0.1:
        return None
    high = v[z >= z1 - 0.05 * rise - 1e-6][:, :2].mean(axis=0)
    low_v = v[z <= z0 + 0.05 * rise + 1e-6][:, :2]
    d = np.hypot(*(low_v - high).T)
    low = low_v[d >= 0.5 * d.max()].mean(axis=0)
    return low, high, z0, z1


def _state(o: SceneObject, route: RouteConfig) -> str:
    states = route.lift_states
    for key in (o.global_id, o.name, o.family, "*"):
        if key and key in states:
            return states[key]
    return "on"


def find_transitions(scene: Scene, route: RouteConfig | None = None) -> list[Transition]:
    """Every lift, ramp and stair of ``scene`` that joins two or more storeys, with its state.

    Lifts serve each storey whose floor lies within their body's height (from
    :data:`LIFT_BELOW_M` below the bottom to :data:`LIFT_ABOVE_M` below the top). A ramp or a
    stair joins the storey at its low end and the one at its high end (floors within
    :data:`END_TOLERANCE_M`); its slope is rise over the run between its ends.

    Raises
    ------
    InputError
        A ``lifts`` key (``--lift NAME=off``) that names no lift.
    """
    route = route or RouteConfig()
    heights = _storey_heights(scene)
    out: list[Transition] = []
    lift_keys: set[str] = set()
    for o in scene.objects:
        if is_lift(o):
            lift_keys.update(k for k in (o.global_id, o.name, o.family) if k)
            if o.mesh is None and o.z_range is None:
                continue
            z0, z1 = o.mesh.z_range if o.mesh is not None else o.z_range  # type: ignore[misc]
            served = [(n, h) for n, h in heights if z0 - LIFT_BELOW_M <= h <= z1 - LIFT_ABOVE_M]
            if len(served) < 2:
                continue
            state = _state(o, route)
            out.append(Transition(o.name or o.family, "lift", o.id, o.global_id, tuple(n for n, _ in served),
                                  tuple(h for _, h in served), footprint=plan_area(o),
                                  state="off" if state == "off" else "on"))
            continue
        is_ramp = o.ifc_class in RAMP_CLASSES
        if not (is_ramp or o.ifc_class in STAIR_CLASSES):
            continue
        ends = _ends(o)
        if ends is None:
            continue
        low, high, z0, z1 = ends
        lo = min(heights, key=lambda t: abs(t[1] - z0), default=None)
        hi = min(heights, key=lambda t: abs(t[1] - z1), default=None)
        if lo is None or hi is None or lo[0] == hi[0] or abs(lo[1] - z0) > END_TOLERANCE_M \
                or abs(hi[1] - z1) > END_TOLERANCE_M:
            continue
        run = float(np.hypot(*(high - low)))
        rise = hi[1] - lo[1]
        slope = rise / run if run > 0 else math.inf
        state = "on"
        if is_ramp and slope > route.max_ramp_slope:
            state = "too steep"
        elif not is_ramp and not route.stairs:
            state = "stairs not allowed"
        out.append(Transition(o.name or o.family, "ramp" if is_ramp else "stair", o.id, o.global_id,
                              (lo[0], hi[0]), (lo[1], hi[1]), footprint=plan_area(o),
                              ends={lo[0]: (float(low[0]), float(low[1])), hi[0]: (float(high[0]), float(high[1]))},
                              length_m=float(math.hypot(run, rise)), slope=slope, state=state))
    unknown = [k for k in route.lift_states if k != "*" and k not in lift_keys]
    if unknown:
        names = sorted({t.name for t in out if t.kind == "lift"})
        raise InputError(f"no lift matches {unknown[0]!r}", f"lifts: {', '.join(names) or 'none in this model'}")
    return out


def landing_cell(floor: Floor, t: Transition, storey: str, reach_m: float) -> tuple[int, int] | None:
    """The traversable cell where the robot boards ``t`` on ``storey`` (None: none within reach).

    Lifts: the traversable cell nearest the lift's footprint (ties: nearest its centre).
    Ramps and stairs: the traversable cell nearest the end on that storey.
    """
    grid, trav = floor.grid, floor.traversable
    if not trav.any():
        return None
    reach = reach_m + floor.config.robot.radius_m
    cells = np.argwhere(trav)
    centres = grid.cell_to_world(cells)
    if t.kind == "lift":
        if t.footprint is None or t.footprint.is_empty:
            return None
        mask = rasterize(t.footprint, grid.origin, grid.shape, grid.resolution, all_touched=True)
        if not mask.any():
            return None
        d = ndimage.distance_transform_edt(~mask) * grid.resolution
        dist = d[cells[:, 0], cells[:, 1]]
        c = t.footprint.centroid
        key = np.round(dist / grid.resolution) + 1e-3 * np.hypot(centres[:, 0] - c.x, centres[:, 1] - c.y)
    else:
        x, y = t.ends[storey]
        dist = np.hypot(centres[:, 0] - x, centres[:, 1] - y)
        key = dist
    k = int(np.argmin(key))
    if dist[k] > reach:
        return None
    return int(cells[k, 0]), int(cells[k, 1])


@dataclass
class Leg:
    """One walk of a route on one storey, planned by every planner of the config."""

    storey: str
    elevation_m: float
    floor: Floor
    start: tuple[float, float]
    goal: tuple[float, float]
    plans: list[Plan]
    chosen_key: str

    @property
    def chosen(self) -> Plan:
        return next(p for p in self.plans if p.planner == self.chosen_key)


@dataclass
class RouteResult:
    """What :func:`run_route` returns: the legs, the rides between them, and what was considered."""

    config: MissionConfig
    model: str
    start: tuple[float, float, str]
    goal: tuple[float, float, str]
    legs: list[Leg]
    rides: list[dict[str, Any]]
    transitions: list[Transition]
    cost_m: float
    notes: list[str] = field(default_factory=list)

    @property
    def storeys(self) -> list[str]:
        """The storeys the route walks on, in order of first use."""
        return list(dict.fromkeys(leg.storey for leg in self.legs))

    @property
    def path_length_m(self) -> float:
        """Walked metres: the chosen planner's legs plus the ramps and stairs ridden."""
        walk = sum(float(leg.chosen.metrics["path_length_m"]) for leg in self.legs)
        return walk + sum(r["length_m"] or 0.0 for r in self.rides if r["kind"] != "lift")

    def mission_info(self) -> dict[str, Any]:
        return {"model": self.model, "start": [self.start[0], self.start[1]], "start_storey": self.start[2],
                "goal": [self.goal[0], self.goal[1]], "goal_storey": self.goal[2],
                "robot_radius_m": self.config.robot.radius_m}


def _dijkstra(edges: dict[Any, list[tuple[Any, float, Any]]], source: Any, target: Any) -> list[tuple[Any, Any]] | None:
    """The cheapest ``[(node, edge), ...]`` from source to target (edge = how a node was entered)."""
    best = {source: 0.0}
    prev: dict[Any, tuple[Any, Any]] = {}
    heap = [(0.0, 0, source)]
    count = 1
    while heap:
        d, _, u = heapq.heappop(heap)
        if u == target:
            break
        if d > best.get(u, math.inf):
            continue
        for v, w, how in edges.get(u, ()):
            nd = d + w
            if nd < best.get(v, math.inf) - 1e-12:
                best[v] = nd
                prev[v] = (u, how)
                heapq.heappush(heap, (nd, count, v))
                count += 1
    if target not in best:
        return None
    out = [(target, None)]
    node = target
    while node != source:
        u, how = prev[node]
        out[-1] = (node, how)
        out.append((u, None))
        node = u
    return list(reversed(out))


def _storey_name(scene: Scene, name: str | None) -> str:
    s = select_storey(scene, name)
    if s is None:
        raise StoreyError("this model has no storeys, so a route cannot change storey",
                          "drop --start-storey / --goal-storey")
    return s.name


def run_route(model: str | Path | Scene, config: MissionConfig | None = None, *,
              start: Sequence[Any], goal: Sequence[Any], progress: Progress | None = None,
              floors: dict[str, Floor] | None = None) -> RouteResult:
    """Plan a route whose start and goal may lie on different storeys.

    Parameters
    ----------
    model
        A model file or a loaded :class:`Scene` with storeys.
    config
        Every setting; ``config.route`` says which transitions may be used and their costs.
    start, goal
        ``(x, y, storey)`` in world metres; a storey of None is the config's storey (default:
        the lowest with walkable space).
    floors
        Prepared floors by storey name to reuse (filled in as storeys are prepared).

    Raises
    ------
    StoreyError
        An unknown storey, or a model without storeys.
    MissionError
        Start or goal off the map, in an obstacle, or too close to one.
    NoPathError
        No sequence of walks and enabled transitions joins them.

    Examples
    --------
    >>> from bimnav.examples import example_path
    >>> cfg = MissionConfig(planners=("astar",), baseline=None)
    >>> r = run_route(example_path("hospital_wing.ifc"), cfg, start=(4, 2, "Ground"), goal=(4, 6, "Ward"))
    >>> [leg.storey for leg in r.legs], r.rides[0]["name"]
    (['Ground', 'Ward'], 'Bed Lift 1')
    """
    config = config or MissionConfig()
    say = progress or _quiet
    start_xy, goal_xy = _point(start, "start"), _point(goal, "goal")
    scene = model if isinstance(model, Scene) else load_model(model, config, progress)
    name = str(model) if not isinstance(model, Scene) else (scene.source or "scene")
    s_storey = _storey_name(scene, start[2] if len(start) > 2 and start[2] is not None else config.floor.storey)
    g_storey = _storey_name(scene, goal[2] if len(goal) > 2 and goal[2] is not None else config.floor.storey)
    transitions = find_transitions(scene, config.route)
    usable = [t for t in transitions if t.enabled]
    floors = floors if floors is not None else {}
    notes: list[str] = []

    def floor_of(storey: str) -> Floor | None:
        if storey not in floors:
            say(f"preparing storey {storey!r}")
            try:
                floors[storey] = prepare_floor(scene, config.with_(floor={"storey": storey}))
                floors[storey].model = name
            except StoreyError as exc:
                if storey in (s_storey, g_storey):
                    raise
                notes.append(f"storey {storey!r} skipped: {exc}")
                return None
        return floors[storey]

    elevation = {s.name: floor_height(scene, s) for s in scene.storeys}
    start_floor, goal_floor = floor_of(s_storey), floor_of(g_storey)
    assert start_floor is not None and goal_floor is not None
    s_cell = _checked_cell(start_floor, start_xy, "start")
    g_cell = _checked_cell(goal_floor, goal_xy, "goal")
    # nodes: ("start",), ("goal",), (transition index, storey)
    at: dict[Any, tuple[str, tuple[int, int]]] = {("start",): (s_storey, s_cell), ("goal",): (g_storey, g_cell)}
    for i, t in enumerate(usable):
        for storey in t.storeys:
            fl = floor_of(storey)
            cell = landing_cell(fl, t, storey, config.route.landing_reach_m) if fl is not None else None
            if cell is None:
                notes.append(f"{t.kind} {t.name!r}: no landing within reach on storey {storey!r}")
                continue
            at[(i, storey)] = (storey, cell)
    edges: dict[Any, list[tuple[Any, float, Any]]] = {}
    by_storey: dict[str, list[Any]] = {}
    for node, (storey, _) in at.items():
        by_storey.setdefault(storey, []).append(node)
    allow_cc = config.search.allow_corner_cutting
    for storey, nodes in by_storey.items():
        fl = floors[storey]
        for a in nodes:
            if a == ("goal",):
                continue
            dist = geodesic_distance(fl.traversable, at[a][1], allow_corner_cutting=allow_cc)
            for b in nodes:
                if b == a or b == ("start",):
                    continue
                d = float(dist[at[b][1]])
                if math.isfinite(d):
                    edges.setdefault(a, []).append((b, d * fl.grid.resolution, ("walk", storey)))
    for i, t in enumerate(usable):
        served = [s for s in t.storeys if (i, s) in at]
        for a in served:
            for b in served:
                if a != b:
                    edges.setdefault((i, a), []).append(((i, b), t.ride_cost(a, b, config.route), ("ride", i)))
    say(f"searching {len(at)} landings and {sum(len(v) for v in edges.values())} links")
    found = _dijkstra(edges, ("start",), ("goal",))
    if found is None:
        off = [f"{t.name} ({t.state})" for t in transitions if not t.enabled]
        raise NoPathError(f"no route joins storey {s_storey!r} and storey {g_storey!r}",
                          ("not usable: " + ", ".join(off)) if off else
                          "the model has no lift, ramp or stair joining them (stairs need --stairs)")
    cost = 0.0
    for k in range(1, len(found)):
        cost += next(w for v, w, how in edges[found[k - 1][0]] if v == found[k][0] and how == found[k][1])
    # walks between consecutive nodes on one storey merge into one leg
    chosen_key = config.planners[-1]
    legs: list[Leg] = []
    rides: list[dict[str, Any]] = []
    leg_from = found[0][0]
    for k in range(1, len(found)):
        node, how = found[k]
        if how[0] == "ride":
            t = usable[how[1]]
            a, b = at[found[k - 1][0]], at[node]
            fa, fb = floors[a[0]], floors[b[0]]
            if found[k - 1][0] != leg_from:
                legs.append(_leg(floors, at, leg_from, found[k - 1][0], config, elevation, chosen_key, say))
            rides.append({**t.as_dict(), "from_storey": a[0], "to_storey": b[0],
                          "cost_m": round(t.ride_cost(a[0], b[0], config.route), 4),
                          "from": [round(float(v), 4) for v in fa.grid.cell_to_world(a[1])],
                          "to": [round(float(v), 4) for v in fb.grid.cell_to_world(b[1])],
                          "from_z": elevation.get(a[0]), "to_z": elevation.get(b[0])})
            leg_from = node
    if leg_from != ("goal",) or not legs:
        legs.append(_leg(floors, at, leg_from, ("goal",), config, elevation, chosen_key, say))
    return RouteResult(config=config, model=name, start=(*start_xy, s_storey), goal=(*goal_xy, g_storey), legs=legs,
                       rides=rides, transitions=transitions, cost_m=cost, notes=notes)


def _point(p: Sequence[Any], what: str) -> tuple[float, float]:
    """(x, y) of an ``(x, y[, storey])``, or one :class:`InputError` line."""
    try:
        if len(p) not in (2, 3):
            raise ValueError
        x, y = float(p[0]), float(p[1])
    except (TypeError, ValueError):
        raise InputError(f"{what} must be (x, y, storey) in metres, got {p!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"{what} must be finite, got {p!r}")
    return x, y


def _checked_cell(floor: Floor, xy: tuple[float, float], what: str) -> tuple[int, int]:
    rc = floor.grid.cell_of(xy, what)
    if not floor.traversable[rc]:
        obj = floor.grid.object_at(rc)
        where = f"inside {obj.family!r}" if obj is not None else (
            "outside the walkable floor" if not floor.grid.walkable[rc] else "closer to an obstacle than the robot radius")
        raise MissionError(f"{what} ({xy[0]:.2f}, {xy[1]:.2f}) on storey {floor.grid.storey!r} is {where}")
    return rc


def _leg(floors: dict[str, Floor], at: dict[Any, tuple[str, tuple[int, int]]], a: Any, b: Any,
         config: MissionConfig, elevation: dict[str, float], chosen_key: str, say: Progress) -> Leg:
    storey = at[a][0]
    fl = floors[storey]
    ax, ay = fl.grid.cell_to_world(at[a][1])
    bx, by = fl.grid.cell_to_world(at[b][1])
    a_xy = (float(ax), float(ay))
    b_xy = (float(bx), float(by))
    say(f"storey {storey!r}: planning {a_xy} -> {b_xy}")
    plans = plan_floor(fl, a_xy, b_xy, fl.config.with_(planners=config.planners, baseline=config.baseline))
    return Leg(storey=storey, elevation_m=float(elevation.get(storey, 0.0)), floor=fl, start=a_xy, goal=b_xy,
               plans=plans, chosen_key=chosen_key)
