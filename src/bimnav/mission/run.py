"""``run_mission``: model + config + start/goal -> plans, dangers, families, grid, warnings.

Every command (``plan``, ``compare``, ``demo``, ``evaluate``, ``export``) and the Python API go
through :func:`prepare_floor` (load, floor plan, configuration space, floor families, danger
assessment — the heavy part, done once per model and floor) and :func:`plan_floor` (the
planners of the config on one start/goal).
"""

from __future__ import annotations

import warnings as _warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..fields import object_coefficients
from ..floorplan import Band, clearance_map, configuration_space, floorplan, mission_cells
from ..grid import Grid
from ..io import load
from ..metrics import exposure_field
from ..scene import Family, Scene
from ..semantics import AssessorWarning, Danger, assess
from .config import MissionConfig
from .plan import Plan, plan
from .registry import planner_spec
from .safety import KeepOut, keep_out_constraint, object_margins

Progress = Callable[[str], None]


def _quiet(_: str) -> None:
    pass


@dataclass
class Floor:
    """A model's floor prepared for planning: everything a mission shares with the next.

    Attributes
    ----------
    scene, grid
        The loaded model and its floor plan.
    clearance
        Metres from each cell to the nearest non-walkable cell (:func:`bimnav.floorplan.clearance_map`).
    traversable
        Where the robot's centre may be (:func:`bimnav.floorplan.configuration_space`) for
        ``config.robot.radius_m``.
    families
        The families of the objects on this floor plan (what the robot can meet).
    dangers
        Their assessment, one :class:`bimnav.semantics.Danger` per family.
    warnings
        What the assessor warned about (fallbacks, values below a hazard floor), one line each.
    """

    config: MissionConfig
    scene: Scene
    grid: Grid
    clearance: np.ndarray
    traversable: np.ndarray
    families: list[Family]
    dangers: list[Danger]
    warnings: list[str] = field(default_factory=list)
    model: str = ""
    exposure: np.ndarray | None = None  # sum c_i exp(-d_i / decay) per cell, assessed dangers (exposure_field)

    @property
    def family_margins(self) -> dict[str, float]:
        """``{family: keep_out_m}`` of the families whose danger record sets one (manual danger file)."""
        return {d.family: float(keep_out) for d in self.dangers
                if (keep_out := getattr(d, "keep_out_m", None)) is not None}

    def exposure_field(self) -> np.ndarray:
        """The exposure field of this floor (computed once)."""
        if self.exposure is None:
            coeffs = object_coefficients(self.grid, self.danger_of, self.config.fields.default_danger,
                                         self.config.fields.boundary_danger)
            self.exposure = exposure_field(self.grid, coeffs, self.config.fields.decay_m)
        return self.exposure

    @property
    def danger_of(self) -> dict[str, float]:
        """``{family: coefficient}`` as the fields take it."""
        return {d.family: d.danger for d in self.dangers}

    @property
    def danger_rows(self) -> list[dict[str, Any]]:
        """The danger table, JSON-ready (``report.json``'s ``families``)."""
        return [d.as_dict() for d in self.dangers]


@dataclass
class MissionResult:
    """What :func:`run_mission` returns: the prepared floor and one :class:`Plan` per planner.

    ``plans`` follow ``config.planner_keys`` (the baseline first); ``chosen`` is the last of
    ``config.planners``, the one a single-planner command reports at top level.
    """

    config: MissionConfig
    floor: Floor
    start: tuple[float, float]
    goal: tuple[float, float]
    plans: list[Plan]

    @property
    def chosen(self) -> Plan:
        return self.plan(self.config.planners[-1])

    @property
    def baseline(self) -> Plan | None:
        return self.plan(self.config.baseline) if self.config.baseline else None

    def plan(self, key: str) -> Plan:
        """The plan of planner ``key``."""
        for p in self.plans:
            if p.planner == key:
                return p
        raise KeyError(key)

    @property
    def grid(self) -> Grid:
        return self.floor.grid

    @property
    def dangers(self) -> list[Danger]:
        return self.floor.dangers

    @property
    def families(self) -> list[Family]:
        return self.floor.families

    @property
    def warnings(self) -> list[str]:
        return self.floor.warnings

    def mission_info(self) -> dict[str, Any]:
        """``report.json``'s ``mission``: model, start, goal and robot radius."""
        return {"model": self.floor.model, "start": list(self.start), "goal": list(self.goal),
                "robot_radius_m": self.config.robot.radius_m}


