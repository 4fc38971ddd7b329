"""Loading the real public IFC models: storeys, units, identity, roles, cache.

Expected values are checked against IfcOpenShell queries of the same files (an independent
reading) and against the facts in /work/shared/data/ifc/MANIFEST.md.
"""

from __future__ import annotations

import json
from collections import Counter

import ifcopenshell
import numpy as np
import pytest

from bimnav.errors import InputError
from bimnav.io import load
from bimnav.io.ifc import load_ifc

STOREYS = {
    "fzk": [("Erdgeschoss", 0.0), ("Dachgeschoss", 2.7)],
    "duplex": [("T/FDN", -1.25), ("Level 1", 0.0), ("Level 2", 3.1), ("Roof", 6.0)],
    "samplehouse": [("Ground Floor", 0.0), ("Roof", 2.5)],  # 2500 mm in the file
    "3rooms": [("My Storey", None)],  # Elevation unset in the file
}
SCHEMAS = {"fzk": "IFC4", "duplex": "IFC2X3", "samplehouse": "IFC4", "3rooms": "IFC4"}


@pytest.mark.parametrize("key", sorted(STOREYS))
def test_storeys_schema_and_format(scenes, key):
    scene = scenes(key)
    assert scene.format == "ifc" and scene.schema == SCHEMAS[key]
    got = [(s.name, None if s.elevation_m is None else round(s.elevation_m, 3)) for s in scene.storeys]
    assert got == STOREYS[key]
    assert all(s.global_id for s in scene.storeys)


@pytest.mark.parametrize("key", sorted(STOREYS))
def test_objects_match_the_file(scenes, shared_ifc, key):
    scene = scenes(key)
    f = ifcopenshell.open(str(shared_ifc[key]))
    ids = [o.global_id for o in scene.objects]
    assert len(ids) == len(set(ids)), "one object per element"
    assert [o.id for o in scene.objects] == list(range(len(scene.objects)))
    roles = Counter(o.role for o in scene.objects)
    # every door, window and space of these files has a body
    assert roles["door"] == len(f.by_type("IfcDoor"))
    assert roles["window"] == len(f.by_type("IfcWindow"))
    assert roles["space"] == len(f.by_type("IfcSpace"))
    by_id = {e.GlobalId: e for e in f.by_type("IfcProduct")}
    for o in scene.objects:
        element = by_id[o.global_id]
        assert o.ifc_class == element.is_a()
        assert o.name == (element.Name or "")
        assert o.mesh is not None and o.mesh.vertices.shape[1] == 3 and len(o.mesh.faces)
        assert not element.is_a("IfcSite")
        # openings are objects only when unfilled: in a slab (a void) or through a wall (a passage)
        assert not element.is_a("IfcOpeningElement") or (o.role in ("void", "opening") and not element.HasFillings)
    json.dumps([o.summary() for o in scene.objects])
    json.dumps([o.properties for o in scene.objects], allow_nan=False)


def test_roles_by_class(scenes):
    duplex = scenes("duplex")
    by_class = {}
    for o in duplex.objects:
        by_class.setdefault(o.ifc_class, set()).add(o.role)
    assert by_class["IfcCovering"] == {"covering"}  # ceilings: they block where they hang into the band
    assert by_class["IfcStairFlight"] == {"stair"}
    assert by_class["IfcDoor"] == {"door"} and by_class["IfcWindow"] == {"window"}
    assert by_class["IfcFurnishingElement"] == {"obstacle"}
    assert by_class["IfcWallStandardCase"] == {"obstacle"}
    assert all("stair" in o.tags for o in duplex.objects if o.role == "stair")
    sample = scenes("samplehouse")
    assert {o.role for o in sample.objects if o.ifc_class == "IfcRoof"} == {"roof"}
    assert {o.role for o in sample.objects if o.ifc_class == "IfcSlab"} == {"slab"}
    fzk = scenes("fzk")
    assert [o.role for o in fzk.objects if o.ifc_class == "IfcStair"] == ["stair"]
    # FZK's two pitched roof slabs are PredefinedType ROOF: not floor, but headroom
    assert sorted(o.role for o in fzk.objects if o.ifc_class == "IfcSlab") == ["roof", "roof", "slab", "slab"]
    assert [o.role for o in fzk.objects if o.ifc_class == "IfcOpeningElement"] == ["void"]  # the stair well


def test_millimetre_model_is_in_metres(scenes, shared_ifc):
    scene = scenes("samplehouse")
    assert scene.metadata["unit_scale"] == pytest.approx(0.001)
    v = np.concatenate([o.mesh.vertices for o in scene.objects])
    lo, hi = v.min(axis=0), v.max(axis=0)
    # MANIFEST: world bbox (-9.2,-2.8,-0.5) to (7.6,5.9,3.5) m
    assert lo[:2] == pytest.approx([-9.2, -2.8], abs=0.1)
    assert hi[:2] == pytest.approx([7.6, 5.9], abs=0.1)
    assert lo[2] == pytest.approx(-0.5, abs=0.1) and hi[2] == pytest.approx(3.5, abs=0.1)
    # the 810 mm interior doors come out 0.81 m wide
    doors = [o for o in scene.objects if o.role == "door" and o.name.startswith("Doors_IntSgl:810x2110mm")]
    assert len(doors) == 2
    for d in doors:
        x0, y0, x1, y1 = d.footprint.bounds
        assert max(x1 - x0, y1 - y0) == pytest.approx(0.81, abs=0.02)


