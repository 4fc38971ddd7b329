"""The library's error contract: every mistake a BimnavError (InputError for settings and options),
frozen shared settings, guards that never crash themselves, deterministic answers."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import tiny_ifc
from badinput_corpus import FREE_PGM, MAP, SCENE

import bimnav
from bimnav.errors import InputError, MissionError, ResourceLimitError
from bimnav.grid import Grid

SHARED = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "ifc"


def model_files(tmp: Path) -> dict[str, Path]:
    (tmp / "scene.json").write_text(json.dumps(SCENE))
    (tmp / "map.pgm").write_bytes(FREE_PGM)
    (tmp / "map.yaml").write_text(json.dumps(MAP))
    (tmp / "box.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
    return {"json": tmp / "scene.json", "rosmap": tmp / "map.yaml", "obj": tmp / "box.obj",
            "ifc": tiny_ifc.two_rooms_apart(tmp / "rooms.ifc")}


@pytest.mark.parametrize("kind", ["json", "rosmap", "obj", "ifc"])
@pytest.mark.parametrize("option", ["cahce", "progres", "resolution"])
def test_unknown_load_options_raise_for_every_reader(kind, option, tmp_path):
    path = model_files(tmp_path)[kind]
    with pytest.raises(InputError, match="unknown load option"):
        bimnav.load(path, **{option: False})
    bimnav.load(path, progress=False, cache=False)  # the common options pass everywhere


@pytest.mark.parametrize("statement", [
    "plan.fields.params.k_rep = 50",
    "plan.search_params.w1 = 3.0",
    "config.robot.radius_m = 1.0",
    "config.fields.decay_m = 0.1",
    "del config.search.w2",
])
def test_shared_settings_are_frozen(statement):
    g = Grid(0.1, (0.0, 0.0), np.ones((20, 40), bool), np.full((20, 40), -1))
    names = {"plan": bimnav.plan(g, (0.5, 1.0), (3.5, 1.0), planner="mha", robot_radius=0.0),
             "config": bimnav.MissionConfig()}
    with pytest.raises(InputError, match="frozen"):
        exec(statement, {}, names)
    again = bimnav.plan(g, (0.5, 1.0), (3.5, 1.0), planner="mha", robot_radius=0.0)
    assert again.fields.params.k_rep == bimnav.FieldParams().k_rep == 1.0


@pytest.mark.parametrize("make", [
    lambda: bimnav.FieldParams(decay_m=0),
    lambda: bimnav.FieldParams(decay_m=1e-300),
    lambda: bimnav.SearchParams(w1=0.5),
    lambda: bimnav.MissionConfig(fields={"decay_m": 1e-300}),
    lambda: bimnav.MissionConfig(floor={"resolution_m": 1e-300}),
])
def test_settings_mistakes_are_input_errors_naming_the_field(make):
    with pytest.raises(InputError) as info:
        make()
    assert any(word in str(info.value) for word in ("decay", "w1", "resolution"))


@pytest.mark.parametrize("resolution", [1e-300, 1e-200, 5e-324])
def test_the_memory_guard_survives_absurd_resolutions(resolution, tmp_path):
    from bimnav.geometry.rasterize import grid_frame

    with pytest.raises(ResourceLimitError, match="MAX_CELLS"):
        grid_frame((0.0, 0.0, 10.0, 10.0), resolution)
    scene = bimnav.load(model_files(tmp_path)["json"])
    with pytest.raises(ResourceLimitError):
        bimnav.floorplan(scene, resolution=resolution)


@pytest.mark.parametrize("goal", [(1.0, 1.0), (1.01, 1.0), (1.0, 1.009)])
@pytest.mark.parametrize("planner", ["astar", "mha", "cost"])
def test_start_equal_to_goal_is_a_mission_error(goal, planner):
    g = Grid(0.05, (0.0, 0.0), np.ones((40, 80), bool), np.full((40, 80), -1))
    with pytest.raises(MissionError, match="same cell"):
        bimnav.plan(g, (1.0, 1.0), goal, planner=planner, robot_radius=0.0)


def test_one_cell_apart_is_a_valid_plan_with_finite_ratios():
    from bimnav.mission.compare import ratios
    from bimnav.report.explain import explain

    g = Grid(0.05, (0.0, 0.0), np.ones((40, 80), bool), np.full((40, 80), -1))
    base = bimnav.plan(g, (1.0, 1.0), (1.05, 1.0), planner="astar", robot_radius=0.0)
    mha = bimnav.plan(g, (1.0, 1.0), (1.05, 1.0), planner="mha", robot_radius=0.0)
    assert base.metrics["path_length_m"] == pytest.approx(0.05)
    r = ratios(mha, base)
    assert all(np.isfinite(r[k]) for k in ("length_ratio", "ado_ratio", "min_clearance_gain_m", "exposure_ratio"))
    assert np.isnan(r["hazard_clearance_gain_m"])  # no hazard on this floor: no clearance to gain
    text = explain(mha.summary(), base.summary(), [], {"start": (1.0, 1.0), "goal": (1.05, 1.0), "robot_radius_m": 0})
    assert "MHA*" in text


@pytest.mark.slow
def test_families_do_not_depend_on_the_hash_seed(tmp_path):
    model = SHARED / "duplex.ifc"
    if not model.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"shared IFC model missing: {model}")
        pytest.skip(f"shared IFC model missing (expected in ../shared beside the repo): {model}")
    outputs = []
    for seed in ("0", "1"):
        env = {**os.environ, "PYTHONHASHSEED": seed, "BIMNAV_CACHE_DIR": str(tmp_path / f"c{seed}"),
               "PYTHONPATH": os.pathsep.join(sys.path)}
        done = subprocess.run([sys.executable, "-m", "bimnav.cli", "assess", str(model), "--json"], env=env,
                              capture_output=True, text=True, timeout=600, check=False)
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    assert outputs[0] == outputs[1]
