"""Tiny IFC4 files built with ifcopenshell.api for the bad-input corpus (metres)."""

from __future__ import annotations

from pathlib import Path

import ifcopenshell
import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.unit
import numpy as np
from ifcopenshell.util.shape_builder import ShapeBuilder


class TinyIfc:
    """A project with optional site/building/storey and boxes of any class."""

    def __init__(self, storey: str | None = "Level 1") -> None:
        f = self.f = ifcopenshell.api.project.create_file(version="IFC4")
        project = ifcopenshell.api.root.create_entity(f, ifc_class="IfcProject", name="tiny")
        ifcopenshell.api.unit.assign_unit(f, units=[ifcopenshell.api.unit.add_si_unit(f, unit_type="LENGTHUNIT")])
        model = ifcopenshell.api.context.add_context(f, context_type="Model")
        self.body = ifcopenshell.api.context.add_context(f, context_type="Model", context_identifier="Body",
                                                         target_view="MODEL_VIEW", parent=model)
        self.builder = ShapeBuilder(f)
        site = ifcopenshell.api.root.create_entity(f, ifc_class="IfcSite", name="site")
        self.building = ifcopenshell.api.root.create_entity(f, ifc_class="IfcBuilding", name="building")
        ifcopenshell.api.aggregate.assign_object(f, products=[site], relating_object=project)
        ifcopenshell.api.aggregate.assign_object(f, products=[self.building], relating_object=site)
        self.container = self.building
        for product in (site, self.building):
            self._place(product, 0.0, 0.0, 0.0)
        if storey is not None:
            self.storey = ifcopenshell.api.root.create_entity(f, ifc_class="IfcBuildingStorey", name=storey)
            self.storey.Elevation = 0.0
            ifcopenshell.api.aggregate.assign_object(f, products=[self.storey], relating_object=self.building)
            self._place(self.storey, 0.0, 0.0, 0.0)
            self.container = self.storey

    def _place(self, product, x: float, y: float, z: float) -> None:
        m = np.eye(4)
        m[:3, 3] = [x, y, z]
        ifcopenshell.api.geometry.edit_object_placement(self.f, product=product, matrix=m, is_si=True)

    def box(self, ifc_class: str, name: str, x0: float, y0: float, z0: float, dx: float, dy: float, dz: float):
        """An extruded box with its minimum corner at (x0, y0, z0)."""
        f = self.f
        product = ifcopenshell.api.root.create_entity(f, ifc_class=ifc_class, name=name)
        self._place(product, x0, y0, z0)
        item = self.builder.extrude(self.builder.rectangle(size=(dx, dy)), dz)
        rep = self.builder.get_representation(self.body, [item])
        ifcopenshell.api.geometry.assign_representation(f, product=product, representation=rep)
        if ifc_class == "IfcSpace":
            ifcopenshell.api.aggregate.assign_object(f, products=[product], relating_object=self.container)
        else:
            ifcopenshell.api.spatial.assign_container(f, products=[product], relating_structure=self.container)
        return product

    def write(self, path: Path) -> Path:
        self.f.write(str(path))
        return path


def no_storeys(path: Path) -> Path:
    """A building with one wall and no storey, space or slab."""
    t = TinyIfc(storey=None)
    t.box("IfcWall", "wall", 0, 0, 0, 4.0, 0.2, 2.5)
    return t.write(path)


def no_spaces(path: Path) -> Path:
    """A storey with walls only: nothing walkable."""
    t = TinyIfc()
    t.box("IfcWall", "south", 0, 0, 0, 4.0, 0.2, 2.5)
    t.box("IfcWall", "north", 0, 3.8, 0, 4.0, 0.2, 2.5)
    return t.write(path)


def covered_space(path: Path) -> Path:
    """A 3 x 3 m space entirely filled by a 1 m high block: floor area but no walkable cell."""
    t = TinyIfc()
    t.box("IfcSpace", "room", 0, 0, 0, 3.0, 3.0, 2.5)
    t.box("IfcBuildingElementProxy", "block", -0.5, -0.5, 0, 4.0, 4.0, 1.0)
    return t.write(path)


def two_rooms_apart(path: Path) -> Path:
    """Two 3 x 3 m spaces 2 m apart with no door: a goal in the other room is unreachable."""
    t = TinyIfc()
    t.box("IfcSpace", "west", 0, 0, 0, 3.0, 3.0, 2.5)
    t.box("IfcSpace", "east", 5.0, 0, 0, 3.0, 3.0, 2.5)
    return t.write(path)
