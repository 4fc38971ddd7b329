"""One frozen settings object per mission: robot, floor, danger policy, fields, search, planners, outputs.

Built once — by the CLI from its options, by a user in Python, or from a YAML/TOML file
(``--config``) — and read by every step of :func:`bimnav.run_mission`. Nothing downstream
keeps its own copy of a setting.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from .._settings import Settings
from ..errors import InputError
from ..fields import FieldParams
from ..semantics import assessor_names
from .plan import Nav2Params, SearchParams
from .registry import BASELINE, PLANNERS
from .safety import SafetyConfig


class RobotConfig(Settings):
    """The robot: a disc of ``radius_m`` occupying the height band ``floor_clearance_m .. height_m``."""

    radius_m: float = Field(0.2, ge=0, le=10, description="robot radius, m")
    height_m: float = Field(1.0, gt=0, le=20, description="top of the height band above the floor, m")
    floor_clearance_m: float = Field(0.05, ge=0, le=20, description="bottom of the band above the floor, m")
    step_height_m: float = Field(0.03, ge=0, le=1, description="highest sill or step the robot drives over, m: "
                                 "an unfilled opening whose bottom is this low is a passage")

    @model_validator(mode="after")
    def _band(self) -> RobotConfig:
        if not self.floor_clearance_m < self.height_m:
            raise ValueError(f"height_m {self.height_m} must be above floor_clearance_m {self.floor_clearance_m}")
        if not self.step_height_m < self.height_m:
            raise ValueError(f"step_height_m {self.step_height_m} must be below height_m {self.height_m}")
        return self


class FloorConfig(Settings):
    """Which floor, cut how: storey, cell size, door states, geometry cache."""

    storey: str | None = Field(None, description="storey name or elevation; None: the lowest with walkable space")
    resolution_m: float = Field(0.05, gt=0, le=10, description="cell size, m")
    doors: tuple[tuple[str, Literal["open", "closed"]], ...] = Field(
        (), description="door states by GlobalId, name or family ('*' for all), in order")
    cache: bool = Field(True, description="read and write the on-disk geometry caches")

    @field_validator("doors", mode="before")
    @classmethod
    def _doors(cls, v: Any) -> Any:
        if isinstance(v, Mapping):
            return tuple((str(k), str(s).lower()) for k, s in v.items())
        return v

    @field_validator("resolution_m")
    @classmethod
    def _finite(cls, v: float) -> float:
        if not math.isfinite(v) or v < 1e-4:
            raise ValueError(f"resolution must be at least 0.0001 m, got {v!r}")
        return v

    @property
    def door_states(self) -> dict[str, str] | None:
        """``{selector: state}`` as :func:`bimnav.floorplan` takes it (None when no door is set)."""
        return dict(self.doors) or None


class DangerConfig(Settings):
    """Who rates each family and how: assessor, site context, overrides, LLM endpoint."""

    assessor: str = Field("rules", description="a registered assessor: rules, openai, llamacpp, manual, ...")
    context: str | None = Field(None, description="site notes for the assessors")
    overrides: Path | None = Field(None, description="YAML/JSON file of family -> danger applied on top")
    manual_file: Path | None = Field(None, description="the danger file of the manual assessor")
    llm_model: str | None = None
    base_url: str | None = None
    api_key: str | None = Field(None, exclude=True, repr=False)
    model_path: Path | None = None
    llm_timeout_s: float = Field(120.0, gt=0, le=3600, description="deadline of one LLM request as a whole, s")
    llm_context: int | None = Field(None, ge=256, le=10_000_000,
                                    description="the LLM server's context in tokens (None: asked from the server)")
    llm_chunk_size: int | None = Field(None, ge=1, le=1000, description="most families per LLM request")
    samples: int = Field(0, ge=0, le=50, description="LLM answers per family fused with the rules (0: one, as given)")
    risk: Literal["mean", "q90", "cvar0.9"] = Field("mean", description="coefficient the field uses")
    normalize: Literal["none", "paper"] = "none"
    refresh: bool = False

    @field_validator("assessor")
    @classmethod
    def _registered(cls, v: str) -> str:
        if v not in assessor_names():
            raise ValueError(f"unknown assessor {v!r} (choose from {', '.join(assessor_names())})")
        return v

    @field_validator("llm_timeout_s")
    @classmethod
    def _finite_timeout(cls, v: float) -> float:
        if not math.isfinite(v):
            raise ValueError("must be a finite number of seconds")
        return v

    @model_validator(mode="after")
    def _manual(self) -> DangerConfig:
        if self.assessor == "manual" and self.manual_file is None and self.overrides is None:
            raise ValueError("the manual assessor needs a danger file (manual_file, or overrides)")
        return self


class OutputConfig(Settings):
    """What a run writes besides its report: figures, exports, timings."""

    figures: bool = True
    exports: tuple[Literal["nav2"], ...] = ()
    reproducible: bool = Field(False, description="write timings as 0 so repeated runs are byte-identical")


class RouteConfig(Settings):
    """Routes across storeys: which transitions the robot may take and what each costs.

    A lift ride costs ``lift_cost_m`` metres-equivalent (waiting for the car plus the ride:
    the default 20 m is about 15 s of waiting and 5 s of travel at 1 m/s) plus
    ``lift_per_storey_m`` for each storey it passes. A ramp or a stair costs its walked length
    (along the slope) times ``ramp_factor`` / ``stair_factor``. See docs/multistorey.md.
    """

    lift_cost_m: float = Field(20.0, ge=0, le=1e5, description="lift cost, metres-equivalent per ride")
    lift_per_storey_m: float = Field(3.0, ge=0, le=1e4, description="lift cost per storey travelled, metres-equivalent")
    lifts: tuple[tuple[str, Literal["on", "off"]], ...] = Field(
        (), description="lift states by name, GlobalId or family ('*' for all), in order")
    max_ramp_slope: float = Field(1 / 12, gt=0, le=1.0, description="steepest ramp the robot drives, rise/run")
    ramp_factor: float = Field(1.0, ge=1.0, le=100.0, description="a metre of ramp counts this many metres")
    stairs: bool = Field(False, description="the robot climbs stairs (IfcStair/IfcStairFlight join storeys)")
    stair_factor: float = Field(3.0, ge=1.0, le=100.0, description="a metre of stair counts this many metres")
    landing_reach_m: float = Field(1.0, gt=0, le=10.0,
                                   description="farthest a landing cell may lie from its lift, ramp or stair end, m")

    @field_validator("lifts", mode="before")
    @classmethod
    def _lifts(cls, v: Any) -> Any:
        if isinstance(v, Mapping):
            return tuple((str(k), str(s).lower()) for k, s in v.items())
        return v

    @property
    def lift_states(self) -> dict[str, str]:
        return dict(self.lifts)


class MissionConfig(Settings):
    """Every setting of a mission, frozen.

    ``safety`` holds the keep-out margins (default: objects of danger >= 0.8 kept 0.5 m from
    the robot's body, relaxed with a warning where no route keeps them) and the detour budget.

    Examples
    --------
    >>> cfg = MissionConfig(robot={"radius_m": 0.3}, planners=("mha", "cost"))
    >>> cfg.robot.radius_m, cfg.planners, cfg.baseline
    (0.3, ('mha', 'cost'), 'astar')
    >>> cfg.robot.radius_m = 1.0
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: RobotConfig settings are frozen: cannot set 'radius_m' (make a changed copy ...)
    >>> MissionConfig(planners=("dijkstra",))
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: invalid planner keys (MissionConfig planners): unknown planner 'dijkstra' (choose from astar, mha_unsmoothed, mha_smoothed, mha, cost, budget, nav2)
    """

    robot: RobotConfig = RobotConfig()
    floor: FloorConfig = FloorConfig()
    danger: DangerConfig = DangerConfig()
    fields: FieldParams = FieldParams()
    search: SearchParams = SearchParams()
    safety: SafetyConfig = SafetyConfig()
    nav2: Nav2Params = Nav2Params()
    planners: tuple[str, ...] = Field(("mha",), min_length=1, description="planner keys, in order")
    baseline: str | None = Field(BASELINE, description="planner every other is compared against (None: none)")
    outputs: OutputConfig = OutputConfig()
    route: RouteConfig = RouteConfig()

    @field_validator("planners", "baseline")
    @classmethod
    def _known(cls, v: Any) -> Any:
        for key in (v,) if isinstance(v, str) else (v or ()):
            if key not in PLANNERS:
                raise ValueError(f"unknown planner {key!r} (choose from {', '.join(PLANNERS)})")
        return v

    @property
    def planner_keys(self) -> tuple[str, ...]:
        """The planners a mission runs: the baseline first (once), then ``planners``."""
        keys = [self.baseline] if self.baseline else []
        keys += [k for k in self.planners if k not in keys]
        return tuple(keys)

    def with_(self, **sections: Any) -> MissionConfig:
        """A copy with whole sections or nested fields replaced, validated again.

        >>> MissionConfig().with_(robot={"radius_m": 0.1}).robot.radius_m
        0.1
        """
        data = self.model_dump(mode="python", exclude_unset=True)  # keeps which fields a user set
        for name, value in sections.items():
            if isinstance(value, Settings):
                value = value.model_dump(mode="python", exclude_unset=True)
            if isinstance(value, Mapping) and name in type(self).model_fields and name not in ("planners",):
                data[name] = {**data.get(name, {}), **value}
            else:
                data[name] = value
        if self.danger.api_key is not None:  # excluded from dumps, kept in copies
            data.setdefault("danger", {}).setdefault("api_key", self.danger.api_key)
        return MissionConfig.checked(data)

    @classmethod
    def from_file(cls, path: str | Path) -> MissionConfig:
        """Read a YAML (``.yaml``/``.yml``) or TOML (``.toml``) config file.

        The file holds the sections of this class (``robot:``, ``floor:``, ``danger:``,
        ``fields:``, ``search:``, ``safety:``, ``nav2:``, ``planners:``, ``baseline:``, ``outputs:``,
        ``route:``); anything else
        is an :class:`InputError`.
        """
        from .._readers import parse_toml, parse_yaml, read_text

        p = Path(path)
        text = read_text(p, "the config file")
        what = f"the config file {p}"
        data = parse_toml(text, what) if p.suffix.lower() == ".toml" else parse_yaml(text, what)
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise InputError(f"the config file {p} must hold a mapping of sections")
        return cls.checked(data)
