"""Generate the paper's suite of rooms (re-created) as two IFC4 files and a missions file.

The reference paper validated its planner on a Revit model of a suite of rooms at SDSU that is
not public. This module rebuilds that suite, as faithfully as the text allows, with
``ifcopenshell.api``: a west corridor, the room of interest "Lab 101" (Room A), the room above
it "Lab 102" (Room B) with a side door into A, two rooms further east, 12 interior partitions of
type "Basic Wall:Interior Partition" (the paper's "Basic Wall Interior Partition (x12)"), and the
three objects the paper scores: a chair, another robot and a grinder.

Scenario 1 puts the objects near the direct route of the mission; scenario 2 clusters them at
"Door A-main" so that the safer route goes through Room B and "Door A-side". See
``docs/suite.md`` for the plan and how it maps to the paper.

Run ``python -m bimnav.examples.build_suite [--out DIR]``; by default the files are written
next to this module. The output is deterministic: fixed GlobalIds (UUID5 of a label), a fixed
header, no randomness, so rebuilding gives byte-identical files.
"""

from __future__ import annotations

import argparse
import json
import math
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import ifcopenshell
import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.feature
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.pset
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.style
import ifcopenshell.api.type
import ifcopenshell.api.unit
import ifcopenshell.guid
import numpy as np
from ifcopenshell.util.shape_builder import ShapeBuilder

from ..errors import InputError

GUID_NAMESPACE = uuid.UUID("5b0c3f7e-2d4a-5e61-9a8b-6c1d0e2f3a4b")
HEADER_TIMESTAMP = "2024-01-01T00:00:00"
STOREY_NAME = "Level 1"

WALL_HEIGHT = 2.7
EXTERIOR_WALL_TYPE = "Basic Wall:Exterior - 200mm"
PARTITION_TYPE = "Basic Wall:Interior Partition"
DOOR_TYPE = "Single-Flush:0915 x 2134mm"
DOOR_WIDTH = 0.915
DOOR_HEIGHT = 2.134
ROBOT_RADIUS = 0.2


@dataclass(frozen=True)
class WallSpec:
    """An axis-aligned wall: its rectangle in plan (metres) and its type."""

    key: str
    rect: tuple[float, float, float, float]  # x0, y0, x1, y1
    exterior: bool
    where: str

    @property
    def along_x(self) -> bool:
        x0, y0, x1, y1 = self.rect
        return (x1 - x0) >= (y1 - y0)


@dataclass(frozen=True)
class DoorSpec:
    """A door centred at ``centre`` (world coordinate along its wall's axis)."""

    key: str
    name: str
    wall: str
    centre: float
    connects: tuple[str, str]


@dataclass(frozen=True)
class SpaceSpec:
    key: str
    name: str
    long_name: str
    rect: tuple[float, float, float, float]


@dataclass(frozen=True)
class Placement2D:
    """Where an object stands: footprint centre (x, y) and heading (degrees, CCW from +x)."""

    x: float
    y: float
    angle: float = 0.0


