"""Property-based: no input makes the parsers fail with anything but their documented error."""

from __future__ import annotations

import copy
import io
import json
import math
import tempfile
from pathlib import Path

import numpy as np
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from bimnav.errors import AssessorError, BimnavError, InputError
from bimnav.floorplan import floorplan
from bimnav.io.rosmap import load_rosmap
from bimnav.io.scene_json import parse_scene
from bimnav.scene import Scene
from bimnav.semantics import ParsedAnswer, load_manual, parse_answer

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12))
json_values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)), max_leaves=20)

VALID_SCENE = {
    "format": "bimnav-scene", "version": 1, "name": "p",
    "floor": [{"points": [[0, 0], [4, 0], [4, 3], [0, 3]]}],
    "obstacles": [{"family": "Crate", "shape": "rectangle", "center": [2, 1.5], "size": [0.5, 0.5], "danger": 0.4},
                  {"family": "Bin", "shape": "circle", "center": [1, 1], "radius": 0.2}],
    "doors": [{"name": "D", "shape": "rectangle", "center": [3.9, 1.5], "size": [0.2, 0.8], "state": "open"}],
    "missions": [{"start": [0.5, 0.5], "goal": [3.5, 2.5]}],
}


def paths_of(value, prefix=()):
    """Every (path) into a nested JSON value."""
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from paths_of(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from paths_of(v, prefix + (i,))


SCENE_PATHS = [p for p in paths_of(VALID_SCENE) if p]


def replaced(doc, path, value):
    doc = copy.deepcopy(doc)
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return doc


def check_scene(data) -> None:
    try:
        scene = parse_scene(data, source="prop.json")
    except InputError as exc:
        assert str(exc) and "\n" not in str(exc)
        return
    assert isinstance(scene, Scene)
    try:  # whatever parses must also rasterise or be refused cleanly
        grid = floorplan(scene, resolution=0.25)
    except BimnavError:
        return
    assert grid.walkable.any()


@SETTINGS
@given(json_values)
def test_parse_scene_on_any_json(data):
    check_scene(data)


@SETTINGS
@given(st.sampled_from(SCENE_PATHS), json_values)
def test_parse_scene_on_a_valid_scene_with_one_value_changed(path, value):
    check_scene(replaced(VALID_SCENE, path, value))


@SETTINGS
@given(st.sampled_from([p for p in SCENE_PATHS if isinstance(p[-1], int) or p[-1] in ("center", "size", "radius")]),
       st.floats(allow_nan=True, allow_infinity=True, width=64))
def test_parse_scene_on_odd_numbers(path, number):
    check_scene(replaced(VALID_SCENE, path, number))


# --- ROS maps --------------------------------------------------------------------------------

MAP_KEYS = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode")
map_values = st.one_of(json_values, st.sampled_from(["map.pgm", "map.png", "trinary", "scale", "raw"]),
                       st.lists(st.floats(-1e6, 1e6), min_size=0, max_size=4),
                       st.floats(min_value=-1, max_value=2))


def png_bytes(pixels: np.ndarray, mode: str) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(pixels.astype(np.uint8)).convert(mode).save(buf, format="PNG")
    return buf.getvalue()


images = st.one_of(
    st.binary(max_size=300),
    st.builds(lambda a: f"P5\n{a.shape[1]} {a.shape[0]}\n255\n".encode() + a.tobytes(),
              st.integers(1, 12).flatmap(lambda r: st.integers(1, 12).map(lambda c: (r, c))).flatmap(
                  lambda shape: st.lists(st.integers(0, 255), min_size=shape[0] * shape[1],
                                         max_size=shape[0] * shape[1]).map(
                      lambda v: np.array(v, np.uint8).reshape(shape)))),
    st.builds(png_bytes, st.just(np.array([[0, 254, 205], [254, 254, 0]])),
              st.sampled_from(["L", "RGB", "RGBA", "LA", "1"])),
)


def check_rosmap(yaml_text: str, image: bytes | None, image_name: str) -> None:
    with tempfile.TemporaryDirectory() as d:
        if image is not None:
            (Path(d) / image_name).write_bytes(image)
        p = Path(d) / "map.yaml"
        p.write_text(yaml_text, encoding="utf-8")
        try:
            scene = load_rosmap(p)
        except InputError as exc:
            assert str(exc) and "\n" not in str(exc)
            return
        grid = scene.raster
        assert grid.resolution > 0 and all(math.isfinite(v) for v in grid.origin)
        assert grid.walkable.shape == grid.labels.shape


@SETTINGS
@given(st.dictionaries(st.sampled_from(MAP_KEYS + ("extra",)), map_values, max_size=8), st.none() | images)
def test_rosmap_reader_on_random_yaml_dicts(meta, image):
    base = {"image": "map.pgm", "resolution": 0.05, "origin": [0, 0, 0]}
    try:
        text = yaml.safe_dump({**base, **meta})
    except (yaml.YAMLError, ValueError):
        return
    check_rosmap(text, image, "map.pgm")


@SETTINGS
@given(st.text(max_size=200), st.none() | images)
def test_rosmap_reader_on_random_text(text, image):
    check_rosmap(text, image, "map.pgm")


# --- the danger-answer parser and the manual file ---------------------------------------------

FAMILIES = ["Grinder", "Chair-Breuer", "Basic Wall:Interior Partition", "Other Robot"]
answers = st.one_of(
    st.text(max_size=300),
    json_values.map(json.dumps),
    st.lists(st.fixed_dictionaries({"family": st.sampled_from(FAMILIES) | st.text(max_size=10),
                                    "danger": scalars, "reason": scalars}), max_size=5).map(
        lambda items: "Here you go:\n```json\n" + json.dumps({"assessments": items}) + "\n```"),
    st.lists(st.tuples(st.sampled_from(FAMILIES), st.text(max_size=8)), max_size=4).map(
        lambda rows: "\n".join(f"{f}: Danger Level: {v}, Reasoning: because" for f, v in rows)),
)


@SETTINGS
@given(answers, st.lists(st.sampled_from(FAMILIES) | st.text(max_size=10), max_size=5))
def test_parse_answer_gives_valid_ratings_or_assessor_error(text, families):
    try:
        parsed = parse_answer(text, families)
    except AssessorError as exc:
        assert str(exc)
        return
    assert isinstance(parsed, ParsedAnswer) and parsed.ratings
    assert set(parsed.ratings) <= set(families)
    for rating in parsed.ratings.values():
        assert 0.0 <= rating.danger <= 1.0 and isinstance(rating.reason, str)


@SETTINGS
@given(st.one_of(json_values.map(lambda v: yaml.safe_dump(v)), st.text(max_size=200)))
def test_manual_danger_file_gives_valid_ratings_or_input_error(text):
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "dangers.yaml"
        p.write_text(text, encoding="utf-8")
        try:
            entries = load_manual(p)
        except InputError as exc:
            assert str(exc)
            return
    for rating in entries.values():
        assert 0.0 <= rating.danger <= 1.0
