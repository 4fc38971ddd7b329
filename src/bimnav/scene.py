"""What every loader produces: a :class:`Scene` of :class:`SceneObject` with identity and geometry.

Geometry is always in world metres, x right, y up, z up. An object carries either

* a 2-D ``footprint`` (a shapely geometry) extruded over ``z_range`` (a prism) — what the JSON
  scene format and simple generators give — or
* a triangle ``mesh`` (vertices ``(N, 3)`` float64, faces ``(M, 3)`` int64) — what IFC and mesh
  files give; the floor plan projects the part of it inside the robot's height band.

The ``role`` says what the floor plan does with an object; :data:`ROLE_POLICY` is the one
table every reader takes it from (the floor plan: what blocks and what is floor or passage;
:mod:`bimnav.fields.emitters`: what repels; :meth:`Scene.families`: what is assessed; the
figures: how it is drawn):

================  ======  =====  ========  ========  ===============================================
role              blocks  emits  assessed  passable  what
================  ======  =====  ========  ========  ===============================================
``obstacle``      yes     yes    yes       no        any physical element inside the height band
``door``          closed  closed yes       open      passable unless its state is ``closed``
``window``        yes     yes    yes       no        never a passage; drawn as a window
``curtain_wall``  yes     yes    yes       no        glazed walls and their panels; drawn as a window
``railing``       yes     yes    yes       no        railings, balustrades (fall edges)
``stair``         yes     yes    yes       no        stairs, ramps: their whole plan, for a ground robot
``covering``      yes     yes    yes       no        ceilings, cladding: where their body is in the band
``roof``          yes     yes    yes       no        roofs: where they come down into the band (headroom)
``space``         no      no     no        floor     walkable floor area (IfcSpace, JSON ``floor``)
``slab``          no      no     no        floor     floor where a storey has no spaces; floor support
``opening``       no      no     no        passage   an unfilled opening in a wall at floor level
``void``          no      no     no        no floor  a hole in the floor (slab opening, stair well)
``ignore``        no      no     no        no        kept for identity only (floor finishes, ...)
================  ======  =====  ========  ========  ===============================================
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Role = Literal["obstacle", "door", "window", "curtain_wall", "railing", "stair", "covering", "roof",
               "space", "slab", "opening", "void", "ignore"]


@dataclass(frozen=True)
class RolePolicy:
    """What the floor plan, the fields, the danger table and the figures do with a role.

    ``blocks``: an obstacle where its body lies inside the robot's height band (doors: when
    closed). ``emits``: its cells repel (open doors never do). ``assessed``: its family goes to
    the danger assessors (every emitter is assessed). ``passable``: ``"floor"`` (walkable area),
    ``"passage"`` (joins floor areas: open doors, unfilled openings), ``"void"`` (removes floor)
    or ``""``. ``draw``: how figures show it (``"class"``, ``"door"``, ``"window"``, ``"stair"``,
    ``"none"``).
    """

    blocks: bool
    emits: bool
    assessed: bool
    passable: str = ""
    draw: str = "class"


#: The one role table (see the module notes).
ROLE_POLICY: dict[str, RolePolicy] = {
    "obstacle": RolePolicy(True, True, True),
    "door": RolePolicy(False, True, True, "passage", "door"),
    "window": RolePolicy(True, True, True, "", "window"),
    "curtain_wall": RolePolicy(True, True, True, "", "window"),
    "railing": RolePolicy(True, True, True),
    "stair": RolePolicy(True, True, True, "", "stair"),
    "covering": RolePolicy(True, True, True),
    "roof": RolePolicy(True, True, True),
    "space": RolePolicy(False, False, False, "floor", "none"),
    "slab": RolePolicy(False, False, False, "floor", "none"),
    "opening": RolePolicy(False, False, False, "passage", "none"),
    "void": RolePolicy(False, False, False, "void", "none"),
    "ignore": RolePolicy(False, False, False, "", "none"),
}
ROLES: tuple[str, ...] = tuple(ROLE_POLICY)


def roles_where(**flags: object) -> tuple[str, ...]:
    """The roles whose policy has every given attribute value.

    Examples
    --------
    >>> roles_where(passable="floor")
    ('space', 'slab')
    >>> "window" in roles_where(emits=True) and "ignore" not in roles_where(assessed=True)
    True
    """
    return tuple(r for r, p in ROLE_POLICY.items() if all(getattr(p, k) == v for k, v in flags.items()))


@dataclass
class Mesh:
    """A triangle mesh in world metres."""

    vertices: np.ndarray  # (N, 3) float64
    faces: np.ndarray  # (M, 3) int64

    @property
    def z_range(self) -> tuple[float, float]:
        z = self.vertices[:, 2]
        return float(z.min()), float(z.max())

    @property
    def bounds_2d(self) -> tuple[float, float, float, float]:
        v = self.vertices
        return float(v[:, 0].min()), float(v[:, 1].min()), float(v[:, 0].max()), float(v[:, 1].max())


@dataclass
class SceneObject:
    """One building element or object, with its identity and its geometry.

    ``id`` is the object's index in :attr:`Scene.objects`; it is the value written into
    :attr:`bimnav.grid.Grid.labels` for the cells the object occupies.
    """

    id: int
    family: str
    role: Role = "obstacle"
    name: str = ""
    description: str = ""
    ifc_class: str | None = None
    global_id: str | None = None
    type_name: str | None = None
    storey: str | None = None
    properties: dict[str, Any] = field(default_factory=dict)
    footprint: Any = None  # shapely geometry (Polygon / MultiPolygon), world metres
    z_range: tuple[float, float] | None = None  # world z of a prism footprint; None = all heights
    mesh: Mesh | None = None
    danger: float | None = None  # a danger coefficient given by the model itself (e.g. JSON scene)
    state: str | None = None  # doors: "open" / "closed"; None = the default (open)
    tags: tuple[str, ...] = ()  # free-form markers, e.g. ("stair",)
    object_type: str | None = None  # IFC ObjectType (user-defined type text)
    predefined_type: str | None = None  # IFC PredefinedType (e.g. ELEVATOR, FORKLIFT), NOTDEFINED/USERDEFINED dropped
    classification: tuple[str, ...] = ()  # "System:Identification Name" per IfcClassificationReference

    @property
    def family_key(self) -> str:
        """The key objects are grouped by for danger assessment."""
        return self.family

    def summary(self) -> dict[str, Any]:
        """A JSON-ready identity record (no geometry)."""
        return {
            "id": self.id,
            "family": self.family,
            "role": self.role,
            "name": self.name,
            "description": self.description,
            "ifc_class": self.ifc_class,
            "global_id": self.global_id,
            "type_name": self.type_name,
            "storey": self.storey,
            "state": self.state,
            "danger": self.danger,
        }


@dataclass
class Storey:
    """A building storey. ``elevation_m`` is the floor height in world metres (None if unknown)."""

    name: str
    elevation_m: float | None = None
    global_id: str | None = None


@dataclass
class Family:
    """Objects grouped by family key: what a danger assessor reads."""

    key: str
    ifc_class: str | None
    count: int
    names: list[str]
    descriptions: list[str]
    properties: dict[str, Any]
    storeys: list[str]
    object_ids: list[int]
    given_danger: float | None = None
    classes: list[str] = field(default_factory=list)  # every IFC class among the members, sorted
    object_types: list[str] = field(default_factory=list)
    predefined_types: list[str] = field(default_factory=list)
    classification: list[str] = field(default_factory=list)

    def as_prompt_record(self, max_items: int = 5) -> dict[str, Any]:
        """The family as plain JSON data for a prompt (untrusted text, quoted by json.dumps)."""
        return {
            "family": self.key,
            "ifc_class": self.ifc_class,
            "count": self.count,
            "names": self.names[:max_items],
            "descriptions": self.descriptions[:max_items],
            "properties": dict(list(self.properties.items())[:20]),
            **({"object_types": self.object_types[:max_items]} if self.object_types else {}),
            **({"predefined_types": self.predefined_types[:max_items]} if self.predefined_types else {}),
            **({"classification": self.classification[:max_items]} if self.classification else {}),
        }


def _is_common(key: str) -> bool:
    return key.startswith("Pset_") and key.split(".", 1)[0].endswith("Common")


@dataclass
class Scene:
    """A loaded model: objects, storeys and where it came from.

    ``raster`` is set only by loaders whose input is already a grid (ROS maps); the floor plan
    then uses it as is.
    """

    objects: list[SceneObject]
    storeys: list[Storey] = field(default_factory=list)
    source: str | None = None
    format: str = "unknown"
    schema: str | None = None
    raster: Any = None  # bimnav.grid.Grid for pre-rasterised inputs
    metadata: dict[str, Any] = field(default_factory=dict)

    def storey(self, name: str | None) -> Storey | None:
        """The storey called ``name`` (None when the scene has no storeys or name is None)."""
        if name is None:
            return None
        for s in self.storeys:
            if s.name == name:
                return s
        return None

    def on_storey(self, name: str | None) -> list[SceneObject]:
        """Objects contained in storey ``name`` (all objects when ``name`` is None)."""
        if name is None:
            return list(self.objects)
        return [o for o in self.objects if o.storey == name]

    def families(self, objects: list[SceneObject] | None = None,
                 roles: tuple[str, ...] | None = None) -> list[Family]:
        """Group ``objects`` (default: all) with a role in ``roles`` (default: the roles
        :data:`ROLE_POLICY` marks ``assessed``) by family key, in first-seen order.

        A family's ``properties`` list the ``Pset_*Common`` values first (the standard ones),
        then the rest, first member first; ``classes`` holds every IFC class among its members.
        """
        if roles is None:
            roles = roles_where(assessed=True)
        groups: OrderedDict[str, list[SceneObject]] = OrderedDict()
        for o in self.objects if objects is None else objects:
            if o.role in roles:
                groups.setdefault(o.family_key, []).append(o)
        out = []
        for key, objs in groups.items():
            names = list(dict.fromkeys(o.name for o in objs if o.name))
            descs = list(dict.fromkeys(o.description for o in objs if o.description))
            props: dict[str, Any] = {}
            for common in (True, False):
                for o in objs:
                    for k, v in o.properties.items():
                        if _is_common(k) == common:
                            props.setdefault(k, v)
            classes = [o.ifc_class for o in objs if o.ifc_class]
            dangers = [o.danger for o in objs if o.danger is not None]
            # the majority class; ties go to the alphabetically first, never to hash order
            majority = min(set(classes), key=lambda c: (-classes.count(c), c)) if classes else None
            out.append(Family(
                key=key,
                ifc_class=majority,
                count=len(objs),
                names=names,
                descriptions=descs,
                properties=props,
                storeys=sorted({o.storey for o in objs if o.storey}),
                object_ids=[o.id for o in objs],
                given_danger=max(dangers) if dangers else None,
                classes=sorted(set(classes)),
                object_types=list(dict.fromkeys(o.object_type for o in objs if o.object_type)),
                predefined_types=list(dict.fromkeys(o.predefined_type for o in objs if o.predefined_type)),
                classification=list(dict.fromkeys(c for o in objs for c in o.classification)),
            ))
        return out
