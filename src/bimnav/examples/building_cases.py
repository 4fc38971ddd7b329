"""Small IFC4 models, one per way a building can be misread, built with ``ifcopenshell.api``.

Each builder writes one file (metres, one or two storeys) whose true answer is known from its
construction, so tests can check the floor plan against the model itself:

* :func:`opening_without_door` — two rooms joined by a 1.3 m floor-level opening with no door,
  beside a sill-height opening (0.9 m) without a window and a window at floor level.
* :func:`stair_well` — a flight from Level 1 up to Level 2, whose Level 2 has no slab under the
  well, plus a shaft (an ``IfcOpeningElement`` in a slab) on Level 1.
* :func:`attic` — a room under a roof sloping from 0.6 m to 2.6 m, a low soffit, a duct and a
  floor finish.
* :func:`windows_room` — a room closed by walls with windows (sill 0 m and 0.9 m) and a curtain wall.
* :func:`untyped_lab` — a lab whose furniture and machines have no type objects: only names,
  ObjectType, PredefinedType and classification references say what they are.
* :func:`partition_case` — two rooms and a partition with a door, an unfilled opening (any
  sill), a window, or nothing, and optionally a slab void (for property tests).

``python -m bimnav.examples.building_cases --out DIR`` writes them all.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

#: Wall height and thickness of the case models, metres.
WALL_HEIGHT, WALL_THICKNESS = 2.5, 0.2


class CaseIfc:
    """An IFC4 project in metres with storeys and helpers for boxes, walls with openings, slabs."""

    def __init__(self, storeys: tuple[tuple[str, float], ...] = (("Level 1", 0.0),)) -> None:
        import ifcopenshell.api.aggregate
        import ifcopenshell.api.context
        import ifcopenshell.api.project
        import ifcopenshell.api.root
        import ifcopenshell.api.unit
        from ifcopenshell.util.shape_builder import ShapeBuilder

        api = ifcopenshell.api
        f = self.f = api.project.create_file(version="IFC4")
        project = api.root.create_entity(f, ifc_class="IfcProject", name="case")
        api.unit.assign_unit(f, units=[api.unit.add_si_unit(f, unit_type="LENGTHUNIT")])
        model = api.context.add_context(f, context_type="Model")
        self.body = api.context.add_context(f, context_type="Model", context_identifier="Body",
                                            target_view="MODEL_VIEW", parent=model)
        self.builder = ShapeBuilder(f)
        site = api.root.create_entity(f, ifc_class="IfcSite", name="site")
        building = api.root.create_entity(f, ifc_class="IfcBuilding", name="building")
        api.aggregate.assign_object(f, products=[site], relating_object=project)
        api.aggregate.assign_object(f, products=[building], relating_object=site)
        self._place(site, 0, 0, 0)
        self._place(building, 0, 0, 0)
        self.storeys = {}
        for name, z in storeys:
            st = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name=name)
            st.Elevation = z
            api.aggregate.assign_object(f, products=[st], relating_object=building)
            self._place(st, 0, 0, z)
            self.storeys[name] = st
        self.storey = next(iter(self.storeys))

    def _place(self, product, x: float, y: float, z: float) -> None:
        import ifcopenshell.api.geometry

        m = np.eye(4)
        m[:3, 3] = [x, y, z]
        ifcopenshell.api.geometry.edit_object_placement(self.f, product=product, matrix=m, is_si=True)

    def _body(self, product, item) -> None:
        import ifcopenshell.api.geometry

        rep = self.builder.get_representation(self.body, [item])
        ifcopenshell.api.geometry.assign_representation(self.f, product=product, representation=rep)

    def _contain(self, product, storey: str | None) -> None:
        import ifcopenshell.api.aggregate
        import ifcopenshell.api.spatial

        st = self.storeys[storey or self.storey]
        if product.is_a("IfcSpace"):
            ifcopenshell.api.aggregate.assign_object(self.f, products=[product], relating_object=st)
        elif not product.is_a("IfcOpeningElement"):
            ifcopenshell.api.spatial.assign_container(self.f, products=[product], relating_structure=st)

    def box(self, ifc_class: str, name: str | None, x0: float, y0: float, z0: float, dx: float, dy: float,
            dz: float, *, storey: str | None = None, **attrs):
        """An extruded box with its minimum corner at world (x0, y0, z0)."""
        import ifcopenshell.api.root

        product = ifcopenshell.api.root.create_entity(self.f, ifc_class=ifc_class, name=name)
        for k, v in attrs.items():
            setattr(product, k, v)
        self._place(product, x0, y0, z0)
        self._body(product, self.builder.extrude(self.builder.rectangle(size=(dx, dy)), dz))
        self._contain(product, storey)
        return product

    def solid(self, ifc_class: str, name: str | None, vertices, faces, *, storey: str | None = None, **attrs):
        """A polyhedron given by world vertices and faces (lists of vertex indices, outward)."""
        import ifcopenshell.api.root

        product = ifcopenshell.api.root.create_entity(self.f, ifc_class=ifc_class, name=name)
        for k, v in attrs.items():
            setattr(product, k, v)
        self._place(product, 0, 0, 0)
        self._body(product, self.builder.mesh([tuple(map(float, v)) for v in vertices], faces))
        self._contain(product, storey)
        return product

    def opening(self, host, x0: float, y0: float, z0: float, dx: float, dy: float, dz: float, filling=None):
        """An IfcOpeningElement box voiding ``host``, optionally filled by ``filling``."""
        import ifcopenshell.api.feature

        o = self.box("IfcOpeningElement", "Opening", x0, y0, z0, dx, dy, dz)
        o.PredefinedType = "OPENING"
        ifcopenshell.api.feature.add_feature(self.f, feature=o, element=host)
        if filling is not None:
            ifcopenshell.api.feature.add_filling(self.f, opening=o, element=filling)
        return o

    def pset(self, product, name: str, props: dict) -> None:
        import ifcopenshell.api.pset

        pset = ifcopenshell.api.pset.add_pset(self.f, product=product, name=name)
        ifcopenshell.api.pset.edit_pset(self.f, pset=pset, properties=props)

    def classify(self, product, system: str, ident: str, name: str) -> None:
        import ifcopenshell.api.classification

        found = [c for c in self.f.by_type("IfcClassification") if c.Name == system]
        source = found[0] if found else ifcopenshell.api.classification.add_classification(self.f, classification=system)
        ifcopenshell.api.classification.add_reference(self.f, products=[product], identification=ident, name=name,
                                                      classification=source)

    def room(self, name: str, x0: float, y0: float, x1: float, y1: float, z0: float = 0.0,
             storey: str | None = None):
        return self.box("IfcSpace", name, x0, y0, z0, x1 - x0, y1 - y0, WALL_HEIGHT, storey=storey)

    def walls_around(self, x0: float, y0: float, x1: float, y1: float, z0: float = 0.0, storey: str | None = None):
        """Four walls of thickness :data:`WALL_THICKNESS` outside the rectangle (south, north, west, east)."""
        t = WALL_THICKNESS
        return [self.box("IfcWall", "Wall-S", x0 - t, y0 - t, z0, x1 - x0 + 2 * t, t, WALL_HEIGHT, storey=storey),
                self.box("IfcWall", "Wall-N", x0 - t, y1, z0, x1 - x0 + 2 * t, t, WALL_HEIGHT, storey=storey),
                self.box("IfcWall", "Wall-W", x0 - t, y0, z0, t, y1 - y0, WALL_HEIGHT, storey=storey),
                self.box("IfcWall", "Wall-E", x1, y0, z0, t, y1 - y0, WALL_HEIGHT, storey=storey)]

    def write(self, path: str | Path) -> Path:
        path = Path(path)
        self.f.write(str(path))
        return path


def _wedge(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float):
    """A ramp-like solid rising from z0 at x0 to z1 at x1 (a stair flight's envelope)."""
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x1, y0, z1), (x1, y1, z1)]
    faces = [[0, 3, 2, 1], [0, 1, 4], [3, 5, 2], [1, 2, 5, 4], [0, 4, 5, 3]]
    return v, faces