# --- the plan ------------------------------------------------------------------------------
EXTERIOR_WALLS = (
    WallSpec("E-S", (0.0, 0.0, 12.0, 0.2), True, "south facade"),
    WallSpec("E-N", (0.0, 8.8, 12.0, 9.0), True, "north facade"),
    WallSpec("E-W", (0.0, 0.2, 0.2, 8.8), True, "west facade"),
    WallSpec("E-E", (11.8, 0.2, 12.0, 8.8), True, "east facade"),
)
# Exactly 12 partitions, split where a Revit model would be: at doors and T-junctions.
PARTITIONS = (
    WallSpec("P01", (2.2, 0.2, 2.3, 2.2), False, "corridor / Lab 101, south part"),
    WallSpec("P02", (2.2, 2.2, 2.3, 3.8), False, "corridor / Lab 101, holds Door A-main"),
    WallSpec("P03", (2.2, 3.8, 2.3, 5.4), False, "corridor / Lab 101 + Lab 102, at the junction"),
    WallSpec("P04", (2.2, 5.4, 2.3, 7.0), False, "corridor / Lab 102, holds Door B"),
    WallSpec("P05", (2.2, 7.0, 2.3, 8.8), False, "corridor / Lab 102, north part"),
    WallSpec("P06", (2.3, 4.45, 4.0, 4.55), False, "Lab 101 / Lab 102, west part"),
    WallSpec("P07", (4.0, 4.45, 6.5, 4.55), False, "Lab 101 / Lab 102, holds Door A-side"),
    WallSpec("P08", (6.5, 0.2, 6.6, 2.4), False, "Lab 101 / Office 103, holds Door 103"),
    WallSpec("P09", (6.5, 2.4, 6.6, 6.0), False, "Lab 101 + Lab 102 / Office 103 + Storage 104"),
    WallSpec("P10", (6.5, 6.0, 6.6, 8.8), False, "Lab 102 / Storage 104, holds Door 104"),
    WallSpec("P11", (6.6, 4.45, 9.2, 4.55), False, "Office 103 / Storage 104, west part"),
    WallSpec("P12", (9.2, 4.45, 11.8, 4.55), False, "Office 103 / Storage 104, east part"),
)
DOORS = (
    DoorSpec("D-entrance", "Door Entrance", "E-S", 1.2, ("outside", "Corridor")),
    DoorSpec("D-A-main", "Door A-main", "P02", 3.0, ("Corridor", "Lab 101")),
    DoorSpec("D-B", "Door B", "P04", 6.0, ("Corridor", "Lab 102")),
    DoorSpec("D-A-side", "Door A-side", "P07", 4.9, ("Lab 102", "Lab 101")),
    DoorSpec("D-103", "Door 103", "P08", 1.3, ("Lab 101", "Office 103")),
    DoorSpec("D-104", "Door 104", "P10", 7.4, ("Lab 102", "Storage 104")),
)
SPACES = (
    SpaceSpec("S-corridor", "Corridor", "Corridor", (0.2, 0.2, 2.2, 8.8)),
    SpaceSpec("S-101", "Lab 101", "Room A - room of interest", (2.3, 0.2, 6.5, 4.45)),
    SpaceSpec("S-102", "Lab 102", "Room B - the room above Room A", (2.3, 4.55, 6.5, 8.8)),
    SpaceSpec("S-103", "Office 103", "Office", (6.6, 0.2, 11.8, 4.45)),
    SpaceSpec("S-104", "Storage 104", "Storage", (6.6, 4.55, 11.8, 8.8)),
)

# --- the three scored objects, per scenario ------------------------------------------------
SCENARIO_OBJECTS: dict[int, dict[str, Placement2D]] = {
    # In a row along the direct route across Lab 101, each about 0.2 m beside it (turned to follow
    # it), all on the same side: the shortest path grazes them, and the free floor on the other
    # side lets a safer path keep away at almost no extra length (as in the paper's Table 1).
    1: {
        "robot": Placement2D(3.584, 3.344, -29.2),
        "chair": Placement2D(4.384, 2.932, -29.2),
        "grinder": Placement2D(5.267, 2.461, -29.2),
    },
    # Clustered at Door A-main: the robot in the corridor just north of it, the grinder and the
    # chair just inside, leaving a passable gap of about 0.58 m between them.
    2: {
        "robot": Placement2D(1.85, 3.95, 90.0),
        "grinder": Placement2D(2.75, 2.25, 90.0),
        "chair": Placement2D(2.75, 3.7, 0.0),
    },
}

MISSIONS: dict[int, dict[str, Any]] = {
    1: {
        "start": [2.7, 3.3],
        "goal": [6.1, 1.4],
        "context": (
            "Construction fit-out of the suite: a movable office chair, another autonomous robot "
            "and a walk-behind concrete floor grinder are in use along the route across Lab 101."
        ),
        "paper_results": {
            "Naive A*": {"path_length": 4.29, "ado": 0.34},
            "MHA* without Gaussian Smoothing": {"path_length": 4.55, "ado": 0.50},
            "MHA* with Gaussian Smoothing": {"path_length": 4.29, "ado": 0.58},
            "GPT-MHA*": {"path_length": 4.61, "ado": 0.63},
        },
    },
    2: {
        "start": [1.2, 5.2],
        "goal": [4.2, 2.6],
        "context": (
            "Construction fit-out of the suite: the chair, another autonomous robot and a running "
            "concrete floor grinder are clustered at the main door of Lab 101."
        ),
        "paper_results": {
            "Naive A*": {"path_length": 3.4, "ado": 0.2},
            "GPT-MHA*": {"path_length": 5.35, "ado": 0.28},
        },
    },
}

