"""What the suite model contains: spatial structure, walls, doors, spaces and the three objects."""

from __future__ import annotations

import ifcopenshell.util.element as element_util
import ifcopenshell.util.unit as unit_util
import pytest

PARTITION = "Basic Wall:Interior Partition"
EXTERIOR = "Basic Wall:Exterior - 200mm"
DOOR_TYPE = "Single-Flush:0915 x 2134mm"
DOOR_NAMES = {"Door Entrance", "Door A-main", "Door B", "Door A-side", "Door 103", "Door 104"}
SPACE_NAMES = {"Corridor", "Lab 101", "Lab 102", "Office 103", "Storage 104"}


def type_name(entity) -> str:
    return element_util.get_type(entity).Name


def test_project_units_and_spatial_structure(scenario):
    model = scenario.model
    assert unit_util.calculate_unit_scale(model) == 1.0
    assert unit_util.get_project_unit(model, "LENGTHUNIT").Name == "METRE"
    (project,) = model.by_type("IfcProject")
    (site,) = model.by_type("IfcSite")
    (building,) = model.by_type("IfcBuilding")
    (storey,) = model.by_type("IfcBuildingStorey")
    assert project.Name == "bimnav paper suite"
    assert building.Name == "SDSU suite (re-created)"
    assert (storey.Name, storey.Elevation) == ("Level 1", 0.0)
    assert element_util.get_aggregate(site) == project
    assert element_util.get_aggregate(building) == site
    assert element_util.get_aggregate(storey) == building


def test_every_element_is_contained_in_the_storey_and_spaces_are_aggregated(scenario):
    model = scenario.model
    (storey,) = model.by_type("IfcBuildingStorey")
    elements = [e for e in model.by_type("IfcElement") if not e.is_a("IfcFeatureElement")]
    assert len(elements) == 4 + 12 + 6 + 1 + 3  # walls, doors, slab, objects
    for element in elements:
        assert element_util.get_container(element) == storey, element.Name
    spaces = model.by_type("IfcSpace")
    assert {s.Name for s in spaces} == SPACE_NAMES
    for space in spaces:
        assert element_util.get_aggregate(space) == storey
        assert element_util.get_container(space) is None


def test_twelve_interior_partitions_and_four_exterior_walls(scenario):
    walls = scenario.model.by_type("IfcWall")
    by_type = {}
    for wall in walls:
        by_type.setdefault(type_name(wall), []).append(wall)
    assert {k: len(v) for k, v in by_type.items()} == {PARTITION: 12, EXTERIOR: 4}
    assert {element_util.get_predefined_type(w) for w in by_type[PARTITION]} == {"PARTITIONING"}
    assert {element_util.get_predefined_type(w) for w in by_type[EXTERIOR]} == {"SOLIDWALL"}
    for wall in walls:
        assert element_util.get_psets(wall)["Pset_WallCommon"]["IsExternal"] is (type_name(wall) == EXTERIOR)


def test_doors_fill_openings_that_void_walls(scenario):
    doors = scenario.model.by_type("IfcDoor")
    assert {d.Name for d in doors} == DOOR_NAMES
    for door in doors:
        assert type_name(door) == DOOR_TYPE
        assert (door.OverallWidth, door.OverallHeight) == pytest.approx((0.915, 2.134))
        (fills,) = door.FillsVoids
        opening = fills.RelatingOpeningElement
        assert opening.is_a("IfcOpeningElement")
        (voids,) = opening.VoidsElements
        assert voids.RelatingBuildingElement.is_a("IfcWall")
    host = {d.Name: d.FillsVoids[0].RelatingOpeningElement.VoidsElements[0].RelatingBuildingElement for d in doors}
    assert type_name(host["Door Entrance"]) == EXTERIOR
    assert all(type_name(host[name]) == PARTITION for name in DOOR_NAMES - {"Door Entrance"})




@pytest.mark.parametrize(
    ("family", "ifc_class", "description"),
    [
        ("Chair-Breuer", "IfcFurniture", "Office chair, movable"),
        (
            "Other Robot",
            "IfcBuildingElementProxy",
            "Autonomous mobile robot operating in the suite; moves unpredictably",
        ),
        ("Grinder", "IfcBuildingElementProxy", "Walk-behind concrete floor grinder with rotating abrasive discs"),
    ],
)
def test_the_three_objects_have_families_descriptions_and_psets(scenario, family, ifc_class, description):
    found = [e for e in scenario.model.by_type(ifc_class) if type_name(e) == family]
    assert len(found) == 1
    (obj,) = found
    assert obj.Description == description
    psets = element_util.get_psets(obj)  # includes the type's property sets
    assert psets["bimnav_Site"]["Status"] in {"in use", "operating"}
    assert psets["bimnav_Site"]["Movable"] is True
    assert "Manufacturer" in psets["Pset_ManufacturerTypeInformation"]
    assert obj.Name.split(":")[1] == family  # Revit style "Family:Type:Id"
    if ifc_class == "IfcBuildingElementProxy":
        assert element_util.get_type(obj).ElementType in {"Mobile Robot", "Concrete Floor Grinder"}
    else:
        assert element_util.get_predefined_type(obj) == "CHAIR"