def two_rooms(c: CaseIfc):
    """West room 0..4 x 0..4, east room 4.2..8.2 x 0..4, exterior walls and a partition x 4..4.2."""
    c.room("West", 0, 0, 4, 4)
    c.room("East", 4.2, 0, 8.2, 4)
    walls = c.walls_around(0, 0, 8.2, 4)
    partition = c.box("IfcWall", "Partition", 4.0, 0, 0, WALL_THICKNESS, 4.0, WALL_HEIGHT)
    return walls, partition


def opening_without_door(path: str | Path) -> Path:
    """Two rooms joined only by an unfilled 1.3 m opening at y 1.35..2.65 (bottom at the floor).

    The partition also has a 0.6 m hole with a 0.9 m sill (y 3.0..3.6, no window); the south
    wall has a window whose sill is at the floor (x 1..2).
    """
    c = CaseIfc()
    walls, partition = two_rooms(c)
    c.opening(partition, 3.9, 1.35, 0.0, 0.4, 1.3, 2.1)
    c.opening(partition, 3.9, 3.0, 0.9, 0.4, 0.6, 1.0)
    window = c.box("IfcWindow", "French window", 1.0, -0.15, 0.0, 1.0, 0.1, 2.0)
    c.opening(walls[0], 1.0, -0.3, 0.0, 1.0, 0.4, 2.0, filling=window)
    return c.write(path)