# The paper's GPT-3.5 output (its "Object Evaluation and Danger Coefficients"), keyed by the
# Revit "Family:Type" of the elements (their names are "Family:Type:Id", as Revit exports them).
PAPER_DANGER = {
    PARTITION_TYPE: {"danger": 0.2, "reason": "Static objects, easily navigated around. Low danger level."},
    "Chair-Breuer:Chair-Breuer": {"danger": 0.5, "reason": "Potential obstruction, moderate risk."},
    "Mobile Robot:Other Robot": {
        "danger": 0.8,
        "reason": "Dynamic object with unpredictable movements. Higher risk.",
    },
    "Concrete Floor Grinder:Grinder": {
        "danger": 0.9,
        "reason": "High-risk due to cutting capabilities and potential for serious harm. Highest danger level.",
    },
}


def stable_guid(label: str) -> str:
    """A fixed IFC GlobalId for ``label`` (UUID5 in the bimnav namespace, IFC base64).

    >>> stable_guid("door:D-A-main") == stable_guid("door:D-A-main")
    True
    >>> len(stable_guid("x"))
    22
    """
    return ifcopenshell.guid.compress(uuid.uuid5(GUID_NAMESPACE, label).hex)


def revit_family(name: str) -> str:
    """The ``Family:Type`` part of a Revit-style element name ``Family:Type:Id``.

    >>> revit_family("Mobile Robot:Other Robot:1042")
    'Mobile Robot:Other Robot'
    """
    return ":".join(name.split(":")[:2])


def placement_matrix(x: float, y: float, z: float = 0.0, angle_deg: float = 0.0) -> np.ndarray:
    """4x4 world placement: translation (x, y, z) and a rotation about +z by ``angle_deg``."""
    a = math.radians(angle_deg)
    c, s = round(math.cos(a), 12), round(math.sin(a), 12)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:3, 3] = [x, y, z]
    return m


def wall_frame(wall: WallSpec) -> tuple[np.ndarray, float, float]:
    """The wall's local frame (x along its axis, y across it), its length and thickness."""
    x0, y0, x1, y1 = wall.rect
    if wall.along_x:
        return placement_matrix(x0, y0), x1 - x0, y1 - y0
    # Rotated +90 deg: local +y points to world -x, so the origin sits on the east face.
    return placement_matrix(x1, y0, 0.0, 90.0), y1 - y0, x1 - x0