def load_model(model: str | Path, config: MissionConfig, progress: Progress | None = None) -> Scene:
    """Read a model file with the config's cache setting (the reader is picked by file type)."""
    say = progress or _quiet
    say(f"loading {model}")
    return load(model, cache=config.floor.cache, progress=progress is not None)


def floor_families(scene: Scene, grid: Grid) -> list[Family]:
    """Families of the objects that appear on the floor plan (what the robot can meet)."""
    present = np.unique(grid.labels[grid.labels >= 0]).tolist()
    return scene.families([grid.objects[i] for i in present])


def assess_families(families: Sequence[Family], config: MissionConfig) -> tuple[list[Danger], list[str]]:
    """Rate ``families`` with the config's danger policy; returns (dangers, warning lines)."""
    d = config.danger
    manual_file = d.manual_file if d.manual_file is not None else (d.overrides if d.assessor == "manual" else None)
    overrides = d.overrides
    if d.assessor == "manual" and overrides == manual_file:
        overrides = None  # the same file as backend and as overrides would say "override" twice
    options: dict[str, Any] = {"base_url": d.base_url, "model": d.llm_model, "api_key": d.api_key,
                               "model_path": d.model_path, "manual_file": manual_file, "timeout_s": d.llm_timeout_s,
                               "context_length": d.llm_context, "chunk_size": d.llm_chunk_size}
    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always", AssessorWarning)
        dangers = assess(families, d.assessor, context=d.context, refresh=d.refresh,
                         normalize=None if d.normalize == "none" else d.normalize, overrides=overrides,
                         samples=d.samples, risk=d.risk, **options)
    lines = []
    for w in caught:
        if issubclass(w.category, AssessorWarning):
            lines.append(str(w.message))
        else:
            _warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return list(dangers), lines


def _scene_name(scene: Scene) -> str:
    return Path(scene.source).name if scene.source else "the scene"


def _check_raster_options(scene: Scene, config: MissionConfig) -> None:
    given = config.floor.model_fields_set & {"storey", "resolution_m", "doors"}
    if scene.raster is None or not given:
        return
    names = {"storey": "storey", "resolution_m": "resolution", "doors": "doors"}
    raise InputError(f"{_scene_name(scene)} is already a grid: {', '.join(names[g] for g in sorted(given))} "
                     "cannot be set for it", "drop those options for ROS maps (the map's own resolution is used)")


def cut_floor(scene: Scene, config: MissionConfig, progress: Progress | None = None) -> Grid:
    """The floor plan of the config's storey, cut at the robot's height band."""
    say = progress or _quiet
    _check_raster_options(scene, config)
    robot = config.robot
    say("building the floor plan")
    grid = floorplan(scene, storey=config.floor.storey, resolution=config.floor.resolution_m,
                     band=Band(height=robot.height_m, clearance=robot.floor_clearance_m,
                               step_height=robot.step_height_m),
                     door_states=config.floor.door_states, progress=progress, cache=config.floor.cache)
    if grid.storey:
        say(f"storey {grid.storey!r}: {grid.shape[0]} x {grid.shape[1]} cells at {grid.resolution} m")
    return grid


def prepare_floor(model: str | Path | Scene, config: MissionConfig | None = None,
                  progress: Progress | None = None) -> Floor:
    """Load (unless given a :class:`Scene`), cut the floor plan, and assess the floor's families.

    Examples
    --------
    >>> from bimnav.examples import example_path
    >>> floor = prepare_floor(example_path("corridor.json"))
    >>> floor.grid.storey, floor.danger_of["Grinder"]
    ('Level 1', 0.9)
    """
    config = config or MissionConfig()
    say = progress or _quiet
    scene = model if isinstance(model, Scene) else load_model(model, config, progress)
    grid = cut_floor(scene, config, progress)
    robot = config.robot
    clearance = clearance_map(grid.walkable, grid.resolution)
    traversable = configuration_space(clearance, robot.radius_m, grid.walkable)
    families = floor_families(scene, grid)
    say(f"assessing {len(families)} families with the {config.danger.assessor} assessor")
    dangers, warned = assess_families(families, config)
    name = str(model) if not isinstance(model, Scene) else _scene_name(scene)
    return Floor(config=config, scene=scene, grid=grid, clearance=clearance, traversable=traversable,
                 families=families, dangers=dangers, warnings=warned, model=name)


