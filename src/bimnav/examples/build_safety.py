"""Six small IFC4 scenarios for keep-out margins, detour budgets and exposure (built with ifcopenshell.api).

``door_choice``
    A workshop whose main door is crowded by two concrete mixers; a longer side door is free.
``narrow_passage``
    A wall with one opening, a machine on each side of it: the only way is between them.
``open_hall``
    An open hall with a concrete mixer in the middle of the direct route.
``vehicle_lane``
    A site yard crossed by a lane of parked forklifts, with gaps between them.
``charging_bay``
    A corridor with a robot charging bay (a charging station and a docked robot) in a niche.
``dead_end``
    A store room at the end of a dead-end corridor, its entrance narrowed by a grinder: no
    route keeps the margin.

Every scenario has its mission (:data:`SCENARIOS`: start, goal, robot radius) and a manual
danger file (:func:`danger_file`) so tests do not depend on the rules' wording. Run
``python -m bimnav.examples.build_safety --out DIR`` to write them.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import ifcopenshell
import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.type
import ifcopenshell.api.unit
import numpy as np
from ifcopenshell.util.shape_builder import ShapeBuilder

from .build_suite import placement_matrix, stable_guid

WALL_HEIGHT = 2.7
Rect = tuple[float, float, float, float]  # x0, y0, x1, y1


@dataclass(frozen=True)
class Item:
    """An object standing on the floor: a box ``rect`` of ``height`` metres, of a type (its family)."""

    name: str
    type_name: str
    element_type: str
    rect: Rect
    height: float = 1.2
    danger: float = 0.9


@dataclass(frozen=True)
class Scenario:
    """A floor: its outline, walls, spaces, objects, and one mission."""

    name: str
    description: str
    outline: Rect
    walls: tuple[Rect, ...]
    spaces: tuple[tuple[str, Rect], ...]
    items: tuple[Item, ...]
    start: tuple[float, float]
    goal: tuple[float, float]
    robot_radius: float = 0.2
    notes: dict[str, Any] = field(default_factory=dict)


def _box_walls(x0: float, y0: float, x1: float, y1: float, t: float = 0.2) -> tuple[Rect, ...]:
    return ((x0, y0, x1, y0 + t), (x0, y1 - t, x1, y1), (x0, y0 + t, x0 + t, y1 - t), (x1 - t, y0 + t, x1, y1 - t))


def _mixer(name: str, x: float, y: float, size: float = 0.8) -> Item:
    return Item(name, "Concrete Mixer 140L", "Concrete Mixer", (x - size / 2, y - size / 2, x + size / 2, y + size / 2),
                1.3, 0.9)


SCENARIOS: dict[str, Scenario] = {s.name: s for s in (
    Scenario(
        "door_choice", "Workshop: main door crowded by two concrete mixers, a longer side door free.",
        (0, 0, 10, 6),
        (*_box_walls(0, 0, 10, 6),
         (4.0, 0.2, 4.2, 1.0), (4.0, 2.0, 4.2, 4.6), (4.0, 5.6, 4.2, 5.8)),  # main door y 1..2, side door y 4.6..5.6
        (("Store", (0.2, 0.2, 4.1, 5.8)), ("Workshop", (4.1, 0.2, 9.8, 5.8))),
        (_mixer("Mixer A", 4.75, 0.7, 0.7), _mixer("Mixer B", 4.75, 2.35, 0.7)),
        (1.2, 1.5), (8.8, 1.5),
    ),
    Scenario(
        "narrow_passage", "A wall with one 1.6 m opening and a machine on each side of it.",
        (0, 0, 10, 6),
        (*_box_walls(0, 0, 10, 6), (4.9, 0.2, 5.1, 2.2), (4.9, 3.8, 5.1, 5.8)),
        (("West bay", (0.2, 0.2, 5.0, 5.8)), ("East bay", (5.0, 0.2, 9.8, 5.8))),
        (Item("Forklift 1", "Forklift", "Forklift", (5.1, 1.4, 6.6, 2.2), 1.2, 0.9),
         Item("Forklift 2", "Forklift", "Forklift", (5.1, 3.8, 6.6, 4.6), 1.2, 0.9)),
        (1.5, 3.0), (8.5, 3.0),
    ),
    Scenario(
        "open_hall", "An open hall with a concrete mixer in the middle of the direct route.",
        (0, 0, 12, 8), _box_walls(0, 0, 12, 8), (("Hall", (0.2, 0.2, 11.8, 7.8)),),
        (_mixer("Mixer", 6.0, 4.0, 1.0),),
        (1.0, 4.0), (11.0, 4.0),
    ),
    Scenario(
        "vehicle_lane", "A site yard crossed by a lane of parked forklifts with gaps between them.",
        (0, 0, 14, 10), _box_walls(0, 0, 14, 10), (("Yard", (0.2, 0.2, 13.8, 9.8)),),
        tuple(Item(f"Forklift {i + 1}", "Forklift", "Forklift", (x, 4.4, x + 2.5, 5.6), 2.0, 0.9)
              for i, x in enumerate((0.2, 4.2, 8.2, 11.3))),
        (2.0, 1.5), (12.0, 8.5),
    ),
    Scenario(
        "charging_bay", "A corridor with a robot charging bay in a niche on one side.",
        (0, 0, 16, 4),
        ((0, 0, 16, 0.2), (0, 2.2, 6.0, 2.4), (8.0, 2.2, 16, 2.4), (6.0, 3.8, 8.0, 4.0),
         (5.8, 2.4, 6.0, 4.0), (8.0, 2.4, 8.2, 4.0), (0, 0.2, 0.2, 2.2), (15.8, 0.2, 16, 2.2)),
        (("Corridor", (0.2, 0.2, 15.8, 2.2)), ("Charging bay", (6.0, 2.1, 8.0, 3.8))),
        (Item("Charging station", "Robot Charging Station", "Charging Station", (6.5, 3.3, 7.5, 3.8), 1.0, 0.85),
         Item("Docked robot", "Other Robot", "Mobile Robot", (6.6, 2.3, 7.4, 3.2), 0.6, 0.85)),
        (1.0, 1.2), (15.0, 1.2),
    ),
    Scenario(
        "dead_end", "A store at the end of a dead-end corridor whose entrance a grinder narrows.",
        (0, 0, 12, 4),
        ((0, 0, 12, 0.2), (0, 3.8, 12, 4.0), (0, 0.2, 0.2, 3.8), (11.8, 0.2, 12, 3.8),
         (6.0, 0.2, 6.2, 1.4), (6.0, 2.6, 6.2, 3.8)),  # the store's entrance: y 1.4..2.6
        (("Corridor", (0.2, 0.2, 6.1, 3.8)), ("Store", (6.1, 0.2, 11.8, 3.8))),
        (Item("Grinder", "Grinder", "Concrete Floor Grinder", (6.2, 1.4, 7.2, 1.95), 1.1, 0.9),),
        (1.0, 2.0), (10.0, 2.0),
    ),
)}
"""The six scenarios, by name."""


def danger_file(scenario: Scenario) -> dict[str, Any]:
    """A manual danger file (as a dict) rating every family of ``scenario``: walls 0.2, the items their danger."""
    out: dict[str, Any] = {"Wall": {"danger": 0.2, "reason": "Static structure."}}
    for it in scenario.items:
        out[it.type_name] = {"danger": it.danger, "reason": f"{it.element_type}: scenario value."}
    return out


class _Builder:
    def __init__(self, sc: Scenario) -> None:
        self.sc = sc
        self.f = ifcopenshell.api.project.create_file(version="IFC4")
        self.sb = ShapeBuilder(self.f)
        self.types: dict[str, Any] = {}

    def create(self, ifc_class: str, label: str, name: str | None = None):
        e = ifcopenshell.api.root.create_entity(self.f, ifc_class=ifc_class, name=name)
        e.GlobalId = stable_guid(f"{self.sc.name}:{label}")
        return e

    def body(self, product, rect: Rect, z0: float, height: float) -> None:
        x0, y0, x1, y1 = rect
        item = self.sb.extrude(self.sb.rectangle(size=(x1 - x0, y1 - y0)), height, position=(0.0, 0.0, 0.0))
        rep = self.sb.get_representation(self.ctx, [item])
        ifcopenshell.api.geometry.assign_representation(self.f, product=product, representation=rep)
        ifcopenshell.api.geometry.edit_object_placement(self.f, product=product,
                                                        matrix=placement_matrix(x0, y0, z0), is_si=True)

    def build(self) -> ifcopenshell.file:
        f, sc = self.f, self.sc
        project = self.create("IfcProject", "project", f"bimnav safety scenario {sc.name}")
        ifcopenshell.api.unit.assign_unit(f, units=[ifcopenshell.api.unit.add_si_unit(f, unit_type="LENGTHUNIT")])
        model = ifcopenshell.api.context.add_context(f, context_type="Model")
        self.ctx = ifcopenshell.api.context.add_context(f, context_type="Model", context_identifier="Body",
                                                        target_view="MODEL_VIEW", parent=model)
        site = self.create("IfcSite", "site", "Site")
        building = self.create("IfcBuilding", "building", sc.description)
        storey = self.create("IfcBuildingStorey", "storey", "Level 1")
        storey.Elevation = 0.0
        ifcopenshell.api.aggregate.assign_object(f, products=[site], relating_object=project)
        ifcopenshell.api.aggregate.assign_object(f, products=[building], relating_object=site)
        ifcopenshell.api.aggregate.assign_object(f, products=[storey], relating_object=building)
        for p in (site, building, storey):
            ifcopenshell.api.geometry.edit_object_placement(f, product=p, matrix=np.eye(4), is_si=True)
        contained = []
        slab = self.create("IfcSlab", "slab", "Floor slab")
        slab.PredefinedType = "FLOOR"
        self.body(slab, sc.outline, -0.2, 0.2)
        contained.append(slab)
        for k, (name, rect) in enumerate(sc.spaces):
            space = self.create("IfcSpace", f"space:{k}", name)
            self.body(space, rect, 0.0, WALL_HEIGHT)
            ifcopenshell.api.aggregate.assign_object(f, products=[space], relating_object=storey)
        wall_type = self.type("IfcWallType", "Wall", None)
        for k, rect in enumerate(sc.walls):
            wall = self.create("IfcWall", f"wall:{k}", f"Wall:{k + 1}")
            self.body(wall, rect, 0.0, WALL_HEIGHT)
            ifcopenshell.api.type.assign_type(f, related_objects=[wall], relating_type=wall_type)
            contained.append(wall)
        for k, it in enumerate(sc.items):
            obj = self.create("IfcBuildingElementProxy", f"item:{k}", it.name)
            obj.Description = it.element_type
            self.body(obj, it.rect, 0.0, it.height)
            ifcopenshell.api.type.assign_type(f, related_objects=[obj],
                                              relating_type=self.type("IfcBuildingElementProxyType", it.type_name,
                                                                      it.element_type))
            contained.append(obj)
        ifcopenshell.api.spatial.assign_container(f, products=contained, relating_structure=storey)
        return f

    def type(self, ifc_class: str, name: str, element_type: str | None):
        if name not in self.types:
            t = self.create(ifc_class, f"type:{name}", name)
            if element_type is not None:
                t.ElementType = element_type
                t.PredefinedType = "USERDEFINED"
            self.types[name] = t
        return self.types[name]


def build_scenario(name: str) -> ifcopenshell.file:
    """The IFC4 model of scenario ``name`` (a key of :data:`SCENARIOS`)."""
    return _Builder(SCENARIOS[name]).build()


def write_scenarios(out_dir: str | Path) -> dict[str, tuple[Path, Path]]:
    """Write every scenario's ``NAME.ifc`` and ``NAME_dangers.yaml`` into ``out_dir``."""
    import yaml

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    for name, sc in SCENARIOS.items():
        ifc = out / f"{name}.ifc"
        build_scenario(name).write(str(ifc))
        dangers = out / f"{name}_dangers.yaml"
        dangers.write_text(yaml.safe_dump(danger_file(sc), sort_keys=True), encoding="utf-8")
        files[name] = (ifc, dangers)
    return files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Write the six safety scenarios as IFC4 files.")
    ap.add_argument("--out", default="safety-scenarios", help="output folder")
    args = ap.parse_args(argv)
    for name, (ifc, _) in write_scenarios(args.out).items():
        print(f"{name}: {ifc}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