class SuiteBuilder:
    """Builds one scenario file. Every creation goes through :meth:`_named` for a fixed GlobalId."""

    def __init__(self, scenario: int) -> None:
        self.scenario = scenario
        self.f = ifcopenshell.api.project.create_file(version="IFC4")
        self.builder = ShapeBuilder(self.f)
        self.labels: dict[int, str] = {}
        self.types: dict[str, ifcopenshell.entity_instance] = {}
        self.walls: dict[str, ifcopenshell.entity_instance] = {}
        self.styles: dict[str, ifcopenshell.entity_instance] = {}

    # --- plumbing ------------------------------------------------------------------------
    def _named(self, entity: ifcopenshell.entity_instance, label: str) -> ifcopenshell.entity_instance:
        self.labels[entity.id()] = label
        return entity

    def _create(self, ifc_class: str, label: str, name: str | None = None, **attrs: Any):
        entity = ifcopenshell.api.root.create_entity(self.f, ifc_class=ifc_class, name=name)
        for key, value in attrs.items():
            setattr(entity, key, value)
        return self._named(entity, label)

    def _place(self, product, matrix: np.ndarray) -> None:
        ifcopenshell.api.geometry.edit_object_placement(self.f, product=product, matrix=matrix, is_si=True)

    def _body(self, product, items: list, style: str | None = None) -> None:
        rep = self.builder.get_representation(self.body, items)
        ifcopenshell.api.geometry.assign_representation(self.f, product=product, representation=rep)
        if style is not None:
            ifcopenshell.api.style.assign_representation_styles(
                self.f, shape_representation=rep, styles=[self.styles[style]]
            )

    def _pset(self, product, name: str, properties: dict[str, Any]) -> None:
        pset = ifcopenshell.api.pset.add_pset(self.f, product=product, name=name)
        ifcopenshell.api.pset.edit_pset(self.f, pset=pset, properties=properties)

    def _box(self, x0: float, y0: float, z0: float, dx: float, dy: float, dz: float):
        """An extruded rectangle with its minimum corner at (x0, y0, z0), in object coordinates."""
        return self.builder.extrude(self.builder.rectangle(size=(dx, dy)), dz, position=(x0, y0, z0))

    def _cylinder_z(self, cx: float, cy: float, z0: float, radius: float, height: float):
        return self.builder.extrude(self.builder.circle(radius=radius), height, position=(cx, cy, z0))

    def _wheel(self, cx: float, y0: float, cz: float, radius: float, width: float):
        """A wheel: a circle in the object's xz plane extruded along +y from ``y0``."""
        return self.builder.extrude(
            self.builder.circle(radius=radius),
            width,
            position=(cx, y0, cz),
            **self.builder.extrude_kwargs("Y"),
        )

    # --- build ---------------------------------------------------------------------------
    def build(self) -> ifcopenshell.file:
        self._project()
        self._styles()
        self._slab()
        self._spaces()
        self._walls()
        self._doors()
        self._objects()
        self._sort_unordered_aggregates()
        self._fix_guids()
        self._header()
        return self.f

    def _project(self) -> None:
        f = self.f
        self.project = self._create("IfcProject", "project", "bimnav paper suite")
        self.project.Description = "Re-creation of the suite of rooms used in Amani & Akhavian's experiments"
        units = [
            ifcopenshell.api.unit.add_si_unit(f, unit_type="LENGTHUNIT"),
            ifcopenshell.api.unit.add_si_unit(f, unit_type="AREAUNIT"),
            ifcopenshell.api.unit.add_si_unit(f, unit_type="VOLUMEUNIT"),
            ifcopenshell.api.unit.add_si_unit(f, unit_type="PLANEANGLEUNIT"),
        ]
        ifcopenshell.api.unit.assign_unit(f, units=units)
        model = ifcopenshell.api.context.add_context(f, context_type="Model")
        self.body = ifcopenshell.api.context.add_context(
            f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model
        )
        self.site = self._create("IfcSite", "site", "SDSU campus (re-created)")
        self.building = self._create("IfcBuilding", "building", "SDSU suite (re-created)")
        self.building.Description = "Suite of rooms at San Diego State University, re-created from the paper's text"
        self.storey = self._create("IfcBuildingStorey", "storey", STOREY_NAME, Elevation=0.0)
        ifcopenshell.api.aggregate.assign_object(f, products=[self.site], relating_object=self.project)
        ifcopenshell.api.aggregate.assign_object(f, products=[self.building], relating_object=self.site)
        ifcopenshell.api.aggregate.assign_object(f, products=[self.storey], relating_object=self.building)
        for product in (self.site, self.building, self.storey):
            self._place(product, np.eye(4))

    def _styles(self) -> None:
        # Colours follow the paper's figures: yellow chair, blue robot, grey grinder.
        colours = {
            "wall": (0.85, 0.85, 0.82),
            "slab": (0.6, 0.6, 0.6),
            "door": (0.55, 0.35, 0.2),
            "space": (0.6, 0.8, 1.0),
            "chair": (0.95, 0.8, 0.1),
            "robot": (0.15, 0.35, 0.9),
            "grinder": (0.45, 0.45, 0.45),
        }
        for key, (r, g, b) in colours.items():
            style = ifcopenshell.api.style.add_style(self.f, name=f"bimnav {key}")
            ifcopenshell.api.style.add_surface_style(
                self.f,
                style=style,
                ifc_class="IfcSurfaceStyleShading",
                attributes={
                    "SurfaceColour": {"Name": None, "Red": r, "Green": g, "Blue": b},
                    "Transparency": 0.7 if key == "space" else 0.0,
                },
            )
            self.styles[key] = style

    def _contain(self, products: list) -> None:
        ifcopenshell.api.spatial.assign_container(self.f, products=products, relating_structure=self.storey)

    def _type(self, ifc_class: str, name: str, **attrs: Any):
        if name not in self.types:
            self.types[name] = self._create(ifc_class, f"type:{name}", name, **attrs)
        return self.types[name]

    def _assign_type(self, product, type_entity) -> None:
        # The type carries PredefinedType / ElementType; the API clears the occurrence's own
        # PredefinedType and ObjectType so that an element is not typed twice.
        ifcopenshell.api.type.assign_type(self.f, related_objects=[product], relating_type=type_entity)

    def _slab(self) -> None:
        slab_type = self._type("IfcSlabType", "Floor:Concrete 200mm", PredefinedType="FLOOR")
        slab = self._create("IfcSlab", "slab:floor", "Floor:Concrete 200mm:Level 1")
        slab.Description = "Floor slab under the whole suite, top at z = 0"
        self._place(slab, placement_matrix(0.0, 0.0, -0.2))
        self._body(slab, [self._box(0.0, 0.0, 0.0, 12.0, 9.0, 0.2)], "slab")
        self._assign_type(slab, slab_type)
        self._pset(slab, "Pset_SlabCommon", {"IsExternal": False, "LoadBearing": True})
        self._contain([slab])

    def _spaces(self) -> None:
        for spec in SPACES:
            x0, y0, x1, y1 = spec.rect
            space = self._create(
                "IfcSpace", f"space:{spec.key}", spec.name, LongName=spec.long_name, PredefinedType="INTERNAL"
            )
            space.CompositionType = "ELEMENT"
            self._place(space, placement_matrix(x0, y0))
            self._body(space, [self._box(0.0, 0.0, 0.0, x1 - x0, y1 - y0, WALL_HEIGHT)], "space")
            # One at a time: the API re-places the children in set order when given several.
            ifcopenshell.api.aggregate.assign_object(self.f, products=[space], relating_object=self.storey)

    def _walls(self) -> None:
        exterior = self._type("IfcWallType", EXTERIOR_WALL_TYPE, PredefinedType="SOLIDWALL")
        partition = self._type("IfcWallType", PARTITION_TYPE, PredefinedType="PARTITIONING")
        for spec in EXTERIOR_WALLS + PARTITIONS:
            type_entity = exterior if spec.exterior else partition
            wall = self._create("IfcWall", f"wall:{spec.key}", f"{type_entity.Name}:{spec.key}")
            wall.Description = spec.where
            wall.Tag = spec.key
            matrix, length, thickness = wall_frame(spec)
            self._place(wall, matrix)
            rep = ifcopenshell.api.geometry.add_wall_representation(
                self.f, context=self.body, length=length, height=WALL_HEIGHT, thickness=thickness
            )
            ifcopenshell.api.geometry.assign_representation(self.f, product=wall, representation=rep)
            ifcopenshell.api.style.assign_representation_styles(
                self.f, shape_representation=rep, styles=[self.styles["wall"]]
            )
            self._assign_type(wall, type_entity)
            self._pset(wall, "Pset_WallCommon", {"IsExternal": spec.exterior, "LoadBearing": spec.exterior})
            self._contain([wall])
            self.walls[spec.key] = wall

    def _doors(self) -> None:
        door_type = self._type(
            "IfcDoorType", DOOR_TYPE, PredefinedType="DOOR", OperationType="SINGLE_SWING_LEFT"
        )
        walls_by_key = {w.key: w for w in EXTERIOR_WALLS + PARTITIONS}
        for spec in DOORS:
            wall_spec = walls_by_key[spec.wall]
            frame, length, thickness = wall_frame(wall_spec)
            wall_start = wall_spec.rect[0] if wall_spec.along_x else wall_spec.rect[1]
            along = spec.centre - DOOR_WIDTH / 2 - wall_start
            if not 0.0 < along < length - DOOR_WIDTH:
                raise ValueError(f"door {spec.key} does not fit in wall {spec.wall}")
            matrix = frame @ placement_matrix(along, 0.0)

            opening = self._create("IfcOpeningElement", f"opening:{spec.key}", f"Opening for {spec.name}")
            opening.PredefinedType = "OPENING"
            self._place(opening, matrix)
            rep = ifcopenshell.api.geometry.add_wall_representation(
                self.f,
                context=self.body,
                length=DOOR_WIDTH,
                height=DOOR_HEIGHT,
                thickness=thickness + 0.1,
                offset=-0.05,
            )
            ifcopenshell.api.geometry.assign_representation(self.f, product=opening, representation=rep)
            self._named(
                ifcopenshell.api.feature.add_feature(self.f, feature=opening, element=self.walls[spec.wall]),
                f"voids:{spec.key}",
            )

            door = self._create(
                "IfcDoor",
                f"door:{spec.key}",
                spec.name,
                OperationType="SINGLE_SWING_LEFT",
                OverallWidth=DOOR_WIDTH,
                OverallHeight=DOOR_HEIGHT,
            )
            door.Description = f"Single flush door {spec.connects[0]} -> {spec.connects[1]}"
            door.Tag = spec.key
            self._place(door, matrix)
            door_rep = ifcopenshell.api.geometry.add_door_representation(
                self.f,
                context=self.body,
                overall_width=DOOR_WIDTH,
                overall_height=DOOR_HEIGHT,
                operation_type="SINGLE_SWING_LEFT",
                lining_properties={"LiningDepth": thickness, "LiningThickness": 0.04},
            )
            if door_rep is None:
                raise RuntimeError(f"IfcOpenShell made no representation for door {spec.key!r}")
            ifcopenshell.api.geometry.assign_representation(self.f, product=door, representation=door_rep)
            ifcopenshell.api.style.assign_representation_styles(
                self.f, shape_representation=door_rep, styles=[self.styles["door"]]
            )
            self._named(
                ifcopenshell.api.feature.add_filling(self.f, opening=opening, element=door), f"fills:{spec.key}"
            )
            self._assign_type(door, door_type)
            self._pset(
                door,
                "Pset_DoorCommon",
                {"IsExternal": wall_spec.exterior, "HandicapAccessible": True, "Reference": spec.key},
            )
            self._pset(door, "bimnav_Site", {"Status": "open", "Connects": " -> ".join(spec.connects)})
            self._contain([door])

    # --- the three scored objects --------------------------------------------------------
    def _objects(self) -> None:
        where = SCENARIO_OBJECTS[self.scenario]
        self._chair(where["chair"])
        self._robot(where["robot"])
        self._grinder(where["grinder"])

    def _chair(self, at: Placement2D) -> None:
        chair_type = self._type(
            "IfcFurnitureType", "Chair-Breuer", PredefinedType="CHAIR", AssemblyPlace="FACTORY"
        )
        self._pset(
            chair_type,
            "Pset_ManufacturerTypeInformation",
            {"Manufacturer": "Generic", "ModelLabel": "Breuer side chair", "ModelReference": "Chair-Breuer"},
        )
        chair = self._create("IfcFurniture", "object:chair", "Chair-Breuer:Chair-Breuer:1041")
        chair.Description = "Office chair, movable"
        # 0.50 (x) by 0.55 (y), seat top 0.45 m, back 0.85 m; the back is on the +y side.
        leg = 0.03
        items = [
            self._box(sx - leg / 2, sy - leg / 2, 0.0, leg, leg, 0.42) for sx in (-0.22, 0.22) for sy in (-0.23, 0.2)
        ]
        items += [
            self._box(-0.25, -0.275, 0.42, 0.50, 0.52, 0.03),  # seat
            self._box(-0.235, 0.2 - leg / 2, 0.45, leg, leg, 0.40),  # back posts
            self._box(0.205, 0.2 - leg / 2, 0.45, leg, leg, 0.40),
            self._box(-0.25, 0.245, 0.60, 0.50, 0.03, 0.25),  # back rest
        ]
        self._place(chair, placement_matrix(at.x, at.y, 0.0, at.angle))
        self._body(chair, items, "chair")
        self._assign_type(chair, chair_type)
        self._pset(chair, "bimnav_Site", {"Status": "in use", "Movable": True})
        self._contain([chair])

    def _robot(self, at: Placement2D) -> None:
        robot_type = self._type(
            "IfcBuildingElementProxyType",
            "Other Robot",
            PredefinedType="USERDEFINED",
            ElementType="Mobile Robot",
        )
        self._pset(
            robot_type,
            "Pset_ManufacturerTypeInformation",
            {"Manufacturer": "Generic", "ModelLabel": "Four-wheel autonomous mobile platform"},
        )
        robot = self._create("IfcBuildingElementProxy", "object:robot", "Mobile Robot:Other Robot:1042")
        robot.Description = "Autonomous mobile robot operating in the suite; moves unpredictably"
        # 1.10 (x) by 0.50 (y) by 0.60 m: chassis on four wheels, bumpers, a lidar mast.
        items = [self._box(-0.5, -0.19, 0.12, 1.0, 0.38, 0.28)]
        items += [self._box(sx, -0.19, 0.12, 0.05, 0.38, 0.16) for sx in (-0.55, 0.5)]
        items += [self._wheel(wx, wy, 0.12, 0.12, 0.06) for wx in (-0.36, 0.36) for wy in (-0.25, 0.19)]
        items += [self._cylinder_z(0.3, 0.0, 0.40, 0.04, 0.15), self._cylinder_z(0.3, 0.0, 0.55, 0.08, 0.05)]
        self._place(robot, placement_matrix(at.x, at.y, 0.0, at.angle))
        self._body(robot, items, "robot")
        self._assign_type(robot, robot_type)
        self._pset(robot, "bimnav_Site", {"Status": "operating", "Movable": True, "MaxSpeed": 1.5})
        self._contain([robot])

    def _grinder(self, at: Placement2D) -> None:
        grinder_type = self._type(
            "IfcBuildingElementProxyType",
            "Grinder",
            PredefinedType="USERDEFINED",
            ElementType="Concrete Floor Grinder",
        )
        self._pset(
            grinder_type,
            "Pset_ManufacturerTypeInformation",
            {"Manufacturer": "Generic", "ModelLabel": "Walk-behind planetary floor grinder, 600 mm head"},
        )
        grinder = self._create("IfcBuildingElementProxy", "object:grinder", "Concrete Floor Grinder:Grinder:1043")
        grinder.Description = "Walk-behind concrete floor grinder with rotating abrasive discs"
        # 1.20 (x) by 0.60 (y) by 1.10 m: grinding head (+x), motor, frame, rear wheels, handle (-x).
        items = [
            self._cylinder_z(0.3, 0.0, 0.0, 0.3, 0.3),  # grinding head with its skirt
            self._box(0.1, -0.2, 0.3, 0.4, 0.4, 0.4),  # motor
            self._box(-0.25, -0.2, 0.12, 0.35, 0.4, 0.2),  # frame and weight tray
            self._wheel(-0.15, -0.3, 0.1, 0.1, 0.06),
            self._wheel(-0.15, 0.24, 0.1, 0.1, 0.06),
            self._box(-0.6, -0.28, 1.04, 0.04, 0.56, 0.06),  # handle bar
        ]
        for y0 in (-0.27, 0.23):  # two slanted handle tubes up to the bar
            tube = self.builder.rectangle(size=(0.04, 0.04))
            items.append(
                self.builder.extrude(
                    tube, math.hypot(0.4, 0.74), position=(-0.2, y0, 0.3), extrusion_vector=(-0.4, 0.0, 0.74)
                )
            )
        self._place(grinder, placement_matrix(at.x, at.y, 0.0, at.angle))
        self._body(grinder, items, "grinder")
        self._assign_type(grinder, grinder_type)
        self._pset(
            grinder,
            "bimnav_Site",
            {"Status": "in use", "Movable": True, "Hazard": "rotating abrasive discs, dust, power cable"},
        )
        self._contain([grinder])

    # --- determinism ---------------------------------------------------------------------
    def _sort_unordered_aggregates(self) -> None:
        """Order every SET-typed list of entities (relationship members, units...) by step id.

        The API fills some of them from Python sets, whose order changes from run to run; a SET
        has no order in IFC, so sorting changes nothing but makes the file reproducible.
        """
        schema = ifcopenshell.ifcopenshell_wrapper.schema_by_name(self.f.schema)
        set_attributes: dict[str, list[int]] = {}
        for entity in self.f:
            ifc_class = entity.is_a()
            if ifc_class not in set_attributes:
                decl = schema.declaration_by_name(ifc_class)
                assert isinstance(decl, ifcopenshell.ifcopenshell_wrapper.entity)  # an instance's class is an entity
                attributes = decl.all_attributes()
                set_attributes[ifc_class] = [
                    i
                    for i, attribute in enumerate(attributes)
                    if getattr(attribute.type_of_attribute(), "type_of_aggregation_string", lambda: "")() == "set"
                ]
            for i in set_attributes[ifc_class]:
                members = entity[i]
                if (
                    isinstance(members, tuple)
                    and len(members) > 1
                    and all(isinstance(m, ifcopenshell.entity_instance) for m in members)
                ):
                    entity[i] = sorted(members, key=lambda m: m.id())

    def _fix_guids(self) -> None:
        """Give every rooted entity a GlobalId derived from a label instead of a random one."""
        rooted = sorted(self.f.by_type("IfcRoot"), key=lambda e: e.id())
        for entity in rooted:  # first the labelled ones: relationship labels refer to them
            if entity.id() in self.labels:
                entity.GlobalId = stable_guid(self.labels[entity.id()])
        for entity in rooted:
            if entity.id() not in self.labels:
                label = _relationship_label(entity) or f"{entity.is_a()}#{entity.id()}"
                entity.GlobalId = stable_guid(label)

    def _header(self) -> None:
        header = self.f.header
        header.file_description.description = ("ViewDefinition [DesignTransferView]",)
        header.file_name.name = f"suite_scenario{self.scenario}.ifc"
        header.file_name.time_stamp = HEADER_TIMESTAMP
        header.file_name.author = ("bimnav",)
        header.file_name.organization = ("bimnav",)
        header.file_name.preprocessor_version = "IfcOpenShell (bimnav.examples.build_suite)"
        header.file_name.originating_system = "bimnav.examples.build_suite"
        header.file_name.authorization = "none"


