"""Broken and unsupported IFC files give one clear error, from the library and from the CLI."""

from __future__ import annotations

import zipfile

import pytest

from bimnav.cli import main
from bimnav.errors import InputError, UnsupportedFormatError
from bimnav.io import load


@pytest.fixture()
def good_bytes(shared_ifc) -> bytes:
    return shared_ifc["3rooms"].read_bytes()


def _write(tmp_path, name: str, data: bytes):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def broken_files(tmp_path, good: bytes) -> dict[str, tuple[object, type, str]]:
    """name -> (path, expected error class, words the message must contain)."""
    text = good.decode("latin-1")
    middle = len(good) // 2
    zipped = tmp_path / "model_zip.ifc"
    with zipfile.ZipFile(zipped, "w") as z:
        z.writestr("model.ifc", good)
    return {
        "missing": (tmp_path / "nope.ifc", InputError, "not found"),
        "empty": (_write(tmp_path, "empty.ifc", b""), InputError, "empty"),
        "not ifc": (_write(tmp_path, "notes.ifc", b"hello, this is a text file\n"), UnsupportedFormatError,
                    "not an IFC file"),
        "ifcxml": (_write(tmp_path, "model_xml.ifc", b'<?xml version="1.0"?><ifcXML/>'), UnsupportedFormatError,
                   "ifcXML"),
        "ifczip": (zipped, UnsupportedFormatError, "compressed"),
        "truncated": (_write(tmp_path, "truncated.ifc", good[:middle]), InputError, "truncated"),
        "corrupt": (_write(tmp_path, "corrupt.ifc", good[:middle] + b"#99999=IFCWALL(((((;\n garbage \x00\x01"
                                                         + good[middle + 50:]), InputError, "not a readable IFC"),
        "IFC2X2": (_write(tmp_path, "old.ifc", text.replace("FILE_SCHEMA(('IFC4'))", "FILE_SCHEMA(('IFC2X2_FINAL'))")
                          .encode("latin-1")), UnsupportedFormatError, "IFC2X2_FINAL"),
        "IFC4X1": (_write(tmp_path, "x1.ifc", text.replace("FILE_SCHEMA(('IFC4'))", "FILE_SCHEMA(('IFC4X1'))")
                          .encode("latin-1")), UnsupportedFormatError, "IFC4X1"),
    }


CASES = ["missing", "empty", "not ifc", "ifcxml", "ifczip", "truncated", "corrupt", "IFC2X2", "IFC4X1"]


@pytest.mark.parametrize("case", CASES)
def test_library_raises_one_clear_error(tmp_path, good_bytes, case):
    path, error, words = broken_files(tmp_path, good_bytes)[case]
    with pytest.raises(error) as info:
        load(path, progress=False)
    message = str(info.value)
    assert words in message
    assert "\n" not in message and "Traceback" not in message


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("command", ["storeys", "floorplan"])
def test_cli_exits_2_with_one_line(tmp_path, good_bytes, capsys, case, command):
    path, _, words = broken_files(tmp_path, good_bytes)[case]
    argv = [command, str(path)] + (["--out", str(tmp_path / "out"), "--quiet"] if command == "floorplan" else [])
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("bimnav: error: ") and words in err[0]
    assert not (tmp_path / "out" / "floorplan.png").exists()


def test_ifc4x3_model_written_by_ifcopenshell_is_read(tmp_path):
    """IFC4X3 is read too: a one-wall model authored with the IfcOpenShell API (in millimetres)."""
    import ifcopenshell.api as api
    import numpy as np

    f = api.run("project.create_file", version="IFC4X3_ADD2")
    project = api.run("root.create_entity", f, ifc_class="IfcProject", name="P")
    api.run("unit.assign_unit", f)  # millimetres
    model = api.run("context.add_context", f, context_type="Model")
    body = api.run("context.add_context", f, context_type="Model", context_identifier="Body",
                   target_view="MODEL_VIEW", parent=model)
    site = api.run("root.create_entity", f, ifc_class="IfcSite", name="S")
    building = api.run("root.create_entity", f, ifc_class="IfcBuilding", name="B")
    storey = api.run("root.create_entity", f, ifc_class="IfcBuildingStorey", name="Level 0")
    api.run("aggregate.assign_object", f, relating_object=project, products=[site])
    api.run("aggregate.assign_object", f, relating_object=site, products=[building])
    api.run("aggregate.assign_object", f, relating_object=building, products=[storey])
    wall = api.run("root.create_entity", f, ifc_class="IfcWall", name="W1")
    rep = api.run("geometry.add_wall_representation", f, context=body, length=4.0, height=2.5, thickness=0.2)
    api.run("geometry.assign_representation", f, product=wall, representation=rep)
    api.run("geometry.edit_object_placement", f, product=wall, matrix=np.eye(4))
    api.run("spatial.assign_container", f, relating_structure=storey, products=[wall])
    path = tmp_path / "one_wall_4x3.ifc"
    f.write(str(path))

    scene = load(path, progress=False)
    assert scene.schema == "IFC4X3"
    (obj,) = scene.objects
    assert (obj.name, obj.role, obj.storey, obj.global_id) == ("W1", "obstacle", "Level 0", wall.GlobalId)
    assert obj.mesh.vertices.max(axis=0) - obj.mesh.vertices.min(axis=0) == pytest.approx([4.0, 0.2, 2.5])
