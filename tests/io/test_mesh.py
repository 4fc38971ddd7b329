"""glTF / GLB / OBJ loading: axes, names, roles, floors, against IFC-derived reference files.

The reference meshes are written from SampleHouse4.ifc by IfcOpenShell's own glTF and OBJ
serializers (a code path independent of bimnav's loader), so the mesh scene must agree with
the IFC scene in size and in where the furniture stands.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from bimnav.errors import InputError, UnsupportedFormatError
from bimnav.floorplan.build import floorplan
from bimnav.io import load
from bimnav.io.ifc import load_ifc
from bimnav.io.mesh import load_mesh

# glTF files are y-up: world (x, y, z) is stored as (x, z, -y)
Z_UP_TO_GLTF = np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]], float)


def _export_with_ifcopenshell(ifc_path, out_path) -> None:
    import ifcopenshell
    import ifcopenshell.geom

    model = ifcopenshell.open(str(ifc_path))
    settings = ifcopenshell.geom.settings()
    settings.set("use-element-names", True)
    if out_path.suffix == ".obj":
        settings.set("use-world-coords", True)
        serializer = ifcopenshell.geom.serializers.obj(str(out_path), str(out_path.with_suffix(".mtl")), settings)
    else:
        serializer = ifcopenshell.geom.serializers.gltf(str(out_path), settings)
    serializer.setFile(model)
    serializer.setUnitNameAndMagnitude("METER", 1.0)
    serializer.writeHeader()
    iterator = ifcopenshell.geom.iterator(settings, model, 1, exclude=["IfcOpeningElement", "IfcSpace"])
    assert iterator.initialize()
    while True:
        serializer.write(iterator.get())
        if not iterator.next():
            break
    serializer.finalize()


@pytest.fixture(scope="module")
def house_files(shared_ifc, tmp_path_factory):
    folder = tmp_path_factory.mktemp("house-meshes")
    glb, obj = folder / "house.glb", folder / "house.obj"
    _export_with_ifcopenshell(shared_ifc["samplehouse"], glb)
    _export_with_ifcopenshell(shared_ifc["samplehouse"], obj)
    return {"glb": glb, "obj": obj}


@pytest.fixture(scope="module")
def house_ifc(shared_ifc):
    return load_ifc(shared_ifc["samplehouse"], progress=False)


def _bounds(scene):
    v = np.concatenate([o.mesh.vertices for o in scene.objects if o.mesh is not None])
    return v.min(axis=0), v.max(axis=0)


def _ifc_bounds_without_spaces(scene):
    v = np.concatenate([o.mesh.vertices for o in scene.objects if o.role != "space"])
    return v.min(axis=0), v.max(axis=0)


@pytest.mark.parametrize("kind, axis", [("glb", "y"), ("obj", "z")])
def test_mesh_export_matches_the_ifc_in_size(house_files, house_ifc, kind, axis):
    scene = load(house_files[kind])
    assert scene.format == "mesh" and scene.storeys == []
    assert scene.metadata["up_axis"] == axis  # glTF by its spec, IfcOpenShell's OBJ detected as z-up
    lo, hi = _bounds(scene)
    ref_lo, ref_hi = _ifc_bounds_without_spaces(house_ifc)
    assert lo == pytest.approx(ref_lo, abs=1e-3) and hi == pytest.approx(ref_hi, abs=1e-3)


def test_names_give_families_and_roles(house_files):
    scene = load(house_files["glb"])
    roles = {o.family: o.role for o in scene.objects}
    assert roles["Furniture_Piano:1370x600x1170mm"] == "obstacle"
    assert roles["Doors_IntSgl:810x2110mm"] == "door"
    assert roles["Windows_Sgl_Plain:1810x1210mm"] == "window"
    assert roles["Basic Roof:Roof_Flat-4Felt-150Ins-50Scr-150Conc-12Plr"] == "roof"  # headroom, by its underside
    assert {o.role for o in scene.objects if o.name.startswith("Floor:")} == {"slab"}
    assert scene.metadata["floor"] == "named floors"


def test_y_up_obj_is_turned_to_z_up(house_files, tmp_path):
    z_up = trimesh.load(str(house_files["obj"]), force="scene", split_groups=True, group_material=False)
    y_up = trimesh.Scene()
    for name, geometry in z_up.geometry.items():
        moved = geometry.copy()
        moved.apply_transform(Z_UP_TO_GLTF)  # what Blender's default OBJ export does
        y_up.add_geometry(moved, node_name=name, geom_name=name)
    path = tmp_path / "house_y_up.obj"
    y_up.export(str(path))
    scene = load_mesh(path)
    assert scene.metadata["up_axis"] == "y"
    lo, hi = _bounds(scene)
    ref_lo, ref_hi = _bounds(load_mesh(house_files["obj"]))
    assert lo == pytest.approx(ref_lo, abs=1e-3) and hi == pytest.approx(ref_hi, abs=1e-3)
    wrong_lo, wrong_hi = _bounds(load_mesh(path, up="z"))
    assert wrong_hi[2] - wrong_lo[2] > 8  # forcing the wrong axis stands the 8.7 m long house on its side


def test_furniture_blocks_the_same_places_as_in_the_ifc(house_files, house_ifc):
    ifc_grid = floorplan(house_ifc, storey="Ground Floor", resolution=0.05)
    mesh_grid = floorplan(load(house_files["glb"]), resolution=0.05)
    furniture = [o.id for o in house_ifc.objects if o.ifc_class == "IfcFurniture"]
    cells = np.argwhere(np.isin(ifc_grid.labels, furniture) & ~ifc_grid.walkable)
    assert len(cells) > 500
    rc = mesh_grid.world_to_cell(ifc_grid.cell_to_world(cells))
    assert mesh_grid.in_bounds(rc).all()
    blocked = ~mesh_grid.walkable[rc[:, 0], rc[:, 1]]
    assert blocked.mean() > 0.97
    names = {mesh_grid.objects[i].family for i in np.unique(mesh_grid.labels[rc[:, 0], rc[:, 1]]) if i >= 0}
    assert "Furniture_Bed_1:1525x2007x355mm-Queen" in names and "Furniture_Piano:1370x600x1170mm" in names


def _glb(path, parts: dict[str, trimesh.Trimesh]):
    scene = trimesh.Scene()
    for name, mesh in parts.items():
        mesh = mesh.copy()
        mesh.apply_transform(Z_UP_TO_GLTF)
        scene.add_geometry(mesh, node_name=name, geom_name=name)
    scene.export(str(path))
    return path


def _box(x0, y0, z0, x1, y1, z1):
    return trimesh.creation.box(extents=(x1 - x0, y1 - y0, z1 - z0), transform=trimesh.transformations.translation_matrix(
        ((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2)))


def test_floor_derived_from_lowest_horizontal_faces(tmp_path):
    path = _glb(tmp_path / "room.glb", {"Plate": _box(0, 0, 0, 5, 4, 0.1),
                                         "Table.001": _box(1, 1, 0.1, 2, 1.6, 0.85),
                                         "Cabinet": _box(3, 3, 1.5, 4, 3.5, 2.0)})
    scene = load(path)
    floor = [o for o in scene.objects if o.role == "slab"]
    assert len(floor) == 1 and floor[0].name == "floor (derived)" and scene.metadata["floor"] == "lowest horizontal faces"
    assert floor[0].footprint.area == pytest.approx(20.0, abs=1e-6) and floor[0].z_range == pytest.approx((0.1, 0.1))
    assert {o.family for o in scene.objects} >= {"Plate", "Table", "Cabinet"}
    grid = floorplan(scene, resolution=0.1)
    assert grid.metadata["floor_z"] == pytest.approx(0.1)
    table = next(o.id for o in scene.objects if o.family == "Table")
    assert not grid.walkable[tuple(grid.cell_of((1.5, 1.3)))] and grid.labels[tuple(grid.cell_of((1.5, 1.3)))] == table
    assert grid.walkable[tuple(grid.cell_of((3.5, 3.25)))]  # the wall cabinet hangs above a 1 m robot


def test_floor_falls_back_to_the_convex_hull(tmp_path):
    path = _glb(tmp_path / "chairs.glb", {"Chair": _box(0, 0, 0, 0.5, 0.5, 0.9), "Chair.001": _box(3, 2, 0, 3.5, 2.5, 0.9)})
    scene = load(path)
    assert scene.metadata["floor"] == "convex hull of the model"
    assert {o.family for o in scene.objects if o.role == "obstacle"} == {"Chair"}


def test_bad_mesh_files(tmp_path):
    with pytest.raises(InputError, match="empty"):
        load(_write(tmp_path / "empty.glb", b""))
    with pytest.raises(InputError, match="not a readable mesh"):
        load(_write(tmp_path / "junk.glb", b"glTF but not really" * 10))
    with pytest.raises(UnsupportedFormatError, match="glTF"):
        load(_write(tmp_path / "model.fbx", b"Kaydara FBX Binary"))
    with pytest.raises(InputError, match="up axis"):
        load_mesh(_glb(tmp_path / "ok.glb", {"Chair": _box(0, 0, 0, 1, 1, 1)}), up="x")


def _write(path, data: bytes):
    path.write_bytes(data)
    return path