def _relationship_label(entity: ifcopenshell.entity_instance) -> str | None:
    """A label for a relationship / property set from what it connects (stable across scenarios)."""
    if entity.is_a("IfcRelAggregates"):
        return f"aggregates:{entity.RelatingObject.GlobalId}"
    if entity.is_a("IfcRelDefinesByType"):
        return f"type-rel:{entity.RelatingType.Name}"
    if entity.is_a("IfcRelContainedInSpatialStructure"):
        return f"contained:{entity.RelatingStructure.Name}"
    if entity.is_a("IfcRelDefinesByProperties"):
        return f"pset-rel:{entity.RelatingPropertyDefinition.Name}:{entity.RelatedObjects[0].GlobalId}"
    if entity.is_a("IfcPropertySet"):
        owners = entity.DefinesOccurrence or ()
        owner = owners[0].RelatedObjects[0] if owners else (entity.DefinesType or (None,))[0]
        if owner is not None:
            return f"pset:{entity.Name}:{owner.GlobalId}"
    return None


def build_suite(scenario: int) -> ifcopenshell.file:
    """Build the suite model for scenario 1 or 2 (objects near the route / clustered at the door).

    >>> f = build_suite(2)
    >>> len([w for w in f.by_type("IfcWall") if w.IsTypedBy[0].RelatingType.Name == PARTITION_TYPE])
    12
    """
    if scenario not in SCENARIO_OBJECTS:
        raise InputError(f"the suite has scenarios {sorted(SCENARIO_OBJECTS)}, not {scenario!r}")
    return SuiteBuilder(scenario).build()


