"""``LiveMap``: a prepared floor that takes scene changes and replans, touching only what changed.

A robot's site changes while it works: a pallet is dropped in a corridor, a door is closed, a
grinder is switched on. :class:`LiveMap` keeps one floor of a model prepared (floor plan,
clearance, configuration space, danger table, repulsive fields) and applies changes to it:

* an object that is added, moved or removed is re-rasterised only in the cells of its old and
  new footprint; the clearance map and configuration space are recomputed in a window that
  grows only as far as the change reaches; each repulsive term is recomputed in the window of
  the changed cells plus the field's reach (:func:`bimnav.fields.repulsive_reach`), and the
  smoothed field in that window plus the Gaussian's radius;
* a danger or context change recomputes the terms of the objects whose coefficient changed;
* the walking-distance tables of the planners (one per goal) are kept per scene version and
  recomputed, once, for the goals asked for after a change.

Every :meth:`LiveMap.apply` is atomic: it builds the next state from copies of the arrays it
changes and publishes it with the next ``version`` in one assignment, so a :meth:`LiveMap.plan`
running meanwhile sees the scene before or after, never half of it. Changes are serialised.

Examples
--------
>>> from bimnav.examples import example_path
>>> live = LiveMap(example_path("corridor.json"), MissionConfig(planners=("cost",)))
>>> before = live.plan((0.8, 1.25), (8.75, 8.3), planner="cost")
>>> live.apply([{"op": "add", "id": "pallet", "family": "Pallet", "danger": 0.4,
...              "box": {"x": 8.6, "y": 4.5, "width": 1.0, "depth": 0.8}}])
1
>>> after = live.plan((0.8, 1.25), (8.75, 8.3), planner="cost")
>>> bool(after.metrics["path_length_m"] != before.metrics["path_length_m"]), live.version
(True, 1)
"""

from __future__ import annotations

import dataclasses
import math
import threading
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, overload

import numpy as np
import shapely
from pydantic import Field, TypeAdapter, ValidationError, model_validator
from scipy import ndimage
from shapely import affinity

from .._settings import Settings, validation_message
from ..errors import ConflictError, InputError, NotFoundError, ResourceLimitError
from ..fields import (
    EMITTING_ROLES,
    FieldParams,
    PotentialFields,
    emitter_labels,
    goal_distance,
    repulsive_field,
    repulsive_reach,
    walking_distance,
)
from ..floorplan import (
    Band,
    band_cut,
    door_passage,
    floor_layers,
    layers_grid,
    layers_metadata,
)
from ..geometry.rasterize import MAX_CELLS, _window, grid_frame
from ..grid import Grid
from ..scene import Mesh, Scene, SceneObject
from ..search.geodesic import MAX_DENSITY
from ..semantics import Danger
from .config import MissionConfig
from .plan import Plan, plan
from .registry import PlannerSpec, planner_spec
from .run import _check_raster_options, assess_families, floor_families, load_model

BOUNDARY = -2  # the floor-boundary emitter inside a live map (its label in a Grid is len(objects))
MARGIN_M = 0.25  # floorplan()'s default margin round the floor area
FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Ident = Annotated[str, Field(min_length=1, max_length=200)]


# --- the changes ---------------------------------------------------------------------------------


class Box(Settings):
    """A rectangle centred on ``(x, y)``, ``width`` along x and ``depth`` along y before rotating by ``yaw_deg``."""

    x: FiniteFloat
    y: FiniteFloat
    width: float = Field(gt=0, le=1000, allow_inf_nan=False)
    depth: float = Field(gt=0, le=1000, allow_inf_nan=False)
    yaw_deg: FiniteFloat = 0.0


class AddChange(Settings):
    """Put a new obstacle on the floor: ``box`` or ``polygon`` (world metres), its family and danger.

    ``danger`` rates a family the floor does not have yet; a family already rated keeps its
    rating (change it with a ``danger`` change). Without ``danger`` a new family is rated by
    the config's assessor.
    """

    op: Literal["add"]
    id: Ident
    family: Annotated[str, Field(min_length=1, max_length=200)]
    danger: float | None = Field(None, ge=0, le=1, allow_inf_nan=False)
    box: Box | None = None
    polygon: list[tuple[FiniteFloat, FiniteFloat]] | None = Field(None, min_length=3, max_length=10_000)

    @model_validator(mode="after")
    def _one_shape(self) -> AddChange:
        if (self.box is None) == (self.polygon is None):
            raise ValueError("give exactly one of box or polygon")
        return self

    def geometry(self):
        if self.box is not None:
            b = self.box
            rect = shapely.box(b.x - b.width / 2, b.y - b.depth / 2, b.x + b.width / 2, b.y + b.depth / 2)
            return affinity.rotate(rect, b.yaw_deg, origin=(b.x, b.y)) if b.yaw_deg else rect
        poly = shapely.Polygon(self.polygon)
        if not poly.is_valid or poly.area <= 0:
            raise InputError(f"the polygon of {self.id!r} is not a simple polygon with an area",
                             "list its corners in order, without crossing edges")
        return poly


