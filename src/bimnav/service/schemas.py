"""The request and response bodies of every endpoint (pydantic; they make /openapi.json)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from ..mission.live import Change

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
Point = tuple[FiniteFloat, FiniteFloat]


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class ErrorBody(BaseModel):
    """Every 4xx/5xx answer: one line, as the CLI prints it."""

    error: str = Field(description="what is wrong and what to do, one line")
    type: str = Field(description="the error class, e.g. InputError, NotFoundError, BusyError")
    status: int


class Health(BaseModel):
    status: Literal["ok"]
    version: str
    models_loaded: int


class ModelInfo(BaseModel):
    name: str
    format: str
    size_bytes: int
    loaded: bool


class ModelList(BaseModel):
    models: list[ModelInfo]


class StoreyInfo(BaseModel):
    name: str
    elevation_m: float | None
    default: bool
    spaces: int
    doors: int
    elements: int
    scene_version: int | None = Field(None, description="the storey's scene version once it has been prepared")


class StoreyList(BaseModel):
    model: str
    storeys: list[StoreyInfo]


class PlanRequest(_Body):
    """One mission. Settings left out keep the server's ``--config``."""

    model: Annotated[str, Field(min_length=1, max_length=255, description="a model name from GET /v1/models")]
    storey: Annotated[str, Field(max_length=255)] | None = Field(None, description="storey name or elevation; default: the lowest with walkable space")
    start: Point = Field(description="world (x, y), metres")
    goal: Point = Field(description="world (x, y), metres")
    planner: str | None = Field(None, description="astar, mha, mha_smoothed, mha_unsmoothed or cost (default: the config's)")
    baseline: bool = Field(True, description="also run naive A* to compare against (the explanation uses it)")
    robot_radius: float | None = Field(None, ge=0, le=10, allow_inf_nan=False, description="metres")
    keep_out: dict[float, float] | list[tuple[float, float]] | None = Field(
        None, description="keep-out rules as the CLI's --keep-out: {danger threshold: metres from the robot's body}; "
                          "{} turns the default margins off")
    max_detour: float | None = Field(None, ge=0, le=100, allow_inf_nan=False, description="longest detour accepted, fraction of the shortest path (needs a build with the safety settings)")
    fields: dict[str, Any] | None = Field(None, description="potential-field settings (FieldParams: k_rep, decay_m, smoothing_sigma_m, ...)")
    search: dict[str, Any] | None = Field(None, description="search settings (SearchParams: w1, w2, alpha, heuristic, anchor, max_expansions, time_budget_s, ...)")


class ClosestApproach(BaseModel):
    id: int
    family: str
    name: str
    ifc_class: str | None
    danger: float
    closest_m: float
    at: list[float]


class PlanResponse(BaseModel):
    model: str
    storey: str | None
    planner: str
    label: str
    frame_id: Literal["map"] = "map"
    path: list[list[float]] = Field(description="waypoints, world metres, start to goal")
    metrics: dict[str, Any] = Field(description="planner, path_length_m, ado_m, min_clearance_m, expansions, time_s, bound, cost, cells (as report.json)")
    baseline: dict[str, Any] | None = Field(None, description="the same numbers for naive A*")
    closest_approach: list[ClosestApproach]
    explanation: str = Field(description="markdown, as explanation.md")
    scene_version: int


class ChangeRequest(_Body):
    storey: Annotated[str, Field(max_length=255)] | None = None
    base_version: int | None = Field(None, ge=0, description="refuse with 409 unless the scene is still at this version")
    changes: list[Change] = Field(min_length=1)


class ChangeResponse(BaseModel):
    model: str
    storey: str | None
    scene_version: int
