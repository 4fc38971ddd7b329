"""Keep-out margins per danger as hard constraints, relaxed only where no route keeps them.

A rule ``danger >= D -> keep M metres`` (``--keep-out D=M``), a family's ``keep_out_m`` in the
manual danger file, or a mapping in the Python API gives each object a margin: the robot's
centre must stay at least ``robot radius + margin`` from the object's footprint. Each object
gets its own forbidden zone, from the exact distance of every cell centre to its footprint
(shapely, in a window round the object, like :func:`bimnav.fields.repulsive_field`), and the
zones are taken out of the configuration space every planner searches.

Where no route keeps every margin, only the margins that block are lowered, each as little as
needed (bisection per blocking object, the most dangerous first), and a warning says so. A
start or goal inside a zone is not an error: the path leaves (enters) it the shortest way.

The default policy keeps every object of danger >= 0.8 at :data:`DEFAULT_MARGIN_M` (0.5 m).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from pydantic import Field, field_validator
from scipy import ndimage

from .. import search
from .._settings import Settings
from ..grid import Grid

DEFAULT_MARGIN_M = 0.5
"""Metres the default policy keeps between the robot's body and any object of danger >= 0.8."""
DEFAULT_KEEP_OUT: tuple[tuple[float, float], ...] = ((0.8, DEFAULT_MARGIN_M),)


class SafetyConfig(Settings):
    """What a user states about safety: keep-out margins per danger or family, and a detour budget.

    Examples
    --------
    >>> SafetyConfig().keep_out
    ((0.8, 0.5),)
    >>> SafetyConfig(keep_out={0.8: 1.0, 0.5: 0.3}).margin_for(0.9, "Grinder")
    1.0
    >>> SafetyConfig(keep_out=(), keep_out_families={"Grinder": 2.0}).margin_for(0.1, "grinder")
    2.0
    """

    keep_out: tuple[tuple[float, float], ...] = Field(
        DEFAULT_KEEP_OUT, description="keep-out rules (danger threshold, metres from the robot's body)")
    keep_out_families: tuple[tuple[str, float], ...] = Field(
        (), description="keep-out margins by family, metres from the robot's body")
    max_detour: float | None = Field(None, ge=0, le=100, description="detour budget: at most (1+F) x the shortest length")
    relax_tolerance_m: float = Field(0.02, gt=0, le=1, description="precision of the margin relaxation, m")
    budget_iterations: int = Field(6, ge=0, le=40, description="bisection steps of the detour-budget search")

    @field_validator("keep_out", mode="before")
    @classmethod
    def _rules(cls, v: Any) -> Any:
        if isinstance(v, Mapping):
            v = tuple((float(k), float(m)) for k, m in v.items())
        for rule in v or ():
            d, m = rule
            if not (0.0 <= float(d) <= 1.0):
                raise ValueError(f"keep-out danger threshold {d!r} is outside [0, 1]")
            if not (math.isfinite(float(m)) and 0.0 <= float(m) <= 50.0):
                raise ValueError(f"keep-out margin {m!r} must be between 0 and 50 m")
        return v

    @field_validator("keep_out_families", mode="before")
    @classmethod
    def _families(cls, v: Any) -> Any:
        if isinstance(v, Mapping):
            v = tuple((str(k), float(m)) for k, m in v.items())
        for _, m in v or ():
            if not (math.isfinite(float(m)) and 0.0 <= float(m) <= 50.0):
                raise ValueError(f"keep-out margin {m!r} must be between 0 and 50 m")
        return v

    def margin_for(self, danger: float, family: str, family_margin: float | None = None) -> float:
        """The strictest margin any rule gives an object of ``danger`` and ``family`` (0: none)."""
        out = [m for d, m in self.keep_out if danger >= d]
        fold = family.casefold()
        out += [m for f, m in self.keep_out_families if f.casefold() == fold]
        if family_margin is not None:
            out.append(family_margin)
        return max(out, default=0.0)