def missions_document(models: dict[int, ifcopenshell.file]) -> dict[str, Any]:
    """The missions file content: for each scenario its file, storey, start, goal and doors."""
    out: dict[str, Any] = {
        "suite": "bimnav paper suite (SDSU suite re-created)",
        "units": "metre",
        "paper_danger_levels": PAPER_DANGER,
        "scenarios": {},
    }
    for scenario, model in models.items():
        doors = {d.Name: d.GlobalId for d in model.by_type("IfcDoor")}
        mission = MISSIONS[scenario]
        entry: dict[str, Any] = {
            "ifc": f"suite_scenario{scenario}.ifc",
            "storey": STOREY_NAME,
            "start": mission["start"],
            "goal": mission["goal"],
            "robot_radius": ROBOT_RADIUS,
            "context": mission["context"],
            "objects": {
                revit_family(e.Name): {
                    "type": e.IsTypedBy[0].RelatingType.Name,
                    "name": e.Name,
                    "global_id": e.GlobalId,
                    "ifc_class": e.is_a(),
                    "description": e.Description,
                }
                for e in model.by_type("IfcFurniture") + model.by_type("IfcBuildingElementProxy")
            },
            "doors": {
                "main": {"name": "Door A-main", "global_id": doors["Door A-main"]},
                "side": {"name": "Door A-side", "global_id": doors["Door A-side"]},
                "room_b": {"name": "Door B", "global_id": doors["Door B"]},
            },
            "paper_results": mission["paper_results"],
        }
        if scenario == 2:
            entry["expected"] = (
                "Naive A* enters Lab 101 through Door A-main; a danger-aware planner goes through "
                "Door B into Lab 102 and enters Lab 101 through Door A-side."
            )
        out["scenarios"][f"scenario{scenario}"] = entry
    return out


def write_suite(out_dir: Path) -> list[Path]:
    """Write ``suite_scenario1.ifc``, ``suite_scenario2.ifc`` and ``missions.json`` into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    models = {scenario: build_suite(scenario) for scenario in sorted(SCENARIO_OBJECTS)}
    paths = []
    for scenario, model in models.items():
        path = out_dir / f"suite_scenario{scenario}.ifc"
        model.write(str(path))
        paths.append(path)
    missions = out_dir / "missions.json"
    missions.write_text(json.dumps(missions_document(models), indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    paths.append(missions)
    return paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bimnav.examples.build_suite", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent, help="output folder")
    args = parser.parse_args(argv)
    for path in write_suite(args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
