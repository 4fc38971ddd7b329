"""Two small multi-storey IFC4 models for routes across storeys (docs/multistorey.md).

``office_lifts_ramp.ifc``
    A split-level office: "Ground Floor" (z 0.0, x 0..30, y 0..10) and "Upper Floor"
    (z 1.2, x 0..30, y 11.5..20, plus a landing x 24..30, y 10..11.5); the ground floor has a
    ramp approach x 5.5..8, y 10..11.5. They are joined by
    "Lift A" (an ``IfcTransportElement`` ELEVATOR at the west end, x 1..2.5, y 9..12.5), "Lift B"
    (an ``IfcBuildingElementProxy`` named "Aufzug Lift B" — found by its name — at the east
    end, x 27..28.5) and a ramp (``IfcRamp``, x 8..24, y 10..11.5, rising 1.2 m over 16 m:
    7.5 %, low end west).
``hospital_wing.ifc``
    Two stacked storeys, "Ground" (z 0.0) and "Ward" (z 3.5), each x 0..20, y 0..8, joined by
    "Bed Lift 1" (x 2..3.5) and "Bed Lift 2" (x 16..17.5), both ``IfcTransportElement``
    ELEVATOR on the north side (y 8..9.5), rising through both storeys. A trolley
    (``IfcFurniture``) stands in the ground corridor.

Few elements, boxes and one wedge, so they tessellate in well under a second. Rebuild with
``python -m bimnav.examples.build_multistorey [--out DIR]``; output is deterministic (GlobalIds
from labels, fixed header).
"""

from __future__ import annotations

import argparse
import uuid
from pathlib import Path

import ifcopenshell
import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.unit
import ifcopenshell.guid
import numpy as np
from ifcopenshell.util.shape_builder import ShapeBuilder

GUID_NAMESPACE = uuid.UUID("0f3c5a2e-7b9d-5c41-8e2f-1a6b4d9c3e70")
OFFICE = "office_lifts_ramp.ifc"
HOSPITAL = "hospital_wing.ifc"


class _Builder:
    def __init__(self, name: str) -> None:
        self.name = name
        self.f = ifcopenshell.api.project.create_file(version="IFC4")
        self.sb = ShapeBuilder(self.f)
        project = self._entity("IfcProject", name)
        ifcopenshell.api.unit.assign_unit(self.f, units=[ifcopenshell.api.unit.add_si_unit(self.f, unit_type="LENGTHUNIT")])
        model = ifcopenshell.api.context.add_context(self.f, context_type="Model")
        self.body = ifcopenshell.api.context.add_context(self.f, context_type="Model", context_identifier="Body",
                                                         target_view="MODEL_VIEW", parent=model)
        site = self._entity("IfcSite", "Site")
        self.building = self._entity("IfcBuilding", name)
        ifcopenshell.api.aggregate.assign_object(self.f, products=[site], relating_object=project)
        ifcopenshell.api.aggregate.assign_object(self.f, products=[self.building], relating_object=site)
        for p in (site, self.building):
            self._place(p, 0.0)
        self.storeys: dict[str, ifcopenshell.entity_instance] = {}

    def _entity(self, ifc_class: str, name: str, **attrs):
        e = ifcopenshell.api.root.create_entity(self.f, ifc_class=ifc_class, name=name)
        for k, v in attrs.items():
            setattr(e, k, v)
        return e

    def _place(self, product, z: float, x: float = 0.0, y: float = 0.0) -> None:
        m = np.eye(4)
        m[:3, 3] = (x, y, z)
        ifcopenshell.api.geometry.edit_object_placement(self.f, product=product, matrix=m, is_si=True)

    def storey(self, name: str, elevation: float) -> None:
        s = self._entity("IfcBuildingStorey", name, Elevation=elevation)
        ifcopenshell.api.aggregate.assign_object(self.f, products=[s], relating_object=self.building)
        self._place(s, elevation)
        self.storeys[name] = s

    def _body(self, product, items) -> None:
        rep = self.sb.get_representation(self.body, items)
        ifcopenshell.api.geometry.assign_representation(self.f, product=product, representation=rep)

    def box(self, ifc_class: str, name: str, storey: str, rect: tuple[float, float, float, float],
            z0: float, height: float, **attrs):
        """A box over ``rect`` (x0, y0, x1, y1) from world z ``z0``, contained in (or, a space, part of) ``storey``."""
        x0, y0, x1, y1 = rect
        e = self._entity(ifc_class, name, **attrs)
        self._place(e, z0, x0, y0)
        self._body(e, [self.sb.extrude(self.sb.rectangle(size=(x1 - x0, y1 - y0)), height)])
        self._assign(e, storey)
        return e

    def _assign(self, e, storey: str) -> None:
        if e.is_a("IfcSpace"):
            ifcopenshell.api.aggregate.assign_object(self.f, products=[e], relating_object=self.storeys[storey])
        else:
            ifcopenshell.api.spatial.assign_container(self.f, products=[e], relating_structure=self.storeys[storey])

    def wedge(self, ifc_class: str, name: str, storey: str, rect: tuple[float, float, float, float],
              z0: float, rise: float, thickness: float = 0.2, **attrs):
        """A sloped slab over ``rect`` rising ``rise`` along +x from world z ``z0`` (a ramp)."""
        x0, y0, x1, y1 = rect
        dx, dy = x1 - x0, y1 - y0
        e = self._entity(ifc_class, name, **attrs)
        self._place(e, z0, x0, y0)
        pts = [(0, 0, 0), (dx, 0, rise - thickness), (dx, dy, rise - thickness), (0, dy, 0),
               (0, 0, thickness), (dx, 0, rise), (dx, dy, rise), (0, dy, thickness)]
        faces = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
        self._body(e, [self.sb.polygonal_face_set([tuple(map(float, p)) for p in pts], faces)])
        self._assign(e, storey)
        return e

    def finish(self, filename: str) -> ifcopenshell.file:
        schema = ifcopenshell.ifcopenshell_wrapper.schema_by_name(self.f.schema)
        for entity in self.f:  # SETs filled from Python sets: sort by step id (reproducible files)
            decl = schema.declaration_by_name(entity.is_a())
            assert isinstance(decl, ifcopenshell.ifcopenshell_wrapper.entity)  # an instance's class is an entity
            attributes = decl.all_attributes()
            for i, attribute in enumerate(attributes):
                kind = getattr(attribute.type_of_attribute(), "type_of_aggregation_string", lambda: "")()
                members = entity[i]
                if kind == "set" and isinstance(members, tuple) and len(members) > 1 \
                        and all(isinstance(m, ifcopenshell.entity_instance) for m in members):
                    entity[i] = sorted(members, key=lambda m: m.id())
        for entity in sorted(self.f.by_type("IfcRoot"), key=lambda e: e.id()):  # fixed GlobalIds
            entity.GlobalId = ifcopenshell.guid.compress(
                uuid.uuid5(GUID_NAMESPACE, f"{self.name}:{entity.id()}:{entity.is_a()}").hex)
        h = self.f.header
        h.file_name.name = filename
        h.file_name.time_stamp = "2024-01-01T00:00:00"
        h.file_name.author = ("bimnav",)
        h.file_name.organization = ("bimnav",)
        h.file_name.preprocessor_version = "IfcOpenShell (bimnav.examples.build_multistorey)"
        h.file_name.originating_system = "bimnav.examples.build_multistorey"
        h.file_name.authorization = "none"
        return self.f