def keep_out_setting(value: Any) -> dict[str, Any]:
    """``SafetyConfig`` fields from the API's ``keep_out``: ``{0.8: 1.0}`` (danger) or ``{"Grinder": 2}`` (family).

    >>> keep_out_setting({0.8: 1.0, "Forklift": 3})
    {'keep_out': ((0.8, 1.0),), 'keep_out_families': (('Forklift', 3.0),)}
    """
    if value is None:
        return {}
    rules, families = [], []
    for k, m in dict(value).items():
        if isinstance(k, str):
            families.append((k, float(m)))
        else:
            rules.append((float(k), float(m)))
    return {"keep_out": tuple(rules), "keep_out_families": tuple(families)}


# --- the objects and their footprints ------------------------------------------------------
def object_footprint(grid: Grid, obj_id: int):
    """The object's plan footprint at the robot's height band (shapely), else its cells' squares."""
    cache = grid.metadata.setdefault("_footprints", {})
    if obj_id in cache:
        return cache[obj_id]
    obj = grid.objects[obj_id]
    geom = None
    band = grid.metadata.get("band")
    try:
        if band is not None and getattr(obj, "mesh", None) is not None:
            from ..geometry.section import band_footprint

            geom = band_footprint(obj.mesh, band[0], band[1])
        elif getattr(obj, "footprint", None) is not None:
            geom = obj.footprint
    except (ValueError, RuntimeError, TypeError):  # a mesh that will not cut: the raster stands in
        geom = None
    if geom is None or geom.is_empty:
        cells = np.argwhere(grid.labels == obj_id)
        r = grid.resolution
        xy = grid.cell_to_world(cells) - r / 2
        geom = shapely.union_all(shapely.box(xy[:, 0], xy[:, 1], xy[:, 0] + r, xy[:, 1] + r))
    cache[obj_id] = geom
    return geom


@dataclass
class Margin:
    """One object's keep-out margin: asked, and what the constraint kept (after any relaxation)."""

    obj_id: int
    danger: float
    asked_m: float
    kept_m: float  # the margin the configuration space enforces (relaxed below asked_m when it blocked)
    window: tuple[slice, slice]
    distance: np.ndarray  # metres from each window cell centre to the footprint
    start_inside: bool = False
    goal_inside: bool = False

    @property
    def relaxed(self) -> bool:
        return self.kept_m < self.asked_m - 1e-9


def object_margins(grid: Grid, coefficients: Mapping[int, float], safety: SafetyConfig,
                   family_margins: Mapping[str, float] | None = None) -> dict[int, tuple[float, float]]:
    """``{object id: (danger, margin_m)}`` of every object on the grid a rule gives a margin > 0."""
    fam = {k.casefold(): v for k, v in (family_margins or {}).items()}
    out: dict[int, tuple[float, float]] = {}
    for obj_id, c in coefficients.items():
        if not 0 <= obj_id < len(grid.objects):
            continue
        family = grid.objects[obj_id].family
        m = safety.margin_for(c, family, fam.get(family.casefold()))
        if m > 0:
            out[obj_id] = (float(c), float(m))
    return out


def _distances(grid: Grid, obj_id: int, reach_m: float) -> tuple[tuple[slice, slice], np.ndarray]:
    rows, cols = grid.shape
    box = ndimage.find_objects((grid.labels == obj_id).astype(np.int32))[0]
    pad = math.ceil(reach_m / grid.resolution) + 2
    r0, r1 = max(0, box[0].start - pad), min(rows, box[0].stop + pad)
    c0, c1 = max(0, box[1].start - pad), min(cols, box[1].stop + pad)
    rr, cc = np.mgrid[r0:r1, c0:c1]
    xy = grid.cell_to_world(np.stack([rr.ravel(), cc.ravel()], axis=1))
    geom = object_footprint(grid, obj_id)
    d = shapely.distance(shapely.points(xy[:, 0], xy[:, 1]), geom).reshape(rr.shape)
    return (slice(r0, r1), slice(c0, c1)), d.astype(np.float64)