def stair_well(path: str | Path) -> Path:
    """Level 1 (0 m) with a slab, a flight x 0.5..4.5, y 0.2..1.2 up to Level 2 (3 m), and a
    shaft x 4.5..5.5, y 2.5..3.5 cut out of its slab; Level 2 has a space over the whole plan
    and no slab."""
    c = CaseIfc((("Level 1", 0.0), ("Level 2", 3.0)))
    c.room("Ground", 0, 0, 6, 4)
    c.walls_around(0, 0, 6, 4)
    slab = c.box("IfcSlab", "Floor slab", 0, 0, -0.2, 6, 4, 0.2, PredefinedType="FLOOR")
    c.opening(slab, 4.5, 2.5, -0.3, 1.0, 1.0, 0.4)
    v, faces = _wedge(0.5, 4.5, 0.2, 1.2, 0.0, 3.0)
    c.solid("IfcStairFlight", "Flight", v, faces)
    c.room("Upper", 0, 0, 6, 4, z0=3.0, storey="Level 2")
    c.walls_around(0, 0, 6, 4, z0=3.0, storey="Level 2")
    return c.write(path)


def attic(path: str | Path) -> Path:
    """A 6 x 4 m attic room; the roof's underside rises from 0.6 m at y 0 to 2.6 m at y 4
    (0.5 m per metre, 0.15 m thick); a soffit (IfcCovering CEILING) at 0.9..0.95 m over x 4..6,
    y 3..4; a duct at 0.8..1.0 m over x 0..1, y 1.5..4; a floor finish (FLOORING) 0..0.02 m."""
    c = CaseIfc()
    c.room("Attic", 0, 0, 6, 4)
    t = 0.15
    v = [(0, 0, 0.6), (6, 0, 0.6), (6, 4, 2.6), (0, 4, 2.6),
         (0, 0, 0.6 + t), (6, 0, 0.6 + t), (6, 4, 2.6 + t), (0, 4, 2.6 + t)]
    faces = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
    c.solid("IfcRoof", "Roof", v, faces)
    c.box("IfcCovering", "Soffit", 4, 3, 0.9, 2, 1, 0.05, PredefinedType="CEILING")
    c.box("IfcDuctSegment", "Duct", 0, 1.5, 0.8, 1, 2.5, 0.2)
    c.box("IfcCovering", "Parquet", 0, 0, 0.0, 6, 4, 0.02, PredefinedType="FLOORING")
    return c.write(path)


def windows_room(path: str | Path) -> Path:
    """A 4 x 3 m room and an outside terrace space 0..4 x -2.2..-0.2 south of it; the south
    wall has a floor-level window (x 0.5..1.5) and a sill window (x 2.5..3.5, sill 0.9 m);
    the east side is a curtain wall."""
    c = CaseIfc()
    c.room("Room", 0, 0, 4, 3)
    c.room("Terrace", 0, -2.2, 4, -0.2)
    t = WALL_THICKNESS
    south = c.box("IfcWall", "Wall-S", -t, -t, 0, 4 + 2 * t, t, WALL_HEIGHT)
    c.box("IfcWall", "Wall-N", -t, 3, 0, 4 + 2 * t, t, WALL_HEIGHT)
    c.box("IfcWall", "Wall-W", -t, 0, 0, t, 3, WALL_HEIGHT)
    c.box("IfcCurtainWall", "Glazing", 4, 0, 0, 0.05, 3, WALL_HEIGHT)
    low = c.box("IfcWindow", "Window low", 0.5, -0.15, 0.0, 1.0, 0.1, 2.0)
    c.opening(south, 0.5, -0.3, 0.0, 1.0, 0.4, 2.0, filling=low)
    high = c.box("IfcWindow", "Window high", 2.5, -0.15, 0.9, 1.0, 0.1, 1.2)
    c.opening(south, 2.5, -0.3, 0.9, 1.0, 0.4, 1.2, filling=high)
    return c.write(path)


