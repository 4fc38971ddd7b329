"""The bad-input corpus: every input a user can get wrong, what the library raises, what the CLI says.

Each :class:`Case` writes its input into a temporary folder and describes the run: the model,
the command (``plan`` or ``export``) and its options. :func:`run_library` performs the same
steps through the library (load -> floorplan -> plan -> write) and :func:`cli_argv` builds the
command line.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import tiny_ifc

import bimnav
from bimnav.errors import (
    BimnavError,
    InputError,
    MissionError,
    NoPathError,
    OutputError,
    ResourceLimitError,
    StoreyError,
    UnsupportedFormatError,
)

# a real IFC that ships with the package, so the corpus runs without ../shared
REAL_IFC = Path(bimnav.__file__).parent / "examples" / "suite_scenario1.ifc"
START, GOAL = (0.5, 1.0), (5.5, 1.0)


# --- inputs ----------------------------------------------------------------------------------


def write(name: str, data: bytes | str) -> Callable[[Path], Path]:
    def make(tmp: Path) -> Path:
        p = tmp / name
        p.write_bytes(data if isinstance(data, bytes) else data.encode("utf-8"))
        return p
    return make


def ifc_header(schema: str) -> str:
    return ("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ViewDefinition [CoordinationView]'),'2;1');\n"
            "FILE_NAME('bad.ifc','2024-01-01T00:00:00',(''),(''),'','','');\n"
            f"FILE_SCHEMA(('{schema}'));\nENDSEC;\nDATA;\n")


def ifc_text(schema: str, data: str = "") -> str:
    return ifc_header(schema) + data + "ENDSEC;\nEND-ISO-10303-21;\n"


# cut in half, this model's later entities point at missing ones: a reliably unreadable file
THREE_ROOMS = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "ifc" / \
    "3rooms_Heater_AirTerminal_Table_with_SB.ifc"


def three_rooms() -> Path:
    """The shared 3rooms model (skips outside CI when ../shared is absent, fails in CI)."""
    if not THREE_ROOMS.is_file():
        import os

        import pytest

        message = f"shared IFC model missing (expected in ../shared beside the repo): {THREE_ROOMS}"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return THREE_ROOMS


def truncated_ifc(tmp: Path) -> Path:
    data = three_rooms().read_bytes()
    p = tmp / "truncated.ifc"
    p.write_bytes(data[: len(data) // 2])
    return p


def truncated_ifc_with_end(tmp: Path) -> Path:
    data = three_rooms().read_bytes()
    p = tmp / "cut.ifc"
    p.write_bytes(data[: len(data) // 2] + b"\nENDSEC;\nEND-ISO-10303-21;\n")
    return p


def built(builder: Callable[[Path], Path], name: str) -> Callable[[Path], Path]:
    return lambda tmp: builder(tmp / name)


def real_ifc(tmp: Path) -> Path:
    return REAL_IFC


SCENE: dict[str, Any] = {
    "format": "bimnav-scene", "version": 1, "name": "room",
    "floor": [{"points": [[0, 0], [6, 0], [6, 2], [0, 2]]}],
    "obstacles": [{"family": "Grinder", "shape": "rectangle", "center": [3.0, 1.0], "size": [0.4, 0.4]}],
    "doors": [{"name": "D1", "shape": "rectangle", "center": [5.9, 1.0], "size": [0.2, 0.9]}],
}


def scene(**changes: Any) -> Callable[[Path], Path]:
    """The good scene with top-level keys replaced (a value of None deletes the key)."""
    doc = json.loads(json.dumps(SCENE))
    for k, v in changes.items():
        if v is None:
            doc.pop(k, None)
        else:
            doc[k] = v
    return write("scene.json", json.dumps(doc))


def obstacle(**fields: Any) -> Callable[[Path], Path]:
    ob = {"family": "Crate", "shape": "rectangle", "center": [1.5, 1.5], "size": [0.3, 0.3], **fields}
    return scene(obstacles=[ob])


GOOD_SCENE = scene()
TWO_AREAS = scene(floor=[{"points": [[0, 0], [2, 0], [2, 2], [0, 2]]},
                         {"points": [[4, 0], [6, 0], [6, 2], [4, 2]]}], obstacles=[], doors=[])


def rosmap(meta: dict[str, Any] | str, image: bytes | None = None, image_name: str = "map.pgm"):
    def make(tmp: Path) -> Path:
        if image is not None:
            (tmp / image_name).write_bytes(image)
        p = tmp / "map.yaml"
        p.write_text(meta if isinstance(meta, str) else json.dumps(meta))  # JSON is YAML
        return p
    return make


def pgm(pixels: np.ndarray) -> bytes:
    rows, cols = pixels.shape
    return f"P5\n{cols} {rows}\n255\n".encode() + pixels.astype(np.uint8).tobytes()


FREE_PGM = pgm(np.full((40, 120), 254))
OCCUPIED_PGM = pgm(np.zeros((40, 120)))
MAP = {"image": "map.pgm", "resolution": 0.05, "origin": [0.0, 0.0, 0.0], "negate": 0,
       "occupied_thresh": 0.65, "free_thresh": 0.196, "mode": "trinary"}


def map_with(**changes: Any) -> Callable[[Path], Path]:
    meta = {**MAP, **changes}
    return rosmap({k: v for k, v in meta.items() if v is not None}, FREE_PGM)


def manual(text: str) -> Callable[[Path], Path]:
    return write("dangers.yaml", text)


# --- the corpus ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    """One bad input: how to make it, the run, and the error expected (class and message fragment).

    ``options`` keys: storey, resolution, start, goal, robot_radius, door ({name: state}),
    robot_height, floor_clearance, field ({FieldParams field: value}), manual / overrides (danger
    file makers), assessor, out (callable tmp -> output folder), min_speed_percent, config and
    context_file (file makers), previous (True: ``out`` holds a complete set from a good run
    first, which must be left byte for byte).
    ``lib_exc`` is the library's exception when it differs from the CLI's (pydantic models).
    """

    id: str
    model: Callable[[Path], Path]
    exc: type[BimnavError]
    fragment: str
    options: dict[str, Any] = field(default_factory=dict)
    command: str = "plan"
    lib_exc: type[Exception] | None = None


def out_under_file(tmp: Path) -> Path:
    (tmp / "afile").write_text("not a folder")
    return tmp / "afile" / "out"


def out_is_file(tmp: Path) -> Path:
    (tmp / "out.txt").write_text("not a folder")
    return tmp / "out.txt"


def out_with_folder_named(name: str) -> Callable[[Path], Path]:
    def make(tmp: Path) -> Path:
        (tmp / "out" / name).mkdir(parents=True, exist_ok=True)
        return tmp / "out"
    return make


CASES: list[Case] = [
    # files and formats
    Case("missing-file", lambda tmp: tmp / "nowhere.ifc", InputError, "file not found"),
    Case("folder-as-model", lambda tmp: tmp, InputError, "is a folder"),
    Case("unknown-suffix", write("model.fbx", b"Kaydara FBX Binary  \x00"), UnsupportedFormatError,
         "unsupported file type"),
    Case("ifc-empty", write("empty.ifc", b""), InputError, "is empty"),
    Case("ifc-random-bytes", write("random.ifc", np.random.default_rng(0).bytes(4096)), UnsupportedFormatError,
         "not an ifc file"),
    Case("ifc-plain-text", write("notes.ifc", "these are my notes, not a model\n"), UnsupportedFormatError,
         "not an ifc file"),
    Case("ifc-zip", write("model.ifc", b"PK\x03\x04" + bytes(200)), UnsupportedFormatError, "compressed"),
    Case("ifc-xml", write("model.ifc", '<?xml version="1.0"?><ifcXML/>'), UnsupportedFormatError, "xml"),
    Case("ifc-utf16", write("model.ifc", ifc_text("IFC4").encode("utf-16")), UnsupportedFormatError, "not an ifc file"),
    Case("ifc-no-schema", write("model.ifc", "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"),
         InputError, "no file_schema"),
    Case("ifc-truncated-half", truncated_ifc, InputError, "truncated"),
    Case("ifc-truncated-with-end", truncated_ifc_with_end, InputError, "not a readable ifc"),
    Case("ifc-schema-ifc2x2", write("old.ifc", ifc_text("IFC2X2_FINAL")), UnsupportedFormatError, "ifc2x2"),
    Case("ifc-schema-ifc4x1", write("x1.ifc", ifc_text("IFC4X1")), UnsupportedFormatError, "ifc4x1"),
    Case("ifc-schema-unknown", write("x.ifc", ifc_text("IFC9")), UnsupportedFormatError, "ifc9"),
    Case("ifc4x3-header-only", write("road.ifc", ifc_text("IFC4X3_ADD2")), StoreyError, "no walkable area"),
    Case("ifc-garbage-entities", write("junk.ifc", ifc_text("IFC4", "#1=IFCWALL('abc',$,(((;\n#2=IFCPROJECT(#99);\n")),
         StoreyError, "no walkable area"),
    Case("ifc-no-storeys", built(tiny_ifc.no_storeys, "nostorey.ifc"), StoreyError, "no walkable area"),
    Case("ifc-no-spaces", built(tiny_ifc.no_spaces, "nospace.ifc"), StoreyError, "no walkable area"),
    Case("ifc-no-walkable-cell", built(tiny_ifc.covered_space, "covered.ifc"), StoreyError, "no walkable cell"),
    Case("ifc-unknown-storey", real_ifc, StoreyError, "no storey named", {"storey": "Level 99"}),
    Case("ifc-unknown-storey-elevation", real_ifc, StoreyError, "no storey at elevation", {"storey": "42.5"}),
    Case("ifc-unreachable-goal", built(tiny_ifc.two_rooms_apart, "apart.ifc"), NoPathError, "cannot be reached",
         {"start": (1.5, 1.5), "goal": (6.5, 1.5)}),
    Case("ifc-resolution-too-fine", real_ifc, ResourceLimitError, "more memory", {"resolution": 0.0001}),
    # JSON scenes
    Case("json-empty", write("scene.json", ""), InputError, "is empty"),
    Case("json-syntax", write("scene.json", '{"format": "bimnav-scene", "floor": [}'), InputError, "not valid json"),
    Case("json-not-utf8", write("scene.json", b'{"name": "\xff\xfe"}'), InputError, "not utf-8"),
    Case("json-top-level-list", write("scene.json", "[1, 2, 3]"), InputError, "invalid scene"),
    Case("json-missing-floor", scene(floor=None), InputError, "floor"),
    Case("json-empty-floor", scene(floor=[]), InputError, "floor"),
    Case("json-wrong-format", scene(format="revit"), InputError, "format"),
    Case("json-unknown-field", scene(colour="blue"), InputError, "colour"),
    Case("json-floor-two-points", scene(floor=[{"points": [[0, 0], [1, 1]]}]), InputError, "floor"),
    Case("json-wrong-type-center", obstacle(center="middle"), InputError, "center"),
    Case("json-wrong-type-size", obstacle(size=[0.3, "wide"]), InputError, "size"),
    Case("json-missing-family", scene(obstacles=[{"shape": "circle", "center": [1, 1], "radius": 0.2}]),
         InputError, "family"),
    Case("json-nan-coordinate", write("scene.json", json.dumps(SCENE).replace("[3.0, 1.0]", "[NaN, 1.0]")),
         InputError, "nan"),
    Case("json-infinite-coordinate", write("scene.json", json.dumps(SCENE).replace("[3.0, 1.0]", "[Infinity, 1.0]")),
         InputError, "infinity"),
    Case("json-huge-coordinate", obstacle(center=[1e300, 1.0]), InputError, "center"),
    Case("json-floor-too-big-for-memory", scene(floor=[{"points": [[0, 0], [90000, 0], [90000, 2], [0, 2]]}],
                                                obstacles=[], doors=[]), ResourceLimitError, "more memory"),
    Case("json-self-intersecting", scene(floor=[{"points": [[0, 0], [6, 2], [6, 0], [0, 2]]}]), InputError,
         "self-intersecting"),
    Case("json-negative-size", obstacle(size=[-1, 0.3]), InputError, "size"),
    Case("json-zero-radius", obstacle(shape="circle", radius=0, size=None), InputError, "radius"),
    Case("json-danger-out-of-range", obstacle(danger=1.5), InputError, "danger"),
    Case("json-danger-not-number", obstacle(danger="very"), InputError, "danger"),
    Case("json-z-reversed", obstacle(z=[2.0, 0.5]), InputError, "z"),
    Case("json-bad-door-state", scene(doors=[{"name": "D1", "shape": "rectangle", "center": [5.9, 1.0],
                                              "size": [0.2, 0.9], "state": "ajar"}]), InputError, "state"),
    # ROS maps
    Case("map-missing-image", rosmap(MAP), InputError, "missing image"),
    Case("map-zero-resolution", map_with(resolution=0), InputError, "resolution"),
    Case("map-negative-resolution", map_with(resolution=-0.05), InputError, "resolution"),
    Case("map-text-resolution", map_with(resolution="fine"), InputError, "resolution"),
    Case("map-missing-origin", map_with(origin=None), InputError, "origin"),
    Case("map-nan-origin", rosmap("image: map.pgm\nresolution: 0.05\norigin: [.nan, 0, 0]\n", FREE_PGM),
         InputError, "origin"),
    Case("map-rotated-origin", map_with(origin=[0.0, 0.0, 0.5]), UnsupportedFormatError, "rotated"),
    Case("map-bad-mode", map_with(mode="colour"), InputError, "mode"),
    Case("map-yaml-list", rosmap("- image\n- resolution\n", FREE_PGM), InputError, "not a ros map"),
    Case("map-yaml-syntax", rosmap("image: [map.pgm\nresolution: 0.05\n", FREE_PGM), InputError, "yaml"),
    Case("map-image-garbage", rosmap(MAP, b"this is not an image at all" * 10), InputError, "cannot read map image"),
    Case("map-all-occupied", rosmap(MAP, OCCUPIED_PGM), StoreyError, "walkable"),
    # options and missions
    Case("resolution-zero", GOOD_SCENE, InputError, "resolution", {"resolution": 0.0}),
    Case("resolution-negative", GOOD_SCENE, InputError, "resolution", {"resolution": -0.05}),
    Case("resolution-nan", GOOD_SCENE, InputError, "resolution", {"resolution": float("nan")}),
    Case("height-band-inverted", GOOD_SCENE, InputError, "height", {"robot_height": 0.02, "floor_clearance": 0.05}),
    Case("door-typo", GOOD_SCENE, InputError, "no door matches", {"door": {"D9": "closed"}}),
    Case("start-off-map", GOOD_SCENE, MissionError, "off the map", {"start": (-20.0, 1.0)}),
    Case("goal-off-map", GOOD_SCENE, MissionError, "off the map", {"goal": (5.5, 300.0)}),
    Case("goal-inside-obstacle", GOOD_SCENE, MissionError, "inside 'grinder'", {"goal": (3.0, 1.0)}),
    Case("start-too-close-to-obstacle", GOOD_SCENE, MissionError, "closer to an obstacle",
         {"start": (2.6, 1.0), "robot_radius": 0.3}),
    Case("start-not-finite", GOOD_SCENE, MissionError, "not a finite point", {"start": (float("nan"), 1.0)}),
    Case("goal-unreachable", TWO_AREAS, NoPathError, "cannot be reached", {"start": (1.0, 1.0), "goal": (5.0, 1.0)}),
    Case("closed-door-blocks-the-way", scene(floor=[{"points": [[0, 0], [6, 0], [6, 2], [0, 2]]}],
                                             obstacles=[{"family": "Wall", "shape": "rectangle", "center": [3.0, 0.55],
                                                         "size": [0.2, 1.1]},
                                                        {"family": "Wall", "shape": "rectangle", "center": [3.0, 1.95],
                                                         "size": [0.2, 0.1]}],
                                             doors=[{"name": "D1", "shape": "rectangle", "center": [3.0, 1.5],
                                                     "size": [0.2, 0.8]}]),
         NoPathError, "cannot be reached", {"door": {"D1": "closed"}, "robot_radius": 0.1}),
    Case("robot-radius-negative", GOOD_SCENE, InputError, "robot radius", {"robot_radius": -0.2}),
    Case("robot-radius-huge", GOOD_SCENE, InputError, "robot radius", {"robot_radius": 50.0}),
    Case("field-decay-zero", GOOD_SCENE, InputError, "decay", {"field": {"decay_m": 0.0}}),
    Case("field-default-danger-out-of-range", GOOD_SCENE, InputError, "default_danger",
         {"field": {"default_danger": 2.0}}),
    Case("field-k-rep-negative", GOOD_SCENE, InputError, "k_rep", {"field": {"k_rep": -1.0}}),
    Case("field-detour-weight-negative", GOOD_SCENE, InputError, "detour_weight", {"field": {"detour_weight": -0.5}}),
    # danger overrides (manual file)
    Case("manual-danger-too-high", GOOD_SCENE, InputError, "outside [0, 1]", {"manual": manual("Grinder: 1.5\n")}),
    Case("manual-danger-negative", GOOD_SCENE, InputError, "outside [0, 1]", {"manual": manual("Grinder: -0.1\n")}),
    Case("manual-danger-nan", GOOD_SCENE, InputError, "outside [0, 1]", {"manual": manual("Grinder: .nan\n")}),
    Case("manual-danger-text", GOOD_SCENE, InputError, "not a number", {"manual": manual("Grinder: high\n")}),
    Case("manual-danger-missing-value", GOOD_SCENE, InputError, "no 'danger'",
         {"manual": manual("Grinder: {reason: sharp}\n")}),
    Case("manual-not-yaml", GOOD_SCENE, InputError, "not valid yaml", {"manual": manual("Grinder: [0.5\n")}),
    Case("manual-scalar", GOOD_SCENE, InputError, "holds no family ratings", {"manual": manual("0.5\n")}),
    Case("manual-missing-file", GOOD_SCENE, InputError, "cannot read the manual danger file",
         {"manual": lambda tmp: tmp / "no-such-dangers.yaml"}),
    Case("manual-without-file", GOOD_SCENE, InputError, "needs a danger file", {"assessor": "manual"}),
    Case("overrides-danger-too-high", GOOD_SCENE, InputError, "outside [0, 1]",
         {"overrides": manual("Grinder: 7\n")}),
    Case("overrides-danger-text", GOOD_SCENE, InputError, "not a number",
         {"overrides": manual("- {family: Grinder, danger: lots}\n")}),
    Case("overrides-list-without-family", GOOD_SCENE, InputError, "has no 'family'",
         {"overrides": manual("- {danger: 0.3}\n")}),
    # outputs
    Case("out-under-a-file", GOOD_SCENE, OutputError, "cannot create output folder", {"out": out_under_file}),
    Case("out-is-a-file", GOOD_SCENE, OutputError, "output folder", {"out": out_is_file}),
    Case("out-report-is-a-folder", GOOD_SCENE, OutputError, "report.json",
         {"out": out_with_folder_named("report.json")}),
    Case("export-out-under-a-file", GOOD_SCENE, OutputError, "cannot create output folder",
         {"out": out_under_file}, command="export"),
    Case("export-map-yaml-is-a-folder", GOOD_SCENE, OutputError, "map.yaml",
         {"out": out_with_folder_named("map.yaml")}, command="export"),
    Case("export-min-speed-zero", GOOD_SCENE, InputError, "minimum speed", {"min_speed_percent": 0.0},
         command="export"),
    Case("export-bad-model", write("empty.ifc", b""), InputError, "is empty", command="export"),
    Case("export-unknown-storey", real_ifc, StoreyError, "no storey named", {"storey": "Roof"}, command="export"),
]



# --- hostile cases (issue 12) ---------------------------------------------------------------


def link_to(target: str, name: str) -> Callable[[Path], Path]:
    """A file named ``name`` that is really ``target`` (a device such as /dev/zero)."""
    def make(tmp: Path) -> Path:
        p = tmp / name
        if not p.is_symlink():
            p.symlink_to(target)
        return p
    return make


def fifo(name: str) -> Callable[[Path], Path]:
    """A named pipe nobody writes to: reading it would hang forever."""
    def make(tmp: Path) -> Path:
        import os

        p = tmp / name
        if not p.exists():
            os.mkfifo(p)
        return p
    return make


def sparse(name: str, size: int) -> Callable[[Path], Path]:
    """A file of ``size`` bytes that takes no disk space."""
    def make(tmp: Path) -> Path:
        p = tmp / name
        with open(p, "wb") as fh:
            fh.truncate(size)
        return p
    return make


def nested_json(depth: int) -> str:
    return "[" * depth + "]" * depth


BILLION_LAUGHS = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(8))
DEEP_YAML = "[" * 100_000 + "]" * 100_000 + "\n"
NOT_UTF8_YAML = b"Grinder: 0.5  # \xff\xfe latin-1 \xe9\n"


def rosmap_parts(meta: dict[str, Any] | None = None, image: Callable[[Path], Path] | None = None,
                 yaml_maker: Callable[[Path], Path] | None = None) -> Callable[[Path], Path]:
    """A ROS map whose image (or YAML) comes from a maker (a device, a FIFO, a huge header)."""
    def make(tmp: Path) -> Path:
        if yaml_maker is not None:
            return yaml_maker(tmp)
        img = image(tmp) if image is not None else None
        p = tmp / "map.yaml"
        p.write_text(json.dumps({**MAP, **(meta or {}), **({"image": img.name} if img is not None else {})}))
        return p
    return make


def pgm_header(cols: int, rows: int) -> Callable[[Path], Path]:
    """A PGM that claims ``cols x rows`` pixels (the decoder refuses or fails before reading them)."""
    return write("big.pgm", f"P5\n{cols} {rows}\n255\n".encode() + bytes(64))


def wall_map(occupied_thresh: float, free_thresh: float, wall_value: int, free_value: int = 254,
             **meta: Any) -> Callable[[Path], Path]:
    """A free map cut in two by a wall of pixel value ``wall_value``: start left, goal right.

    The wall is occupied for map_server (it tests ``occupied_thresh < p`` first) and was read
    as free when ``p < free_thresh`` was tested first.
    """
    pixels = np.full((40, 120), free_value)
    pixels[:, 58:62] = wall_value
    return rosmap({**MAP, "occupied_thresh": occupied_thresh, "free_thresh": free_thresh, **meta}, pgm(pixels))


def config_file(text: str | bytes, name: str = "mission.yaml") -> Callable[[Path], Path]:
    return write(name, text)


def out_with_folder(name: str, previous: bool = False) -> Callable[[Path], Path]:
    """``out`` where ``name`` is a folder (so that file cannot be put in place at the end)."""
    def make(tmp: Path) -> Path:
        (tmp / "out" / name).mkdir(parents=True, exist_ok=True)
        return tmp / "out"
    return make


ON_MAP = {"start": (0.5, 1.0), "goal": (5.5, 1.0)}
TWO_PLACES = {"robot_radius": 0.1}
DEV_ZERO = "/dev/zero"

HOSTILE: list[Case] = [
    # files that are not files: devices, FIFOs, sizes, depth, aliases, encodings
    Case("json-dev-zero", link_to(DEV_ZERO, "zero.json"), InputError, "character device"),
    Case("json-dev-null", link_to("/dev/null", "null.json"), InputError, "character device"),
    Case("json-fifo", fifo("pipe.json"), InputError, "fifo"),
    Case("json-huge-sparse", sparse("huge.json", (256 << 20) + 1), ResourceLimitError, "MAX_SCENE_BYTES"),
    Case("json-nested-100k", write("deep.json", nested_json(100_000)), ResourceLimitError, "MAX_DEPTH"),
    Case("json-nested-65", write("deep65.json", nested_json(65)), ResourceLimitError, "MAX_DEPTH"),
    Case("json-nested-in-field", write("deepfield.json", json.dumps(SCENE)[:-1] + ', "x": ' + nested_json(5000) + "}"),
         ResourceLimitError, "MAX_DEPTH"),
    Case("json-latin1", write("scene.json", json.dumps(SCENE).replace("room", "r\u00e9um").encode("utf-8")
                                                .replace("é".encode(), b"\xe9")), InputError, "not utf-8"),
    Case("map-yaml-dev-zero", link_to(DEV_ZERO, "zero.yaml"), InputError, "character device"),
    Case("map-yaml-fifo", fifo("pipe.yaml"), InputError, "fifo"),
    Case("map-yaml-huge-sparse", sparse("huge.yaml", (16 << 20) + 1), ResourceLimitError, "MAX_SIDE_FILE_BYTES"),
    Case("map-yaml-billion-laughs", write("map.yaml", BILLION_LAUGHS), ResourceLimitError, "MAX_YAML_ALIASES"),
    Case("map-yaml-one-alias", write("map.yaml", "image: &i map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nx: *i\n"),
         ResourceLimitError, "MAX_YAML_ALIASES"),
    Case("map-yaml-nested-100k", write("map.yaml", DEEP_YAML), ResourceLimitError, "MAX_DEPTH"),
    Case("map-yaml-block-nested", write("map.yaml", "".join(" " * i + "k:\n" for i in range(200)) + " " * 200 + "v\n"),
         ResourceLimitError, "MAX_DEPTH"),
    Case("map-yaml-not-utf8", write("map.yaml", b"image: m\xe4p.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
         InputError, "not utf-8"),
    Case("map-image-dev-zero", rosmap_parts(image=link_to(DEV_ZERO, "zero.pgm")), InputError, "character device"),
    Case("map-image-fifo", rosmap_parts(image=fifo("pipe.pgm")), InputError, "fifo"),
    Case("map-image-folder", rosmap_parts(image=lambda tmp: (tmp / "img.pgm").mkdir(exist_ok=True) or tmp / "img.pgm"),
         InputError, "a folder"),
    Case("map-image-huge-sparse", rosmap_parts(image=sparse("huge.pgm", (512 << 20) + 1)), ResourceLimitError,
         "MAX_IMAGE_BYTES"),
    Case("map-image-61M-pixels", rosmap_parts(image=pgm_header(7850, 7800)), ResourceLimitError, "MAX_CELLS"),
    Case("map-image-81M-pixels", rosmap_parts(image=pgm_header(9000, 9000)), ResourceLimitError, "MAX_CELLS"),
    Case("map-image-119M-pixels", rosmap_parts(image=pgm_header(10900, 10900)), ResourceLimitError, "MAX_CELLS"),
    Case("map-image-130M-pixels", rosmap_parts(image=pgm_header(11402, 11402)), ResourceLimitError, "MAX_CELLS"),
    Case("manual-dev-zero", GOOD_SCENE, InputError, "character device", {"manual": link_to(DEV_ZERO, "zero.yaml")}),
    Case("manual-fifo", GOOD_SCENE, InputError, "fifo", {"manual": fifo("dangers.yaml")}),
    Case("manual-huge-sparse", GOOD_SCENE, ResourceLimitError, "MAX_SIDE_FILE_BYTES",
         {"manual": sparse("dangers.yaml", (16 << 20) + 1)}),
    Case("manual-billion-laughs", GOOD_SCENE, ResourceLimitError, "MAX_YAML_ALIASES", {"manual": manual(BILLION_LAUGHS)}),
    Case("manual-nested-100k", GOOD_SCENE, ResourceLimitError, "MAX_DEPTH", {"manual": manual(DEEP_YAML)}),
    Case("manual-json-nested-100k", GOOD_SCENE, ResourceLimitError, "MAX_DEPTH",
         {"manual": write("dangers.json", '{"Grinder": ' + nested_json(100_000) + "}")}),
    Case("manual-not-utf8", GOOD_SCENE, InputError, "not utf-8", {"manual": write("dangers.yaml", NOT_UTF8_YAML)}),
    Case("overrides-dev-zero", GOOD_SCENE, InputError, "character device", {"overrides": link_to(DEV_ZERO, "o.yaml")}),
    Case("overrides-fifo", GOOD_SCENE, InputError, "fifo", {"overrides": fifo("overrides.yaml")}),
    Case("overrides-billion-laughs", GOOD_SCENE, ResourceLimitError, "MAX_YAML_ALIASES",
         {"overrides": manual(BILLION_LAUGHS)}),
    Case("overrides-not-utf8", GOOD_SCENE, InputError, "not utf-8", {"overrides": write("o.yaml", NOT_UTF8_YAML)}),
    Case("context-dev-zero", GOOD_SCENE, InputError, "character device", {"context_file": link_to(DEV_ZERO, "ctx.txt")}),
    Case("context-fifo", GOOD_SCENE, InputError, "fifo", {"context_file": fifo("ctx.txt")}),
    Case("context-too-big", GOOD_SCENE, ResourceLimitError, "MAX_CONTEXT_BYTES",
         {"context_file": write("ctx.txt", "grinder in use. " * 5000)}),
    Case("context-not-utf8", GOOD_SCENE, InputError, "not utf-8", {"context_file": write("ctx.txt", b"Schwei\xdfen")}),
    Case("context-missing", GOOD_SCENE, InputError, "cannot read the context file",
         {"context_file": lambda tmp: tmp / "no-context.txt"}),
    Case("config-dev-zero", GOOD_SCENE, InputError, "character device", {"config": link_to(DEV_ZERO, "c.yaml")}),
    Case("config-fifo", GOOD_SCENE, InputError, "fifo", {"config": fifo("c.yaml")}),
    Case("config-billion-laughs", GOOD_SCENE, ResourceLimitError, "MAX_YAML_ALIASES", {"config": config_file(BILLION_LAUGHS)}),
    Case("config-alias-merge", GOOD_SCENE, ResourceLimitError, "MAX_YAML_ALIASES",
         {"config": config_file("base: &b {radius_m: 0.2}\nrobot:\n  <<: *b\n")}),
    Case("config-nested-100k", GOOD_SCENE, ResourceLimitError, "MAX_DEPTH", {"config": config_file(DEEP_YAML)}),
    Case("config-toml-nested", GOOD_SCENE, ResourceLimitError, "MAX_DEPTH",
         {"config": config_file("x = " + nested_json(5000) + "\n", "mission.toml")}),
    Case("config-not-utf8", GOOD_SCENE, InputError, "not utf-8", {"config": config_file(b"robot:\n  radius_m: 0.2 # \xff\n")}),
    Case("config-huge-sparse", GOOD_SCENE, ResourceLimitError, "MAX_SIDE_FILE_BYTES",
         {"config": sparse("c.yaml", (16 << 20) + 1)}),
    # size guards
    Case("resolution-1e-300", GOOD_SCENE, InputError, "resolution", {"resolution": 1e-300}),
    Case("resolution-1e300", GOOD_SCENE, InputError, "resolution", {"resolution": 1e300}),
    Case("decay-1e-300", GOOD_SCENE, InputError, "decay", {"field": {"decay_m": 1e-300}}),
    Case("decay-1e-5", GOOD_SCENE, InputError, "decay", {"field": {"decay_m": 1e-5}}),
    Case("decay-negative", GOOD_SCENE, InputError, "decay", {"field": {"decay_m": -0.3}}),
    # silently wrong before: now an error
    Case("start-equals-goal", GOOD_SCENE, MissionError, "same cell", {"start": (1.0, 1.0), "goal": (1.0, 1.0)}),
    Case("start-1cm-from-goal", GOOD_SCENE, MissionError, "same cell", {"start": (1.01, 1.01), "goal": (1.02, 1.01)}),
    Case("start-equals-goal-astar", GOOD_SCENE, MissionError, "same cell",
         {"start": (4.5, 1.5), "goal": (4.5, 1.5), "planner": "astar"}),
    Case("map-occupied-below-free-wall", wall_map(0.3, 0.5, 153), NoPathError, "cannot be reached", TWO_PLACES),
    Case("map-occupied-below-free-negate", wall_map(0.3, 0.5, 102, negate=1, free_value=1), NoPathError,
         "cannot be reached", TWO_PLACES),
    Case("map-occupied-below-free-scale", wall_map(0.2, 0.7, 100, mode="scale"), NoPathError, "cannot be reached",
         TWO_PLACES),
    # outputs: staged, so a failure at the end leaves nothing new, or the previous complete set
    Case("out-plan-png-is-a-folder", GOOD_SCENE, OutputError, "plan.png", {"out": out_with_folder("plan.png")}),
    Case("out-explanation-is-a-folder", GOOD_SCENE, OutputError, "explanation.md",
         {"out": out_with_folder("explanation.md")}),
    Case("out-path-json-is-a-folder", GOOD_SCENE, OutputError, "path.json", {"out": out_with_folder("path.json")}),
    Case("export-mask-is-a-folder", GOOD_SCENE, OutputError, "danger_mask.pgm",
         {"out": out_with_folder("danger_mask.pgm")}, command="export"),
    Case("export-geojson-is-a-folder", GOOD_SCENE, OutputError, "objects.geojson",
         {"out": out_with_folder("objects.geojson")}, command="export"),
    Case("floorplan-npz-is-a-folder", GOOD_SCENE, OutputError, "floorplan.npz",
         {"out": out_with_folder("floorplan.npz")}, command="floorplan"),
    Case("floorplan-png-is-a-folder", GOOD_SCENE, OutputError, "floorplan.png",
         {"out": out_with_folder("floorplan.png")}, command="floorplan"),
    Case("compare-field-figure-is-a-folder", GOOD_SCENE, OutputError, "field_after_smoothing.png",
         {"out": out_with_folder("field_after_smoothing.png")}, command="compare"),
    Case("previous-set-then-bad-resolution", GOOD_SCENE, InputError, "resolution",
         {"previous": True, "resolution": -1.0}),
    Case("previous-set-then-start-in-obstacle", GOOD_SCENE, MissionError, "inside 'grinder'",
         {"previous": True, "goal": (3.0, 1.0)}),
    Case("previous-set-then-report-blocked", GOOD_SCENE, OutputError, "report.json",
         {"previous": True, "block": "report.json"}),
    Case("previous-set-then-same-cell", GOOD_SCENE, MissionError, "same cell",
         {"previous": True, "start": (2.0, 1.0), "goal": (2.0, 1.0)}),
    Case("previous-set-then-manual-fifo", GOOD_SCENE, InputError, "fifo", {"previous": True, "manual": fifo("d.yaml")}),
    Case("previous-export-then-mask-blocked", GOOD_SCENE, OutputError, "danger_mask.yaml",
         {"previous": True, "block": "danger_mask.yaml"}, command="export"),
    Case("previous-export-then-bad-model", write("empty.json", b""), InputError, "is empty", {"previous": True},
         command="export"),
    Case("previous-floorplan-then-bad-model", link_to(DEV_ZERO, "z.json"), InputError, "character device",
         {"previous": True}, command="floorplan"),
]
CASES += HOSTILE


# --- running a case --------------------------------------------------------------------------


def output_dir(case: Case, tmp: Path) -> Path:
    maker = case.options.get("out")
    return maker(tmp) if maker else tmp / "out"


def setup_out(case: Case, tmp: Path, previous: dict[str, Path] | None = None) -> Path:
    """Make the case's output folder: with a previous complete set (copied from ``previous[command]``)
    and a folder in place of ``block`` when the case asks."""
    import shutil

    out = output_dir(case, tmp)
    if case.options.get("previous"):
        assert previous is not None, "previous sets are needed"
        if not out.exists():
            shutil.copytree(previous[case.command], out)
        block = case.options.get("block")
        if block and (out / block).is_file():
            (out / block).unlink()
            (out / block).mkdir()
    return out


def snapshot(folder: Path) -> dict[str, bytes | None]:
    """Every entry under ``folder``: file bytes, or None for a folder."""
    if not folder.is_dir():
        return {}
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def good_sets(tmp: Path) -> dict[str, Path]:
    """A complete output set of each command on the good scene (for the ``previous`` cases)."""
    from bimnav.cli import main

    model = GOOD_SCENE(tmp)
    sets = {}
    for command, extra in (("plan", [f"--start={START[0]},{START[1]}", f"--goal={GOAL[0]},{GOAL[1]}",
                                     "--robot-radius", "0.2", "--reproducible"]),
                           ("export", []), ("floorplan", [])):
        out = tmp / f"good-{command}"
        assert main([command, str(model), "--out", str(out), "--quiet", *extra]) == 0
        sets[command] = out
    return sets


def library_config(case: Case, tmp: Path) -> bimnav.MissionConfig:
    """The :class:`bimnav.MissionConfig` the CLI builds for this case."""
    o = case.options
    if "config" in o:
        return bimnav.MissionConfig.from_file(o["config"](tmp))
    floor = {k2: o[k1] for k1, k2 in (("storey", "storey"), ("resolution", "resolution_m"), ("door", "doors"))
             if k1 in o}
    robot = {k2: o[k1] for k1, k2 in (("robot_height", "height_m"), ("floor_clearance", "floor_clearance_m"),
                                      ("robot_radius", "radius_m")) if k1 in o}
    danger: dict[str, Any] = {}
    if "manual" in o:
        danger.update(assessor="manual", manual_file=o["manual"](tmp))
    if "assessor" in o:
        danger["assessor"] = o["assessor"]
    if "overrides" in o:
        danger["overrides"] = o["overrides"](tmp)
    if "context_file" in o:
        from bimnav._readers import MAX_CONTEXT_BYTES, read_text

        danger["context"] = read_text(o["context_file"](tmp), "the context file", MAX_CONTEXT_BYTES,
                                      "MAX_CONTEXT_BYTES")
    top: dict[str, Any] = {}
    if "planner" in o:
        top["planners"] = (o["planner"],)
    if case.command == "compare":
        from bimnav.mission import COMPARE_PLANNERS

        top["planners"] = tuple(COMPARE_PLANNERS)
    return bimnav.MissionConfig(floor=floor, robot=robot, danger=danger, fields=o.get("field", {}),
                                outputs={"reproducible": True}, **top)


def run_library(case: Case, tmp: Path) -> Any:
    """The library calls the CLI makes for this case, in the same order."""
    from bimnav.export.mission import export_floor
    from bimnav.report.write import write_outputs

    o = case.options
    out = output_dir(case, tmp)
    if case.command == "export" and "min_speed_percent" in o:
        from bimnav.export.nav2 import filter_info_params

        filter_info_params(min_speed_percent=o["min_speed_percent"])
    config = library_config(case, tmp)
    model = case.model(tmp)
    if case.command == "export":
        floor = bimnav.prepare_floor(model, config)
        return export_floor(out, floor.grid, floor.danger_of, config.fields, floor.danger_rows)
    if case.command == "floorplan":
        from bimnav.cli.floorplan import write_floorplan
        from bimnav.mission import cut_floor, load_model

        scene = load_model(model, config)
        return write_floorplan(out, scene, cut_floor(scene, config), "floor plan")
    result = bimnav.run_mission(model, config, start=o.get("start", START), goal=o.get("goal", GOAL))
    return write_outputs(out, result, field_figures=case.command == "compare")


def cli_argv(case: Case, tmp: Path) -> list[str]:
    """The command line for this case."""
    o = case.options
    model = case.model(tmp)
    argv = [case.command, str(model), "--out", str(output_dir(case, tmp)), "--quiet"]
    if case.command in ("plan", "compare"):
        start, goal = o.get("start", START), o.get("goal", GOAL)
        argv += [f"--start={start[0]},{start[1]}", f"--goal={goal[0]},{goal[1]}"]
        if "config" not in o:
            argv += ["--robot-radius", str(o.get("robot_radius", 0.2))]
    if "planner" in o:
        argv += ["--planner", o["planner"]]
    if "min_speed_percent" in o:
        argv += ["--min-speed-percent", str(o["min_speed_percent"])]
    flags = {"storey": "--storey", "resolution": "--resolution", "robot_height": "--robot-height",
             "floor_clearance": "--floor-clearance"}
    argv += [x for k, flag in flags.items() if k in o for x in (flag, str(o[k]))]
    for name, state in o.get("door", {}).items():
        argv += ["--door", f"{name}={state}"]
    field_flags = {"decay_m": "--decay", "default_danger": "--default-danger", "k_rep": "--k-rep",
                   "detour_weight": "--detour-weight"}
    for k, v in o.get("field", {}).items():
        argv += [field_flags[k], str(v)]
    if "manual" in o:
        argv += ["--assessor", "manual", "--manual-file", str(o["manual"](tmp))]
    if "assessor" in o:
        argv += ["--assessor", o["assessor"]]
    if "overrides" in o:
        argv += ["--overrides", str(o["overrides"](tmp))]
    if "context_file" in o:
        argv += ["--context-file", str(o["context_file"](tmp))]
    if "config" in o:
        argv += ["--config", str(o["config"](tmp))]
    return argv