# --- the constraint ---------------------------------------------------------------------------
@dataclass
class KeepOut:
    """The keep-out constraint of one mission: margins, the region planners search, exit/entry paths."""

    margins: list[Margin]
    robot_radius: float
    region: np.ndarray  # traversable cells outside every (kept) zone
    start: tuple[int, int]  # where the constrained part of the path starts / ends
    goal: tuple[int, int]
    exit_path: np.ndarray  # cells from the mission start to ``start`` (one cell when the start is outside)
    entry_path: np.ndarray  # cells from ``goal`` to the mission goal
    warnings: list[str] = field(default_factory=list)
    checks: int = 0

    def join(self, main: np.ndarray) -> np.ndarray:
        """The whole path: exit, the planner's path, entry."""
        return np.concatenate([self.exit_path[:-1], main, self.entry_path[1:]]).astype(np.int64)


def _zone(m: Margin, radius: float, margin: float) -> np.ndarray:
    return m.distance < radius + margin


def _region(traversable: np.ndarray, margins: Sequence[Margin], radius: float, values: Mapping[int, float],
            skip: AbstractSet[int] = frozenset()) -> np.ndarray:
    k = traversable.copy()
    for m in margins:
        if m.obj_id in skip:
            continue
        k[m.window] &= ~_zone(m, radius, values[m.obj_id])
    return k


def _inside(m: Margin, cell: tuple[int, int], radius: float, margin: float) -> bool:
    r, c = cell[0] - m.window[0].start, cell[1] - m.window[1].start
    if not (0 <= r < m.distance.shape[0] and 0 <= c < m.distance.shape[1]):
        return False
    return bool(m.distance[r, c] < radius + margin)


class _Checker:
    def __init__(self, traversable, margins, radius, start, goal, corner_cutting):
        self.t, self.margins, self.radius = traversable, margins, radius
        self.start, self.goal = start, goal
        self.structure = np.ones((3, 3), bool) if corner_cutting else None
        self.count = 0

    def regions(self, values: Mapping[int, float]):
        """(K, A_s, A_g, K_s, K_g): the region; the cells the start / goal reach ignoring only their own zones."""
        k = _region(self.t, self.margins, self.radius, values)
        out = [k]
        for cell in (self.start, self.goal):
            own = {m.obj_id for m in self.margins if _inside(m, cell, self.radius, values[m.obj_id])}
            ks = k if not own else _region(self.t, self.margins, self.radius, values, own)
            self.count += 1
            lab, _ = ndimage.label(ks, structure=self.structure)
            out.append(lab == lab[cell] if ks[cell] else np.zeros_like(ks))
            out.append(ks)
        k, a_s, k_s, a_g, k_g = out
        return k, a_s, a_g, k_s, k_g

    def feasible(self, values: Mapping[int, float]) -> bool:
        k, a_s, a_g, _, _ = self.regions(values)
        return bool((k & a_s & a_g).any())