def mission_constraint(floor: Floor, start: tuple[float, float], goal: tuple[float, float],
                       config: MissionConfig | None = None) -> KeepOut:
    """The keep-out constraint of one start/goal on a prepared floor (shared by every planner)."""
    config = config or floor.config
    s, g = mission_cells(floor.grid, floor.traversable, start, goal, config.search.allow_corner_cutting)
    coeffs = object_coefficients(floor.grid, floor.danger_of, config.fields.default_danger,
                                 config.fields.boundary_danger)
    margins = object_margins(floor.grid, coeffs, config.safety, floor.family_margins)
    return keep_out_constraint(floor.grid, floor.traversable, margins, config.robot.radius_m, s, g,
                               allow_corner_cutting=config.search.allow_corner_cutting,
                               tolerance_m=config.safety.relax_tolerance_m)


def plan_floor(floor: Floor, start: tuple[float, float], goal: tuple[float, float],
               config: MissionConfig | None = None, progress: Progress | None = None) -> list[Plan]:
    """Run the config's planners (baseline first) on one start/goal of a prepared floor.

    ``config`` defaults to the floor's; one with another robot radius or floor is an error
    (the floor was cut and inflated for its own). Every planner searches the same keep-out
    constraint; each plan's ``detour`` is its length over the shortest path that keeps it.
    """
    config = config or floor.config
    if config.robot != floor.config.robot or config.floor != floor.config.floor:
        raise InputError("this floor was prepared for another robot or floor setting",
                         "prepare_floor() again with the new config")
    say = progress or _quiet
    dangers = floor.danger_of
    constraint = mission_constraint(floor, start, goal, config)
    common: dict[str, Any] = dict(robot_radius=config.robot.radius_m, dangers=dangers, field_params=config.fields,
                                  search_params=config.search, traversable=floor.traversable,
                                  clearance=floor.clearance, safety=config.safety, nav2=config.nav2,
                                  family_margins=floor.family_margins, constraint=constraint,
                                  exposure=floor.exposure_field())
    plans = []
    for key in config.planner_keys:
        spec = planner_spec(key)
        say(f"planning with {spec.label}")
        plans.append(plan(floor.grid, start, goal, planner=spec, **common))
    shortest = next((p for p in plans if p.planner == "astar"), None)
    if shortest is None:
        shortest = plan(floor.grid, start, goal, planner="astar", **common)
    length = shortest.metrics["path_length_m"]
    for p in plans:
        p.metrics["detour"] = p.metrics["path_length_m"] / length - 1.0 if length else 0.0
    return plans


def run_mission(model: str | Path | Scene | Floor, config: MissionConfig | None = None, *,
                start: tuple[float, float], goal: tuple[float, float],
                progress: Progress | None = None) -> MissionResult:
    """Plan one mission end to end: the one entry point every command and the API share.

    Parameters
    ----------
    model
        A model file (``.ifc``, ``.json``, ROS map ``.yaml``, mesh), a loaded :class:`Scene`,
        or a :class:`Floor` from :func:`prepare_floor` to reuse.
    config
        Every setting (:class:`MissionConfig`); default settings when None.
    start, goal
        World (x, y) in metres on the config's storey.
    progress
        Called with one-line progress messages.

    Examples
    --------
    >>> from bimnav.examples import example_path
    >>> cfg = MissionConfig(planners=("mha",))
    >>> res = run_mission(example_path("corridor.json"), cfg, start=(0.5, 1.0), goal=(8.5, 8.0))
    >>> [p.planner for p in res.plans], res.chosen.label
    (['astar', 'mha'], 'Danger-weighted MHA*')
    >>> res.chosen.metrics["path_length_m"] >= res.baseline.metrics["path_length_m"]
    True
    """
    config = config or (model.config if isinstance(model, Floor) else MissionConfig())
    floor = model if isinstance(model, Floor) else prepare_floor(model, config, progress)
    start = (float(start[0]), float(start[1]))
    goal = (float(goal[0]), float(goal[1]))
    plans = plan_floor(floor, start, goal, config, progress)
    return MissionResult(config=config, floor=floor, start=start, goal=goal, plans=plans)