class MoveChange(Settings):
    """Move an object (by GlobalId, added id or unique name) by ``dx``, ``dy`` metres."""

    op: Literal["move"]
    id: Ident
    dx: float = Field(ge=-1e4, le=1e4, allow_inf_nan=False)
    dy: float = Field(ge=-1e4, le=1e4, allow_inf_nan=False)


class RemoveChange(Settings):
    """Take an object off the floor."""

    op: Literal["remove"]
    id: Ident


class DoorChange(Settings):
    """Open or close a door."""

    op: Literal["door"]
    id: Ident
    state: Literal["open", "closed"]


class DangerChange(Settings):
    """Set the danger coefficient of a family on this floor."""

    op: Literal["danger"]
    family: Annotated[str, Field(min_length=1, max_length=200)]
    danger: float = Field(ge=0, le=1, allow_inf_nan=False)


class ContextChange(Settings):
    """New site notes: the floor's families are assessed again with them (``danger`` changes stay)."""

    op: Literal["context"]
    text: Annotated[str, Field(max_length=4000)]


Change = Annotated[AddChange | MoveChange | RemoveChange | DoorChange | DangerChange | ContextChange,
                   Field(discriminator="op")]
_CHANGES = TypeAdapter(list[Change])


def parse_changes(changes: Sequence[Mapping[str, Any] | Settings]) -> list[Any]:
    """Validate change dicts (or change models); a mistake is one :class:`InputError` line."""
    data = [c.model_dump() if isinstance(c, Settings) else c for c in changes]
    try:
        return _CHANGES.validate_python(data)
    except ValidationError as exc:
        raise validation_message(exc, "change") from None


# --- windows of cells ----------------------------------------------------------------------------

Win = tuple[int, int, int, int]  # r0, r1, c0, c1


def _grow(w: Win, pad: int, shape: tuple[int, int]) -> Win:
    return max(0, w[0] - pad), min(shape[0], w[1] + pad), max(0, w[2] - pad), min(shape[1], w[3] + pad)


@overload
def _union(a: Win | None, b: Win) -> Win: ...


@overload
def _union(a: Win | None, b: Win | None) -> Win | None: ...


def _union(a: Win | None, b: Win | None) -> Win | None:
    if a is None:
        return b
    if b is None:
        return a
    return min(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), max(a[3], b[3])


def _sl(w: Win) -> tuple[slice, slice]:
    return slice(w[0], w[1]), slice(w[2], w[3])


def _inner(inner: Win, outer: Win) -> tuple[slice, slice]:
    """``inner`` as slices of an array cut to ``outer``."""
    return slice(inner[0] - outer[0], inner[1] - outer[0]), slice(inner[2] - outer[2], inner[3] - outer[2])