def build_office() -> ifcopenshell.file:
    """The split-level office with two lifts and a ramp.

    >>> f = build_office()
    >>> sorted(e.Name for e in f.by_type("IfcTransportElement")), len(f.by_type("IfcRamp"))
    (['Lift A'], 1)
    """
    b = _Builder("bimnav office (two lifts and a ramp)")
    b.storey("Ground Floor", 0.0)
    b.storey("Upper Floor", 1.2)
    b.box("IfcSpace", "G01", "Ground Floor", (0, 0, 30, 10), 0.0, 2.8, LongName="Open office")
    b.box("IfcSpace", "G02", "Ground Floor", (5.5, 10, 8, 11.5), 0.0, 2.8, LongName="Ramp approach")
    b.box("IfcSpace", "U01", "Upper Floor", (0, 11.5, 30, 20), 1.2, 2.8, LongName="Meeting area")
    b.box("IfcSpace", "U02", "Upper Floor", (24, 10, 30, 11.5), 1.2, 2.8, LongName="Ramp landing")
    b.box("IfcTransportElement", "Lift A", "Ground Floor", (1, 9, 2.5, 12.5), 0.0, 4.2, PredefinedType="ELEVATOR")
    b.box("IfcBuildingElementProxy", "Aufzug Lift B", "Ground Floor", (27, 9, 28.5, 12.5), 0.0, 4.2)
    b.wedge("IfcRamp", "Ramp", "Ground Floor", (8, 10, 24, 11.5), 0.0, 1.2, PredefinedType="STRAIGHT_RUN_RAMP")
    b.box("IfcFurniture", "Desk", "Ground Floor", (12, 3, 14, 4), 0.0, 0.75)
    return b.finish(OFFICE)


def build_hospital() -> ifcopenshell.file:
    """The hospital wing: two stacked storeys, two bed lifts.

    >>> sorted(e.Name for e in build_hospital().by_type("IfcTransportElement"))
    ['Bed Lift 1', 'Bed Lift 2']
    """
    b = _Builder("bimnav hospital wing")
    b.storey("Ground", 0.0)
    b.storey("Ward", 3.5)
    b.box("IfcSpace", "Corridor", "Ground", (0, 0, 20, 8), 0.0, 3.0, LongName="Ground corridor")
    b.box("IfcSpace", "Ward corridor", "Ward", (0, 0, 20, 8), 3.5, 3.0, LongName="Ward corridor")
    for name, x in (("Bed Lift 1", 2.0), ("Bed Lift 2", 16.0)):
        b.box("IfcTransportElement", name, "Ground", (x, 8, x + 1.5, 9.5), 0.0, 6.5, PredefinedType="ELEVATOR")
    b.box("IfcFurniture", "Trolley", "Ground", (9, 3, 10, 3.6), 0.0, 1.0)
    return b.finish(HOSPITAL)


def write_models(out_dir: Path | None = None) -> list[Path]:
    """Write both models into ``out_dir`` (default: this package's folder)."""
    out = Path(out_dir) if out_dir else Path(__file__).parent
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, build in ((OFFICE, build_office), (HOSPITAL, build_hospital)):
        build().write(str(out / name))
        paths.append(out / name)
    return paths


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="write the multi-storey example models")
    p.add_argument("--out", type=Path, default=None)
    for path in write_models(p.parse_args(argv).out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