def test_families_types_and_revit_names(scenes):
    duplex = scenes("duplex")
    door = next(o for o in duplex.objects if o.name == "M_Single-Flush:1250mm x 2010mm:1250mm x 2010mm:146596")
    assert door.family == "M_Single-Flush:1250mm x 2010mm"
    assert door.type_name == "1250mm x 2010mm"
    furniture = Counter(o.family for o in duplex.objects if o.ifc_class == "IfcFurnishingElement")
    cabinets = [o for o in duplex.objects if o.name.startswith("M_Base Cabinet-Double Door & 2 Drawer:1000mm:")]
    assert furniture["M_Base Cabinet-Double Door & 2 Drawer:1000mm"] == len(cabinets) > 10
    assert sum(furniture.values()) == 61
    sample = scenes("samplehouse")
    assert {o.family for o in sample.objects if o.name.startswith("Chair - Dining")} == {"Chair - Dining:Chair - Dining"}
    fzk = scenes("fzk")  # ArchiCAD: families from the type objects
    assert {o.family for o in fzk.objects if o.name.startswith("Innentuer")} == {"IFC Tür - Eine Öffnunsgrichtung"}
    rooms = scenes("3rooms")  # BlenderBIM
    proxy = next(o for o in rooms.objects if o.ifc_class == "IfcBuildingElementProxy")
    assert proxy.family == "Man Standing with Turban"
    assert proxy.storey is None  # contained directly in the IfcBuilding (MANIFEST)


def test_storey_found_through_spaces(scenes):
    duplex = scenes("duplex")
    # furniture is contained in spaces (A102, B203, ...), spaces are aggregated into storeys
    per_storey = Counter(o.storey for o in duplex.objects if o.ifc_class == "IfcFurnishingElement")
    assert per_storey == {"Level 1": 41, "Level 2": 20}
    assert Counter(o.storey for o in duplex.objects if o.role == "space") == {"Level 1": 10, "Level 2": 10, "Roof": 1}
    sample = scenes("samplehouse")
    assert {o.storey for o in sample.objects if o.ifc_class == "IfcFurniture"} == {"Ground Floor"}


def test_properties_and_descriptions(scenes):
    fzk = scenes("fzk")
    walls = [o for o in fzk.objects if o.ifc_class == "IfcWallStandardCase"]
    # the type name says the thickness (mm); the quantity set says it in metres
    for w in walls:
        assert w.properties["BaseQuantities.Width"] == pytest.approx(int(w.family.split()[-1]) / 1000)
    duplex = scenes("duplex")
    external = {o.properties.get("Pset_WallCommon.IsExternal") for o in duplex.objects
                if o.ifc_class == "IfcWallStandardCase"}
    assert external == {True, False}
    assert sorted(o.description for o in fzk.objects if o.role == "space") == sorted(
        ["Flur", "Buero", "Bad", "Schlafzimmer", "Wohnen", "Küche", "Galerie"])


def test_include_and_exclude_classes(shared_ifc):
    only = load_ifc(shared_ifc["3rooms"], progress=False, include_classes=["IfcWall", "IfcSpace"])
    assert Counter(o.ifc_class for o in only.objects) == {"IfcWall": 8, "IfcSpace": 4}
    without = load_ifc(shared_ifc["samplehouse"], progress=False, exclude_classes=["IfcFurnishingElement"])
    assert not any(o.ifc_class == "IfcFurniture" for o in without.objects)
    assert any(o.ifc_class == "IfcWall" for o in without.objects)
    with pytest.raises(InputError, match="not an IFC class"):
        load_ifc(shared_ifc["3rooms"], progress=False, include_classes=["IfcWal"])


def test_geometry_cache_skips_tessellation(shared_ifc, tmp_path, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path))
    import bimnav.io.ifc as ifc_module

    calls = []
    real = ifc_module.tessellate
    monkeypatch.setattr(ifc_module, "tessellate", lambda *a, **k: calls.append(1) or real(*a, **k))
    first = load(shared_ifc["3rooms"], progress=False)
    assert calls == [1] and not first.metadata["geometry_cached"]
    entries = list((tmp_path / "ifc").glob("*.npz"))
    assert len(entries) == 1 and not list((tmp_path / "ifc").glob("*.part"))
    second = load(shared_ifc["3rooms"], progress=False)
    assert calls == [1] and second.metadata["geometry_cached"]
    for a, b in zip(first.objects, second.objects, strict=True):
        assert a.global_id == b.global_id
        np.testing.assert_array_equal(a.mesh.vertices, b.mesh.vertices)
        np.testing.assert_array_equal(a.mesh.faces, b.mesh.faces)
    # a damaged entry is ignored and rewritten, never trusted
    entries[0].write_bytes(b"not a cache entry")
    third = load(shared_ifc["3rooms"], progress=False)
    assert calls == [1, 1] and not third.metadata["geometry_cached"]
    assert len(third.objects) == len(first.objects)
    # cache=False never reads an entry, but replaces it (issue 12: --no-cache replaces, never reads)
    for p in (tmp_path / "ifc").glob("*.npz"):
        p.write_bytes(b"damaged")
    load(shared_ifc["3rooms"], progress=False, cache=False)
    assert calls == [1, 1, 1]
    assert [p.read_bytes()[:7] for p in (tmp_path / "ifc").glob("*.npz")] == [b"BIMNAVC"]


def test_progress_messages_go_to_the_callable(shared_ifc, tmp_path, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path))
    messages = []
    load_ifc(shared_ifc["3rooms"], progress=messages.append, cache=False)
    assert messages and messages[-1].startswith("tessellating") and "100%" in messages[-1]