def keep_out_constraint(grid: Grid, traversable: np.ndarray, margins: Mapping[int, tuple[float, float]],
                        robot_radius: float, start: tuple[int, int], goal: tuple[int, int], *,
                        allow_corner_cutting: bool = False, tolerance_m: float = 0.02) -> KeepOut:
    """The keep-out constraint of a mission (cells): zones per object, relaxed only where they block.

    ``start`` and ``goal`` must be traversable and connected in ``traversable`` (as
    :func:`bimnav.floorplan.mission_cells` checks).
    """
    ms: list[Margin] = []
    for obj_id, (danger, asked) in sorted(margins.items(), key=lambda kv: (-kv[1][0], -kv[1][1], kv[0])):
        if not (grid.labels == obj_id).any():
            continue
        window, d = _distances(grid, obj_id, robot_radius + asked)
        ms.append(Margin(obj_id, danger, asked, asked, window, d))
    ck = _Checker(traversable, ms, robot_radius, start, goal, allow_corner_cutting)
    values = {m.obj_id: m.asked_m for m in ms}
    warnings: list[str] = []
    if ms and not ck.feasible(values):
        lo, hi = 0.0, 1.0  # one scale for all first, then each margin back up as far as it goes
        while hi - lo > 1e-3 and (hi - lo) * max(m.asked_m for m in ms) > tolerance_m:
            mid = (lo + hi) / 2
            if ck.feasible({i: v * mid for i, v in values.items()}):
                lo = mid
            else:
                hi = mid
        current = {i: v * lo for i, v in values.items()}
        for m in ms:
            trial = {**current, m.obj_id: m.asked_m}
            if ck.feasible(trial):
                current = trial
                continue
            a, b = current[m.obj_id], m.asked_m
            while b - a > tolerance_m:
                mid = (a + b) / 2
                if ck.feasible({**current, m.obj_id: mid}):
                    a = mid
                else:
                    b = mid
            current[m.obj_id] = a
        values = current
    for m in ms:
        m.kept_m = values[m.obj_id]
        m.start_inside = _inside(m, start, robot_radius, m.kept_m)
        m.goal_inside = _inside(m, goal, robot_radius, m.kept_m)
    k, a_s, a_g, k_s, k_g = ck.regions(values) if ms else (traversable, None, None, None, None)
    exit_path = np.array([start], np.int64)
    entry_path = np.array([goal], np.int64)
    s, g = start, goal
    if ms and not k[start]:
        assert k_s is not None and a_s is not None and a_g is not None  # set whenever there are margins
        s = _nearest(k_s, start, k & a_s & a_g, allow_corner_cutting)
        exit_path = search.astar(k_s, start, s, allow_corner_cutting=allow_corner_cutting).path
    if ms and not k[goal]:
        assert k_g is not None and a_g is not None  # set whenever there are margins
        lab, _ = ndimage.label(k, structure=ck.structure)
        g = _nearest(k_g, goal, (lab == lab[s]) & a_g, allow_corner_cutting)
        entry_path = search.astar(k_g, g, goal, allow_corner_cutting=allow_corner_cutting).path
    for m in ms:
        name = _name(grid, m.obj_id)
        if m.relaxed:
            warnings.append(f"kept {m.kept_m:.2f} m from {name} (asked {m.asked_m:.2f} m): no route keeps more")
        if m.start_inside:
            warnings.append(f"the start is inside the {m.kept_m:.2f} m keep-out zone of {name}: "
                            "the path leaves it the shortest way")
        if m.goal_inside:
            warnings.append(f"the goal is inside the {m.kept_m:.2f} m keep-out zone of {name}: "
                            "the path enters it the shortest way")
    return KeepOut(ms, robot_radius, k, s, g, exit_path, entry_path, warnings, ck.count)


def _nearest(walkable: np.ndarray, source: tuple[int, int], targets: np.ndarray, corner_cutting: bool) -> tuple[int, int]:
    d = search.geodesic_distance(walkable, source, allow_corner_cutting=corner_cutting)
    d = np.where(targets, d, np.inf)
    i = int(np.argmin(d))
    return (i // d.shape[1], i % d.shape[1])


def _name(grid: Grid, obj_id: int) -> str:
    o = grid.objects[obj_id]
    return repr(o.name or o.family)


def keep_out_rows(grid: Grid, waypoints: np.ndarray, keep_out: KeepOut | None) -> list[dict[str, Any]]:
    """``report.json``'s ``keep_out``: per object, the margin asked and the one the path keeps,
    measured exactly (shapely distance from the path's polyline to the footprint, minus the radius)."""
    if keep_out is None or not keep_out.margins:
        return []
    line = shapely.LineString(waypoints) if len(waypoints) > 1 else shapely.Point(waypoints[0])
    rows = []
    for m in keep_out.margins:
        o = grid.objects[m.obj_id]
        kept = float(shapely.distance(line, object_footprint(grid, m.obj_id))) - keep_out.robot_radius
        rows.append({"object": {"global_id": o.global_id, "name": o.name, "family": o.family},
                     "danger": round(m.danger, 4), "asked_m": round(m.asked_m, 4), "kept_m": round(kept, 4),
                     "constraint_m": round(m.kept_m, 4), "relaxed": m.relaxed,
                     "start_inside": m.start_inside, "goal_inside": m.goal_inside})
    return rows
