"""The shipped suite files: reproducible, small, valid IFC4."""

from __future__ import annotations

import shutil

import ifcopenshell
import ifcopenshell.validate
import pytest

from bimnav.errors import InputError
from bimnav.examples import SUITE_FILES, available_examples, example_path, load_missions
from bimnav.examples.build_suite import build_suite, main, write_suite


def test_regenerating_gives_byte_identical_files(tmp_path):
    written = write_suite(tmp_path)
    assert sorted(p.name for p in written) == sorted(SUITE_FILES)
    for name in SUITE_FILES:
        assert (tmp_path / name).read_bytes() == example_path(name).read_bytes(), f"{name} differs from the shipped one"


def test_command_line_writes_into_the_given_folder(tmp_path, capsys):
    assert main(["--out", str(tmp_path / "out")]) == 0
    printed = capsys.readouterr().out.split()
    assert sorted(p.rsplit("/", 1)[-1] for p in printed) == sorted(SUITE_FILES)
    assert (tmp_path / "out" / "suite_scenario2.ifc").read_bytes() == example_path("suite_scenario2.ifc").read_bytes()


@pytest.mark.parametrize("name", SUITE_FILES)
def test_files_are_small(name):
    assert example_path(name).stat().st_size < 200_000


def test_example_lookup():
    assert set(SUITE_FILES) <= set(available_examples())
    with pytest.raises(InputError, match="no example file named 'nope.ifc'"):
        example_path("nope.ifc")
    with pytest.raises(InputError):
        build_suite(3)


def test_header_is_fixed(scenario):
    header = scenario.model.header.file_name
    assert header.time_stamp == "2024-01-01T00:00:00"
    assert header.name == scenario.mission["ifc"]
    assert header.author == ("bimnav",)


def test_schema_is_ifc4_and_validation_reports_nothing(scenario):
    assert scenario.model.schema == "IFC4"
    logger = ifcopenshell.validate.json_logger()
    ifcopenshell.validate.validate(str(scenario.path), logger, express_rules=True)
    assert logger.statements == []


def test_validator_would_catch_a_broken_copy(tmp_path):
    """The empty report above means something: the same check flags a file with a missing attribute."""
    broken = tmp_path / "broken.ifc"
    shutil.copy(example_path("suite_scenario1.ifc"), broken)
    model = ifcopenshell.open(str(broken))
    model.by_type("IfcFurnitureType")[0].AssemblyPlace = None  # mandatory in IFC4
    model.by_type("IfcDoor")[0].GlobalId = model.by_type("IfcWall")[0].GlobalId  # duplicate GlobalId
    model.write(str(broken))
    logger = ifcopenshell.validate.json_logger()
    ifcopenshell.validate.validate(str(broken), logger, express_rules=True)
    messages = " ".join(str(s.get("message")) for s in logger.statements)
    assert "not optional" in messages.lower()
    assert "GlobalId should be unique" in messages


def test_global_ids_are_unique_and_shared_between_scenarios(suite):
    one, two = suite["scenario1"].model, suite["scenario2"].model
    ids_one = [e.GlobalId for e in one.by_type("IfcRoot")]
    assert len(ids_one) == len(set(ids_one))
    # Same building in both files: every wall, door and space keeps its GlobalId.
    for ifc_class in ("IfcWall", "IfcDoor", "IfcSpace", "IfcBuildingStorey", "IfcFurniture"):
        assert {(e.Name, e.GlobalId) for e in one.by_type(ifc_class)} == {
            (e.Name, e.GlobalId) for e in two.by_type(ifc_class)
        }


def test_missions_reference_the_doors_and_objects_in_the_files(scenario):
    mission = scenario.mission
    for role, door in mission["doors"].items():
        entity = scenario.model.by_guid(door["global_id"])
        assert entity.is_a("IfcDoor") and entity.Name == door["name"], role
    assert set(mission["objects"]) == {
        "Chair-Breuer:Chair-Breuer",
        "Mobile Robot:Other Robot",
        "Concrete Floor Grinder:Grinder",
    }
    for family, obj in mission["objects"].items():
        entity = scenario.model.by_guid(obj["global_id"])
        assert entity.Name.startswith(family + ":")
        assert entity.IsTypedBy[0].RelatingType.Name == obj["type"]
        assert entity.Description == obj["description"]
    assert mission["storey"] == "Level 1"
    assert mission["robot_radius"] == pytest.approx(0.2)


def test_missions_document_carries_the_papers_danger_levels():
    from bimnav.examples import load_missions_document

    levels = {k: v["danger"] for k, v in load_missions_document()["paper_danger_levels"].items()}
    assert levels == {
        "Basic Wall:Interior Partition": 0.2,
        "Chair-Breuer:Chair-Breuer": 0.5,
        "Mobile Robot:Other Robot": 0.8,
        "Concrete Floor Grinder:Grinder": 0.9,
    }
    assert set(load_missions()) == {"scenario1", "scenario2"}
