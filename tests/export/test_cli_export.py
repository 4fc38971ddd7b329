"""``bimnav export`` and ``bimnav plan --export nav2`` from the command line."""

from __future__ import annotations

import json

import numpy as np
from nav2_reference import load_map

import bimnav
from bimnav._files import MANIFEST, read_manifest
from bimnav.cli import main

SCENE = {"format": "bimnav-scene", "version": 1,
         "floor": [{"points": [[0, 0], [8, 0], [8, 3], [0, 3]]}],
         "obstacles": [{"family": "Grinder", "name": "g", "description": "angle grinder", "shape": "rectangle",
                        "center": [4.0, 1.2], "size": [0.6, 0.6]}]}
NAV2_FILES = ["map.yaml", "map.pgm", "danger_mask.yaml", "danger_mask.pgm", "filter_info.yaml",
              "costmap_filters.yaml", "objects.geojson"]
MISSION_FILES = NAV2_FILES + ["path_nav2.yaml", "path_nav2.json", "waypoints.csv", "path.geojson"]


def scene_path(tmp_path):
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(SCENE))
    return p


def test_export_writes_the_nav2_set_and_uses_the_danger(tmp_path, capsys):
    model = scene_path(tmp_path)
    masks = {}
    for danger in (0.9, 0.1):
        overrides = tmp_path / f"d{danger}.yaml"
        overrides.write_text(f"Grinder: {danger}\n")
        out = tmp_path / f"out{danger}"
        assert main(["export", str(model), "--out", str(out), "--quiet", "--overrides", str(overrides)]) == 0
        # plus the hidden manifest of the set (docs/reliability.md)
        assert sorted(p.name for p in out.iterdir() if p.name != MANIFEST) == sorted(NAV2_FILES)
        assert sorted(read_manifest(out)) == sorted(NAV2_FILES)
        masks[danger] = load_map(out / "danger_mask.yaml")[1]
        feature = json.loads((out / "objects.geojson").read_text())["features"][0]
        assert feature["properties"]["family"] == "Grinder" and feature["properties"]["danger"] == danger
    grid = bimnav.floorplan(bimnav.load(model))
    near = grid.cell_of((4.0, 1.8))
    assert masks[0.9][near] > 3 * masks[0.1][near] > 0
    assert "wrote" in capsys.readouterr().out


def test_plan_export_nav2_is_reproducible_byte_for_byte(tmp_path, capsys):
    model = scene_path(tmp_path)
    outs = []
    for run in ("a", "b"):
        out = tmp_path / run
        code = main(["plan", str(model), "--start", "0.6,1.5", "--goal", "7.4,1.5", "--out", str(out), "--quiet",
                     "--reproducible", "--export", "nav2"])
        assert code == 0, capsys.readouterr().err
        outs.append(out)
    for name in MISSION_FILES + ["report.json", "path.json"]:
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), name
    path = json.loads((outs[0] / "path.json").read_text())
    msg = json.loads((outs[0] / "path_nav2.json").read_text())
    xy = [[p["pose"]["position"]["x"], p["pose"]["position"]["y"]] for p in msg["poses"]]
    assert np.allclose(xy, path["waypoints"], atol=1e-4)
    # The path goes around the grinder, and the map it is exported with agrees.
    back = bimnav.floorplan(bimnav.load(outs[0] / "map.yaml"))
    cells = back.world_to_cell(np.array(xy))
    assert back.walkable[cells[:, 0], cells[:, 1]].all()


def test_export_of_a_real_ifc_is_the_same_with_and_without_the_geometry_cache(tmp_path, shared_ifc, monkeypatch,
                                                                              capsys):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "cache"))
    model = str(shared_ifc["3rooms"])
    runs = [("fresh", ["--no-cache"]), ("store", []), ("cached", [])]
    for name, extra in runs:
        assert main(["export", model, "--out", str(tmp_path / name), "--quiet", *extra]) == 0, capsys.readouterr().err
    for name in NAV2_FILES:
        data = {(tmp_path / run / name).read_bytes() for run, _ in runs}
        assert len(data) == 1, name
