"""The bimnav JSON scene format: a small, validated way to describe a floor by hand.

Example::

    {
      "format": "bimnav-scene", "version": 1, "name": "corridor",
      "floor": [{"points": [[0, 0], [10, 0], [10, 4], [0, 4]]}],
      "obstacles": [
        {"family": "Basic Wall:Interior Partition", "shape": "rectangle",
         "center": [5, 2], "size": [0.1, 2.0]},
        {"family": "Grinder", "description": "angle grinder on a stand",
         "shape": "circle", "center": [3, 1], "radius": 0.3, "danger": 0.9}
      ],
      "doors": [{"name": "D1", "shape": "rectangle", "center": [5, 3.5], "size": [0.1, 0.9]}],
      "missions": [{"name": "m1", "start": [1, 2], "goal": [9, 2]}]
    }

Coordinates are world metres (x right, y up). The JSON Schema is
``bimnav/schemas/scene.schema.json`` (:func:`scene_json_schema`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

import shapely
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)
from shapely import affinity
from shapely.geometry import Point, Polygon, box

from .._readers import MAX_SCENE_BYTES, decode_text, parse_json, read_bytes
from ..errors import InputError
from ..scene import Scene, SceneObject, Storey

#: Coordinates beyond this many metres from the origin are refused (no building is 1000 km wide).
MAX_COORD = 1.0e6

Coord = Annotated[float, Field(allow_inf_nan=False, ge=-MAX_COORD, le=MAX_COORD)]
XY = tuple[Coord, Coord]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class PolygonShape(_Strict):
    shape: Literal["polygon"] = "polygon"
    points: list[XY] = Field(min_length=3)
    holes: list[list[XY]] = Field(default_factory=list)

    def geometry(self):
        return Polygon(self.points, self.holes)


class RectangleShape(_Strict):
    shape: Literal["rectangle"]
    center: XY
    size: tuple[Annotated[float, Field(gt=0, le=MAX_COORD)], Annotated[float, Field(gt=0, le=MAX_COORD)]]
    angle_deg: Annotated[float, Field(allow_inf_nan=False)] = 0.0

    def geometry(self):
        (cx, cy), (w, h) = self.center, self.size
        rect = box(cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        return affinity.rotate(rect, self.angle_deg, origin=(cx, cy)) if self.angle_deg else rect


class CircleShape(_Strict):
    shape: Literal["circle"]
    center: XY
    radius: Annotated[float, Field(gt=0, le=MAX_COORD)]

    def geometry(self):
        return Point(self.center).buffer(self.radius, quad_segs=16)


class _Placed(_Strict):
    """Fields shared by everything with a shape: the shape's fields sit beside the identity."""

    shape: Literal["polygon", "rectangle", "circle"] = "polygon"
    points: list[XY] | None = None
    holes: list[list[XY]] | None = None
    center: XY | None = None
    size: tuple[float, float] | None = None
    angle_deg: float | None = None
    radius: float | None = None

    def geometry(self):
        fields = {k: v for k, v in self.model_dump().items()
                  if k in ("shape", "points", "holes", "center", "size", "angle_deg", "radius") and v is not None}
        try:
            shapes: dict[str, type[PolygonShape | RectangleShape | CircleShape]] = {
                "polygon": PolygonShape, "rectangle": RectangleShape, "circle": CircleShape}
            spec = shapes[self.shape]
            geom = spec.model_validate(fields).geometry()
        except ValidationError as exc:
            raise ValueError(_first_error(exc)) from None
        if not geom.is_valid:
            reason = shapely.is_valid_reason(geom)
            raise ValueError(f"{self.shape} is not a valid simple shape ({reason}); self-intersecting?")
        if geom.area <= 0:
            raise ValueError(f"{self.shape} has no area")
        return geom

    @model_validator(mode="after")
    def _check_shape(self):
        self.geometry()
        return self


class FloorArea(_Placed):
    name: str = "floor"