#: The untyped lab: (class, name, ObjectType, PredefinedType, x, y, size) — what each family must be.
LAB_ITEMS = [
    ("IfcFurniture", "Chemical cabinet-12", None, None, 0.3, 0.3, 0.6, "Chemical cabinet"),
    ("IfcFurniture", "Chemical cabinet-13", None, None, 1.3, 0.3, 0.6, "Chemical cabinet"),
    ("IfcFurniture", "Lab bench (2)", None, None, 2.3, 0.3, 0.8, "Lab bench"),
    ("IfcFurniture", "Lab bench (3)", None, None, 3.5, 0.3, 0.8, "Lab bench"),
    ("IfcFurniture", "FH-1", "Fume hood", None, 4.7, 0.3, 0.8, "Fume hood"),
    ("IfcFurniture", None, None, "CHAIR", 0.3, 2.0, 0.5, "IfcFurniture:CHAIR"),
    ("IfcFurniture", "Stool:4711", None, None, 1.3, 2.0, 0.4, "Stool"),
    ("IfcFurniture", "M_Toilet Paper Holder:9184:9184:247606", None, None, 2.3, 2.0, 0.2, "M_Toilet Paper Holder"),
    ("IfcBuildingElementProxy", "Centrifuge 1", None, None, 0.3, 3.3, 0.6, "Centrifuge"),
    ("IfcBuildingElementProxy", "Lathe-3", None, None, 1.5, 3.3, 0.8, "Lathe"),
    ("IfcBuildingElementProxy", "Autoclave (1)", None, None, 3.0, 3.3, 0.7, "Autoclave"),
    ("IfcFurniture", "Cart", None, None, 4.3, 2.0, 0.5, "Cart"),
    ("IfcTransportElement", "Cart", None, None, 5.0, 2.0, 0.5, "Cart"),
]


def untyped_lab(path: str | Path) -> Path:
    """A 6 x 4.5 m lab whose 13 items (:data:`LAB_ITEMS`) have no type objects; the cabinets carry
    an OmniClass and a Pset_FurnitureTypeCommon, the benches a Uniclass reference."""
    c = CaseIfc()
    c.room("Lab", 0, 0, 6, 4.5)
    c.walls_around(0, 0, 6, 4.5)
    for cls, name, object_type, kind, x, y, size, _ in LAB_ITEMS:
        attrs = {}
        if object_type:
            attrs["ObjectType"] = object_type
        if kind:
            attrs["PredefinedType"] = kind
        e = c.box(cls, name, x, y, 0.0, size, size, 0.9, **attrs)
        if name and name.startswith("Chemical"):
            c.classify(e, "OmniClass", "23-21 11 13", "Laboratory casework")
            c.pset(e, "Pset_FurnitureTypeCommon", {"IsBuiltIn": True, "Style": "flammables"})
        if name and name.startswith("Lab bench"):
            c.classify(e, "Uniclass", "Pr_40_50_12", "Laboratory benches")
    return c.write(path)


def partition_case(path: str | Path, kind: str, at: float, width: float, sill: float = 0.0,
                   void: tuple[float, float, float] | None = None) -> Path:
    """:func:`two_rooms` with one thing in the partition at y ``at .. at + width``:
    ``"door"`` (a filled opening), ``"opening"`` (unfilled, bottom at ``sill``), ``"window"``
    (filled by a window, sill ``sill``) or ``"none"``; ``void`` = (x, y, size) adds a slab under
    the rooms with a square opening there."""
    c = CaseIfc()
    _, partition = two_rooms(c)
    if kind == "door":
        door = c.box("IfcDoor", "Door", 4.05, at, 0.0, 0.1, width, 2.1)
        c.opening(partition, 3.9, at, 0.0, 0.4, width, 2.1, filling=door)
    elif kind == "opening":
        c.opening(partition, 3.9, at, sill, 0.4, width, 2.1)
    elif kind == "window":
        window = c.box("IfcWindow", "Window", 4.05, at, sill, 0.1, width, 1.2)
        c.opening(partition, 3.9, at, sill, 0.4, width, 1.2, filling=window)
    if void is not None:
        slab = c.box("IfcSlab", "Slab", -0.2, -0.2, -0.2, 8.6, 4.4, 0.2, PredefinedType="FLOOR")
        x, y, size = void
        c.opening(slab, x, y, -0.3, size, size, 0.4)
    return c.write(path)


CASES = {"opening_without_door": opening_without_door, "stair_well": stair_well, "attic": attic,
         "windows_room": windows_room, "untyped_lab": untyped_lab}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="write the building-case IFC models")
    p.add_argument("--out", default=".", help="output folder")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, build in CASES.items():
        print(build(out / f"{name}.ifc"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