def _bbox(mask: np.ndarray, offset: Win | None = None) -> Win | None:
    """Bounding window of the True cells of ``mask`` (shifted by ``offset``'s corner)."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return None
    r, c = (offset[0], offset[2]) if offset else (0, 0)
    return r + int(rows[0]), r + int(rows[-1]) + 1, c + int(cols[0]), c + int(cols[-1]) + 1


def _geom_window(geom, origin, shape, res) -> Win | None:
    """The cells a geometry may occupy (rasterize's own window, with all_touched's half-cell pad)."""
    if geom is None or shapely.is_empty(geom):
        return None
    w = _window(geom, origin, shape, res, 0.5 * res)
    return None if w is None else (w[0].start, w[0].stop, w[1].start, w[1].stop)


def _raster_in(geom, origin, shape, res, win: Win, all_touched: bool) -> np.ndarray:
    """``rasterize(geom, ...)[win]``, computing only the window (same cell centres, bit for bit)."""
    out = np.zeros((win[1] - win[0], win[3] - win[2]), dtype=bool)
    if geom is None or shapely.is_empty(geom):
        return out
    pad = 0.5 * res if all_touched else 0.0
    gw = _window(geom, origin, shape, res, pad)
    if gw is None:
        return out
    a0, a1 = max(gw[0].start, win[0]), min(gw[0].stop, win[1])
    b0, b1 = max(gw[1].start, win[2]), min(gw[1].stop, win[3])
    if a0 >= a1 or b0 >= b1:
        return out
    xs = origin[0] + (np.arange(b0, b1) + 0.5) * res
    ys = origin[1] + (shape[0] - np.arange(a0, a1) - 0.5) * res
    xx, yy = np.meshgrid(xs, ys)
    if all_touched:
        hit = shapely.dwithin(geom, shapely.points(xx.ravel(), yy.ravel()), 0.5 * res + 1e-9).reshape(xx.shape)
    else:
        shapely.prepare(geom)
        hit = shapely.contains_xy(geom, xx, yy)
    out[a0 - win[0]:a1 - win[0], b0 - win[2]:b1 - win[2]] = hit
    return out


def _clearance_in(walkable: np.ndarray, outer: Win, res: float) -> np.ndarray:
    """:func:`bimnav.floorplan.clearance_map` on ``outer`` (the grid's edge counts as a wall, a window's edge not)."""
    rows, cols = walkable.shape
    pads = ((int(outer[0] == 0), int(outer[1] == rows)), (int(outer[2] == 0), int(outer[3] == cols)))
    padded = np.pad(walkable[_sl(outer)], pads, constant_values=False)
    dist = ndimage.distance_transform_edt(padded)
    dist = dist[pads[0][0]:dist.shape[0] - pads[0][1], pads[1][0]:dist.shape[1] - pads[1][1]]
    return (dist * res).astype(np.float32)


def _update_clearance(clearance: np.ndarray, walkable: np.ndarray, box: Win, res: float) -> Win:
    """Recompute ``clearance`` (in place, from ``walkable``) wherever cells in ``box`` changed it.

    The window grows until its rim is unchanged (a change reaches no farther: the cells it
    changes are star-shaped round it) and its values are exact (no nearest wall beyond the
    window it was computed in). Returns the window written.
    """
    shape = walkable.shape
    full = (0, shape[0], 0, shape[1])
    m = 4
    while True:
        win = _grow(box, m, shape)
        g = m
        while True:
            outer = _grow(win, g, shape)
            new = _clearance_in(walkable, outer, res)[_inner(win, outer)]
            top = float(new.max()) if new.size else 0.0
            if outer == full or top <= g * res:
                break
            g = max(2 * g, math.ceil(top / res) + 1)
        old = clearance[_sl(win)]
        rim = np.zeros(new.shape, dtype=bool)
        if win[0] > 0:
            rim[:2] = True
        if win[1] < shape[0]:
            rim[-2:] = True
        if win[2] > 0:
            rim[:, :2] = True
        if win[3] < shape[1]:
            rim[:, -2:] = True
        if win == full or not (rim & (new != old)).any():
            clearance[_sl(win)] = new
            return win
        m *= 2


# --- the state -----------------------------------------------------------------------------------

FieldKey = tuple[bool, float, float, float, float, float]  # danger-weighted, k_rep, decay, eps, default, boundary


def field_key(spec: PlannerSpec, fp: FieldParams) -> FieldKey:
    """What a repulsive field depends on besides the scene."""
    return (spec.danger_weighted, fp.k_rep, fp.decay_m, fp.epsilon, fp.default_danger, fp.boundary_danger)


@dataclasses.dataclass
class _Fields:
    rep: np.ndarray
    smoothed: dict[float, np.ndarray]  # sigma_m -> smoothed (sigma > 0)


@dataclasses.dataclass
class _State:
    version: int
    objects: list[SceneObject]
    grid: Grid
    floor: np.ndarray
    clearance: np.ndarray
    traversable: np.ndarray
    open_doors: dict[int, Any]
    blocking: dict[int, Any]
    windows: dict[int, Win]
    door_states: dict[str, str]
    assessed: dict[str, float]
    rows: dict[str, dict[str, Any]]
    overrides: dict[str, float]
    context: str | None
    ids: dict[str, int]
    warnings: list[str]
    fields: OrderedDict = dataclasses.field(default_factory=OrderedDict)  # FieldKey -> _Fields
    walks: OrderedDict = dataclasses.field(default_factory=OrderedDict)
    lock: threading.Lock = dataclasses.field(default_factory=threading.Lock)

    @property
    def dangers(self) -> dict[str, float]:
        return {**self.assessed, **self.overrides}

    def coefficient(self, e: int, key: FieldKey) -> float:
        """The danger coefficient of emitter ``e`` in a field of ``key`` (0: emits nothing)."""
        weighted, _, _, _, default, boundary = key
        if e == BOUNDARY:
            return boundary if weighted else default
        if e < 0 or e >= len(self.objects):
            return 0.0
        obj = self.objects[e]
        if e in self.open_doors or obj.role not in EMITTING_ROLES:
            return 0.0
        if not weighted:
            c = default
        else:
            dangers = self.dangers
            c = dangers.get(obj.family, obj.danger if obj.danger is not None else default)
        return float(min(1.0, max(0.0, c)))

    def coefficients(self, key: FieldKey) -> dict[int, float]:
        """``{object id: c}`` as :func:`bimnav.fields.object_coefficients` gives it (boundary at ``len(objects)``)."""
        out = {i: self.coefficient(i, key) for i in sorted(self.blocking)
               if self.objects[i].role in EMITTING_ROLES}
        out[len(self.objects)] = self.coefficient(BOUNDARY, key)
        return out


def _emitters(labels: np.ndarray, walkable: np.ndarray, open_doors: Mapping[int, Any]) -> np.ndarray:
    """:func:`bimnav.fields.emitter_labels` of a window, the floor boundary as ``BOUNDARY``."""
    em = labels.copy()
    if open_doors:
        em[np.isin(labels, list(open_doors))] = -1
    em[(em < 0) & ~walkable] = BOUNDARY  # after the doors, as emitter_labels does
    return em


def _state_emitters(state: _State, win: Win) -> np.ndarray:
    g = state.grid
    return _emitters(g.labels[_sl(win)], g.walkable[_sl(win)], state.open_doors)


class LiveMap:
    """One floor of a model, kept prepared, that takes scene changes and plans on the latest scene.

    Parameters
    ----------
    model
        A model file or a loaded :class:`bimnav.scene.Scene`.
    config
        The mission settings (robot, floor, danger policy, default fields and search).
    max_cells
        Refuse floors of more cells than this (:class:`bimnav.errors.ResourceLimitError`).
    max_field_sets, max_walks
        How many repulsive-field variants (per planner kind and field settings) and walking
        distance tables (per goal) a state keeps; the oldest is dropped first.

    Attributes
    ----------
    version
        The scene version: 0 when loaded, +1 per :meth:`apply`.
    """

    def __init__(self, model: str | Path | Scene, config: MissionConfig | None = None, *,
                 max_field_sets: int = 4, max_walks: int = 4, max_cells: int = MAX_CELLS) -> None:
        self.config = config or MissionConfig()
        self.max_cells = max_cells
        self.max_field_sets, self.max_walks = max_field_sets, max_walks
        scene = model if isinstance(model, Scene) else load_model(model, self.config)
        self.model = str(model) if not isinstance(model, Scene) else (scene.source or "scene")
        self.base_scene = scene
        self._write = threading.Lock()
        _check_raster_options(scene, self.config)
        self._layers: Any = None
        self._state = self._build(list(scene.objects), dict(self.config.floor.door_states or {}), None, {}, {}, 0)

    # -- building ---------------------------------------------------------------------------------

    @property
    def band(self) -> Band:
        r = self.config.robot
        return Band(height=r.height_m, clearance=r.floor_clearance_m, step_height=r.step_height_m)

    def _scene(self, objects: list[SceneObject]) -> Scene:
        return dataclasses.replace(self.base_scene, objects=objects)

    def _build(self, objects: list[SceneObject], door_states: dict[str, str], context: str | None,
               overrides: dict[str, float], ids: dict[str, int], version: int,
               assessed: tuple[dict, dict, list] | None = None) -> _State:
        """A state from scratch (load time, or a door change that moves the grid frame)."""
        scene = self._scene(objects)
        cfg = self.config
        if scene.raster is not None:
            if scene.raster.walkable.size > self.max_cells:
                raise ResourceLimitError(f"this map has {scene.raster.walkable.size} cells, more than the limit "
                                         f"of {self.max_cells}")
            grid, floor = scene.raster, scene.raster.walkable | (scene.raster.labels >= 0)
            blocking, open_doors, windows = {}, {}, {}
        else:
            layers = floor_layers(scene, storey=cfg.floor.storey, resolution=cfg.floor.resolution_m, band=self.band,
                                  door_states=door_states or None, margin=MARGIN_M, max_cells=self.max_cells,
                                  cache=cfg.floor.cache)
            self._layers = layers
            grid, floor = layers_grid(layers, scene)
            blocking = {o.id: g for o, g in layers.blocking}
            open_doors = {o.id: g for o, g in layers.open_doors}
            windows = {i: w for i, g in {**blocking, **open_doors}.items()
                       if (w := _geom_window(g, grid.origin, grid.shape, grid.resolution)) is not None}
        from ..floorplan import clearance_map, configuration_space

        clearance = clearance_map(grid.walkable, grid.resolution)
        traversable = configuration_space(clearance, cfg.robot.radius_m, grid.walkable)
        if assessed is None:
            families = floor_families(scene, grid)
            dangers, warned = assess_families(families, cfg.with_(danger={"context": context}) if context else cfg)
            assessed = ({d.family: d.danger for d in dangers}, {d.family: d.as_dict() for d in dangers}, warned)
        return _State(version=version, objects=objects, grid=grid, floor=floor,
                      clearance=clearance, traversable=traversable, open_doors=open_doors, blocking=blocking,
                      windows=windows, door_states=door_states, assessed=dict(assessed[0]), rows=dict(assessed[1]),
                      overrides=dict(overrides), context=context, ids=dict(ids), warnings=list(assessed[2]))

    # -- reading ----------------------------------------------------------------------------------

    @property
    def version(self) -> int:
        return self._state.version

    @property
    def grid(self) -> Grid:
        """The floor plan of the latest scene."""
        return self._state.grid

    @property
    def clearance(self) -> np.ndarray:
        return self._state.clearance

    @property
    def traversable(self) -> np.ndarray:
        return self._state.traversable

    @property
    def scene(self) -> Scene:
        """The latest scene (moved objects moved, removed ones with role ``ignore``, added ones appended)."""
        return self._scene(list(self._state.objects))

    @property
    def door_states(self) -> dict[str, str]:
        """The door states a from-scratch :func:`bimnav.floorplan` of :attr:`scene` needs."""
        return dict(self._state.door_states)

    @property
    def danger_of(self) -> dict[str, float]:
        """``{family: coefficient}`` of the latest scene (assessment, then ``danger`` changes)."""
        return self._state.dangers

    @property
    def danger_rows(self) -> list[dict[str, Any]]:
        """The danger table, JSON-ready (``report.json``'s ``families``)."""
        s = self._state
        return [s.rows[f] for f in s.rows]

    @property
    def warnings(self) -> list[str]:
        return list(self._state.warnings)

    def repulsive(self, planner: str = "mha", params: FieldParams | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The repulsive field of the latest scene for a planner, before and after smoothing."""
        spec = planner_spec(planner)
        fp = params or self.config.fields
        if not spec.smoothing:
            fp = fp.model_copy(update={"smoothing_sigma_m": 0.0})
        return self._repulsive(self._state, field_key(spec, fp), fp.smoothing_sigma_m)

    def _repulsive(self, state: _State, key: FieldKey, sigma: float) -> tuple[np.ndarray, np.ndarray]:
        from ..fields import smooth

        with state.lock:
            f = state.fields.get(key)
            if f is None:
                g = state.grid
                rep = repulsive_field(emitter_labels(g), state.coefficients(key),
                                      g.resolution, k_rep=key[1], decay=key[2], epsilon=key[3])
                f = state.fields[key] = _Fields(rep, {})
                while len(state.fields) > self.max_field_sets:
                    state.fields.popitem(last=False)
            state.fields.move_to_end(key)
            if sigma <= 0:
                return f.rep, f.rep
            if sigma not in f.smoothed:
                f.smoothed[sigma] = smooth(f.rep, sigma, state.grid.resolution)
            return f.rep, f.smoothed[sigma]

    def _fields(self, state: _State, spec: PlannerSpec, fp: FieldParams, goal: tuple[int, int],
                corner_cutting: bool) -> PotentialFields:
        rep, rep_s = self._repulsive(state, field_key(spec, fp), fp.smoothing_sigma_m)
        res = state.grid.resolution
        if fp.attraction != "geodesic":
            d = goal_distance(rep.shape, goal, res)
            return PotentialFields(repulsive=rep, repulsive_smoothed=rep_s, goal_distance=d, walk_length=d,
                                   reached=None, params=fp)
        wkey = (goal, field_key(spec, fp), fp.smoothing_sigma_m, fp.detour_weight, corner_cutting)
        with state.lock:
            walk = state.walks.get(wkey)
            if walk is not None:
                state.walks.move_to_end(wkey)
        if walk is None:
            cost = None
            if fp.detour_weight > 0:
                cost = np.minimum(1.0 + fp.detour_weight * rep_s.astype(np.float64), MAX_DENSITY)
            walk = walking_distance(state.traversable, goal, res, cost=cost, allow_corner_cutting=corner_cutting)
            with state.lock:
                state.walks[wkey] = walk
                while len(state.walks) > self.max_walks:
                    state.walks.popitem(last=False)
        return PotentialFields(repulsive=rep, repulsive_smoothed=rep_s, goal_distance=walk.distance,
                               walk_length=walk.length, reached=walk.reached, params=fp)

    def plan(self, start: tuple[float, float], goal: tuple[float, float], planner: str = "mha",
             config: MissionConfig | None = None) -> Plan:
        """Plan on the latest scene with one planner; the plan's ``metrics["scene_version"]`` says which.

        ``config`` may change the field and search settings, not the robot or the floor (the map
        was prepared for those): an :class:`InputError` then.
        """
        return self.plan_all(start, goal, (planner,), config)[0]

    def plan_all(self, start: tuple[float, float], goal: tuple[float, float], planners: Sequence[str],
                 config: MissionConfig | None = None) -> list[Plan]:
        """Several planners on one mission, all on the same scene version."""
        cfg = config or self.config
        if cfg.robot != self.config.robot or cfg.floor != self.config.floor:
            raise InputError("this live map was prepared for another robot or floor setting",
                             "open a LiveMap with the new config")
        state = self._state  # one version for the whole mission
        out = []
        for key in planners:
            spec = planner_spec(key)
            fp = cfg.fields if spec.smoothing else cfg.fields.model_copy(update={"smoothing_sigma_m": 0.0})
            p = plan(state.grid, start, goal, planner=spec, robot_radius=cfg.robot.radius_m, field_params=cfg.fields,
                     search_params=cfg.search, traversable=state.traversable, clearance=state.clearance,
                     dangers=state.dangers, safety=cfg.safety, nav2=cfg.nav2,
                     coefficients=state.coefficients(field_key(spec, fp)),
                     fields_source=lambda s, f, g: self._fields(state, s, f, g, cfg.search.allow_corner_cutting))
            p.metrics["scene_version"] = state.version
            out.append(p)
        return out

    # -- changing ---------------------------------------------------------------------------------

    def apply(self, changes: Sequence[Mapping[str, Any] | Settings], *, base_version: int | None = None) -> int:
        """Apply changes atomically (all or none) and return the new scene version.

        ``base_version``: refuse (:class:`ConflictError`) unless the scene is still at that version.
        """
        parsed = parse_changes(changes)
        with self._write:
            cur = self._state
            if base_version is not None and base_version != cur.version:
                raise ConflictError(f"the scene is at version {cur.version}, not {base_version}",
                                    "fetch the latest version and apply the changes again")
            nxt = _Work(self, cur).run(parsed)
            self._state = nxt
            return nxt.version

    def resolve(self, ident: str) -> int:
        """The object id of a GlobalId, an added object's id or a unique name."""
        return _resolve(self._state, ident)


def _resolve(state: _State, ident: str) -> int:
    if ident in state.ids:
        return state.ids[ident]
    live = [o for o in state.objects if o.role != "ignore"]
    hits = [o.id for o in live if o.global_id == ident]
    if not hits:
        hits = [o.id for o in live if o.name == ident]
    if len(hits) > 1:
        raise InputError(f"{len(hits)} objects are called {ident!r}", "address the object by its GlobalId")
    if not hits:
        raise NotFoundError(f"no object {ident!r} in this model", "use a GlobalId, an added id or a unique name")
    return hits[0]


class _Work:
    """One :meth:`LiveMap.apply`: geometry and danger edits, then the cells, fields and clearance they touch."""

    def __init__(self, live: LiveMap, cur: _State) -> None:
        self.live, self.cur = live, cur
        self.objects = list(cur.objects)
        self.open_doors, self.blocking, self.windows = dict(cur.open_doors), dict(cur.blocking), dict(cur.windows)
        self.door_states, self.overrides, self.ids = dict(cur.door_states), dict(cur.overrides), dict(cur.ids)
        self.assessed, self.rows, self.context = dict(cur.assessed), dict(cur.rows), cur.context
        self.warnings = list(cur.warnings)
        self.cells: Win | None = None  # where labels / walkable may change
        self.floor_cells: Win | None = None  # where the floor area may change (doors)
        self.recoloured: set[str] = set()  # families whose coefficient may change
        self.rebuild = False
        g = cur.grid
        self.origin, self.shape, self.res = g.origin, g.shape, g.resolution

    # geometry edits
    def _touch(self, win: Win | None, floor: bool = False) -> None:
        if win is not None:
            win = _grow(win, 1, self.shape)
            self.cells = _union(self.cells, win)
            if floor:
                self.floor_cells = _union(self.floor_cells, win)

    def _window(self, geom) -> Win | None:
        return _geom_window(geom, self.origin, self.shape, self.res)

    def _vector(self, what: str) -> None:
        if self.live._layers is None:
            raise InputError(f"this model is a grid map: {what} changes do not apply to it",
                             "only danger and context changes apply to ROS maps")

    def add(self, ch: AddChange) -> None:
        self._vector("add")
        known = {o.global_id for o in self.objects if o.global_id}
        if ch.id in self.ids or ch.id in known:
            raise ConflictError(f"an object {ch.id!r} exists already", "choose another id, or move or remove it")
        geom = ch.geometry()
        obj = SceneObject(id=len(self.objects), family=ch.family, role="obstacle", name=ch.id,
                          storey=self.cur.grid.storey, footprint=geom, danger=ch.danger, tags=("live",),
                          description="added by a scene change")
        self.objects.append(obj)
        self.ids[ch.id] = obj.id
        self.blocking[obj.id] = geom
        if (w := self._window(geom)) is not None:
            self.windows[obj.id] = w
        self._touch(self.windows.get(obj.id))
        if ch.family not in self.assessed and ch.family not in self.overrides:
            if ch.danger is not None:
                self.overrides[ch.family] = ch.danger
                self.rows[ch.family] = Danger(family=ch.family, danger=ch.danger, reason="given by a scene change",
                                              source="change", count=1).as_dict()
            else:
                fam = self.live._scene(self.objects).families([obj])
                dangers, warned = assess_families(fam, self.live.config)
                self.warnings += warned
                for d in dangers:
                    self.assessed[d.family] = d.danger
                    self.rows[d.family] = d.as_dict()

    def move(self, ch: MoveChange) -> None:
        self._vector("move")
        i = _resolve_work(self, ch.id)
        obj = self.objects[i]
        if obj.role == "door":
            raise InputError(f"{ch.id!r} is a door: doors are opened or closed, not moved")
        if ch.dx == 0 and ch.dy == 0:
            return
        mesh = None if obj.mesh is None else Mesh(obj.mesh.vertices + np.array([ch.dx, ch.dy, 0.0]), obj.mesh.faces)
        fp = None if obj.footprint is None else affinity.translate(obj.footprint, ch.dx, ch.dy)
        self.objects[i] = dataclasses.replace(obj, footprint=fp, mesh=mesh)
        if i in self.blocking:
            self._touch(self.windows.get(i))
            self.blocking[i] = affinity.translate(self.blocking[i], ch.dx, ch.dy)
            self.windows.pop(i, None)
            if (w := self._window(self.blocking[i])) is not None:
                self.windows[i] = w
            self._touch(self.windows.get(i))

    def remove(self, ch: RemoveChange) -> None:
        self._vector("remove")
        i = _resolve_work(self, ch.id)
        obj = self.objects[i]
        if obj.role == "door":
            raise InputError(f"{ch.id!r} is a door: open or close it instead of removing it")
        self.objects[i] = dataclasses.replace(obj, role="ignore")
        self.ids = {k: v for k, v in self.ids.items() if v != i}
        if i in self.blocking:
            self._touch(self.windows.pop(i, None))
            del self.blocking[i]

    def door(self, ch: DoorChange) -> None:
        self._vector("door")
        i = _resolve_work(self, ch.id)
        obj = self.objects[i]
        layers = self.live._layers
        if obj.role != "door" or i not in layers.door_ids:
            raise InputError(f"{ch.id!r} is not a door on this floor")
        key = obj.global_id or obj.name
        if not key:
            raise InputError(f"the door {ch.id!r} has no GlobalId or name to set its state by")
        others = [o for o in self.objects if o.role == "door" and o.id != i and key in (o.global_id, o.name, o.family)]
        if others:
            raise InputError(f"{key!r} names more than one door", "address the door by its GlobalId")
        is_open = i in self.open_doors
        if (ch.state == "open") == is_open:
            return
        self.door_states[key] = ch.state
        self._touch(self.windows.pop(i, None), floor=True)
        self.open_doors.pop(i, None)
        self.blocking.pop(i, None)
        if ch.state == "open":
            geom = door_passage(obj, layers.z_lo, layers.z_hi, self.res)
            if geom is not None and not shapely.is_empty(geom):
                self.open_doors[i] = geom
        else:
            geom = band_cut(obj, layers.z_lo, layers.z_hi, self.live.config.floor.cache)
            if geom is not None:
                self.blocking[i] = geom
        if geom is not None and (w := self._window(geom)) is not None:
            self.windows[i] = w
            self._touch(w, floor=True)
        area = self._area()
        if grid_frame(area.bounds, self.res, MARGIN_M) != (self.origin, self.shape):
            self.rebuild = True  # the floor's outline moved: a new grid frame

    def _area(self):
        layers = self.live._layers
        return shapely.union_all(layers.area_geoms + [self.open_doors[i] for i in sorted(self.open_doors)])

    def danger(self, ch: DangerChange) -> None:
        present = {self.objects[i].family for i in (*self.blocking, *self.open_doors)} | set(self.rows)
        if ch.family not in present:
            raise NotFoundError(f"no family {ch.family!r} on this floor", "GET the model's storeys for its families")
        self.overrides[ch.family] = ch.danger
        row = dict(self.rows.get(ch.family) or {"family": ch.family})
        row.update(danger=ch.danger, rating=ch.danger, reason="set by a scene change", source="change")
        self.rows[ch.family] = row
        self.recoloured.add(ch.family)

    def context_(self, ch: ContextChange) -> None:
        scene = self.live._scene(self.objects)
        ids = sorted({*self.blocking, *self.open_doors})
        families = scene.families([self.objects[i] for i in ids])
        cfg = self.live.config.with_(danger={"context": ch.text or None})
        dangers, warned = assess_families(families, cfg)
        self.context = ch.text or None
        self.warnings = warned
        for d in dangers:
            if self.assessed.get(d.family) != d.danger:
                self.recoloured.add(d.family)
            self.assessed[d.family] = d.danger
            if d.family not in self.overrides:
                self.rows[d.family] = d.as_dict()

    # the cells, fields and clearance
    def run(self, changes: list[Any]) -> _State:
        for ch in changes:
            getattr(self, "context_" if ch.op == "context" else ch.op)(ch)
        cur, live = self.cur, self.live
        if self.rebuild:
            return live._build(self.objects, self.door_states, self.context, self.overrides, self.ids,
                               cur.version + 1, (self.assessed, self.rows, self.warnings))
        grid = cur.grid
        walkable, labels, floor = grid.walkable, grid.labels, cur.floor
        clearance, traversable = cur.clearance, cur.traversable
        regions: dict[int, Win | None] = {}
        if self.cells is not None:
            walkable, labels = walkable.copy(), labels.copy()
            w = self.cells
            if self.floor_cells is not None:
                floor = floor.copy()
                floor[_sl(self.floor_cells)] = _raster_in(self._area(), self.origin, self.shape, self.res,
                                                          self.floor_cells, all_touched=False)
            lab = np.full((w[1] - w[0], w[3] - w[2]), -1, dtype=np.int32)
            occ = np.zeros(lab.shape, dtype=bool)
            for layer, touched in ((self.open_doors, False), (self.blocking, True)):
                for i in sorted(layer):
                    b = self.windows.get(i)
                    if b is None or b[0] >= w[1] or b[1] <= w[0] or b[2] >= w[3] or b[3] <= w[2]:
                        continue
                    hit = _raster_in(layer[i], self.origin, self.shape, self.res, w, all_touched=touched)
                    lab[hit] = i
                    if touched:
                        occ |= hit
            walk = floor[_sl(w)] & ~occ
            em = _emitters(lab, walk, self.open_doors)
            old_em, old_walk = _state_emitters(cur, w), walkable[_sl(w)]
            diff = old_em != em
            for e in np.union1d(np.unique(old_em[diff]), np.unique(em[diff])).tolist():
                if e != -1:
                    regions[e] = _bbox(diff & ((old_em == e) | (em == e)), w)
            wdiff = _bbox(old_walk != walk, w)
            labels[_sl(w)], walkable[_sl(w)] = lab, walk
            if wdiff is not None:
                clearance, traversable = clearance.copy(), traversable.copy()
                cw = _update_clearance(clearance, walkable, wdiff, self.res)
                r = live.config.robot.radius_m
                traversable[_sl(cw)] = clearance[_sl(cw)] > r if r > 0 else walkable[_sl(cw)]
        for i in (*self.blocking, *cur.blocking):
            if i < len(self.objects) and self.objects[i].family in self.recoloured and i in self.windows:
                regions[i] = _union(regions.get(i), self.windows[i])
        if not walkable.any():
            from ..errors import StoreyError

            raise StoreyError("these changes leave no walkable cell on the floor")
        metadata = dict(grid.metadata)
        if live._layers is not None:
            layers = dataclasses.replace(live._layers, open_doors=[(self.objects[i], g) for i, g in sorted(self.open_doors.items())],
                                         blocking=[(self.objects[i], g) for i, g in sorted(self.blocking.items())],
                                         closed_ids=[i for i in live._layers.door_ids if i not in self.open_doors])
            metadata = layers_metadata(layers, live._scene(self.objects))
        new_grid = Grid(resolution=self.res, origin=self.origin, walkable=walkable, labels=labels, objects=self.objects,
                        storey=grid.storey, metadata=metadata)
        nxt = _State(version=cur.version + 1, objects=self.objects, grid=new_grid, floor=floor,
                     clearance=clearance, traversable=traversable, open_doors=self.open_doors, blocking=self.blocking,
                     windows=self.windows, door_states=self.door_states, assessed=self.assessed, rows=self.rows,
                     overrides=self.overrides, context=self.context, ids=self.ids, warnings=self.warnings)
        with cur.lock:
            kept = list(cur.fields.items())
        for key, f in kept:
            nxt.fields[key] = _update_fields(cur, nxt, key, f, regions, self.res)
        return nxt


def _resolve_work(work: _Work, ident: str) -> int:
    view = dataclasses.replace(work.cur, objects=work.objects, ids=work.ids)
    return _resolve(view, ident)


def _term(em: np.ndarray, e: int, c: float, key: FieldKey, res: float) -> np.ndarray:
    """Emitter ``e``'s repulsive term on a window (as :func:`bimnav.fields.repulsive_field` computes it)."""
    _, k_rep, decay, eps, _, _ = key
    mask = em == e
    if c <= 0 or not mask.any():
        return np.zeros(em.shape, dtype=np.float32)
    reach = repulsive_reach(k_rep, c, decay, eps)
    dist = ndimage.distance_transform_edt(~mask, sampling=res).astype(np.float32)
    term = np.float32(k_rep * c) * np.exp(-dist / np.float32(decay))
    term[dist > reach] = 0.0
    return term


def _update_fields(cur: _State, nxt: _State, key: FieldKey, f: _Fields, regions: Mapping[int, Win | None],
                   res: float) -> _Fields:
    """The fields of ``key`` for ``nxt``: each changed emitter's term replaced in its window only."""
    shape = nxt.grid.shape
    changed: list[Win] = []
    rep = None
    for e, box in regions.items():
        if box is None:
            continue
        c_old, c_new = cur.coefficient(e, key), nxt.coefficient(e, key)
        if c_old <= 0 and c_new <= 0:
            continue
        reach = max(repulsive_reach(key[1], c, key[2], key[3]) for c in (c_old, c_new))
        pad = math.ceil(reach / res)
        inner = _grow(box, pad, shape)
        outer = _grow(inner, pad, shape)
        sl = _inner(inner, outer)
        delta = (_term(_state_emitters(nxt, outer), e, c_new, key, res)[sl]
                 - _term(_state_emitters(cur, outer), e, c_old, key, res)[sl])
        if rep is None:
            rep = f.rep.copy()
        rep[_sl(inner)] += delta
        changed.append(inner)
    if rep is None:
        return _Fields(f.rep, dict(f.smoothed))
    smoothed = {}
    for sigma, old in f.smoothed.items():
        s_cells = sigma / res
        radius = int(3.0 * s_cells + 0.5)
        out = old.copy()
        for inner in changed:
            ws = _grow(inner, radius, shape)
            outer = _grow(ws, radius, shape)
            part = ndimage.gaussian_filter(rep[_sl(outer)], sigma=s_cells, mode="nearest", truncate=3.0)
            out[_sl(ws)] = part[_inner(ws, outer)].astype(np.float32, copy=False)
        smoothed[sigma] = out
    return _Fields(rep, smoothed)