class Obstacle(_Placed):
    family: str = Field(min_length=1, max_length=500)
    name: str = Field("", max_length=500)
    description: str = Field("", max_length=5000)
    ifc_class: str | None = Field(None, max_length=100)
    z: tuple[Coord, Coord] | None = None
    danger: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)] | None = None
    kind: Literal["obstacle", "stair"] = "obstacle"
    properties: dict[str, Any] = Field(default_factory=dict)

    @field_validator("z")
    @classmethod
    def _z_ordered(cls, v):
        if v is not None and v[0] > v[1]:
            raise ValueError("z must be [z_min, z_max] with z_min <= z_max")
        return v


class Door(_Placed):
    name: str = Field("", max_length=500)
    family: str = Field("Door", min_length=1, max_length=500)
    description: str = Field("", max_length=5000)
    state: Literal["open", "closed"] = "open"


class Mission(_Strict):
    name: str = "mission"
    start: XY
    goal: XY
    robot_radius: Annotated[float, Field(ge=0, le=10)] | None = None
    context: str | None = None


class StoreyModel(_Strict):
    name: str
    elevation: Coord = 0.0


class SceneModel(_Strict):
    """A bimnav JSON scene (``"format": "bimnav-scene"``)."""

    format: Literal["bimnav-scene"] = "bimnav-scene"
    version: Literal[1] = 1
    name: str = "scene"
    units: Literal["m"] = "m"
    storey: StoreyModel | None = None
    floor: list[FloorArea] = Field(min_length=1)
    obstacles: list[Obstacle] = Field(default_factory=list)
    doors: list[Door] = Field(default_factory=list)
    missions: list[Mission] = Field(default_factory=list)


def scene_json_schema() -> dict[str, Any]:
    """The JSON Schema of the scene format (what ``schemas/scene.schema.json`` holds)."""
    return SceneModel.model_json_schema()


def _first_error(exc: ValidationError) -> str:
    err = exc.errors()[0]
    where = ".".join(str(p) for p in err["loc"]) or "(top level)"
    return f"{where}: {err['msg']}"


def parse_scene(data: Any, source: str | None = None) -> Scene:
    """Validate parsed JSON data and build a :class:`~bimnav.scene.Scene`.

    Raises
    ------
    InputError
        Naming the first field that is wrong.
    """
    try:
        model = SceneModel.model_validate(data)
    except ValidationError as exc:
        where = f"{source}: " if source else ""
        raise InputError(f"{where}invalid scene: {_first_error(exc)}",
                         "see bimnav/schemas/scene.schema.json for the format") from None
    storey = model.storey.name if model.storey else None
    objects: list[SceneObject] = []

    def add(**kw):
        objects.append(SceneObject(id=len(objects), storey=storey, **kw))

    for area in model.floor:
        add(family="Floor", role="space", name=area.name, footprint=area.geometry())
    for ob in model.obstacles:
        add(family=ob.family, role=ob.kind, name=ob.name, description=ob.description,
            ifc_class=ob.ifc_class, properties=dict(ob.properties), footprint=ob.geometry(),
            z_range=tuple(ob.z) if ob.z else None, danger=ob.danger,
            tags=("stair",) if ob.kind == "stair" else ())
    for door in model.doors:
        add(family=door.family, role="door", name=door.name, description=door.description,
            ifc_class="IfcDoor", footprint=door.geometry(), state=door.state)
    storeys = [Storey(model.storey.name, model.storey.elevation)] if model.storey else []
    return Scene(objects=objects, storeys=storeys, source=source, format="bimnav-scene",
                 metadata={"name": model.name, "missions": [m.model_dump() for m in model.missions]})


def load_scene_json(path: str | Path, *, progress: Any = None, cache: bool = True) -> Scene:
    """Read a bimnav JSON scene file (bounded: see :mod:`bimnav._readers`).

    ``progress`` and ``cache`` are accepted for symmetry with the other readers (a scene loads
    in one step and has no cache).
    """
    p = Path(path)
    text = decode_text(read_bytes(p, "the scene", MAX_SCENE_BYTES, "MAX_SCENE_BYTES"), p.name)
    if not text.strip():
        raise InputError(f"{p.name} is empty", "a scene needs at least a floor polygon")
    try:
        data = parse_json(text, p.name, parse_constant=_reject_constant)
    except InputError:
        raise
    except ValueError as exc:
        raise InputError(f"{p.name}: {exc}") from None
    return parse_scene(data, source=str(p))


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number bimnav accepts (coordinates must be finite)")
