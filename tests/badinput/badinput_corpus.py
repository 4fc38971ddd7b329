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

SHARED_IFC = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "ifc"
THREE_ROOMS = SHARED_IFC / "3rooms_Heater_AirTerminal_Table_with_SB.ifc"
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


def truncated_ifc(tmp: Path) -> Path:
    data = THREE_ROOMS.read_bytes()
    p = tmp / "truncated.ifc"
    p.write_bytes(data[: len(data) // 2])
    return p


def truncated_ifc_with_end(tmp: Path) -> Path:
    data = THREE_ROOMS.read_bytes()
    p = tmp / "cut.ifc"
    p.write_bytes(data[: len(data) // 2] + b"\nENDSEC;\nEND-ISO-10303-21;\n")
    return p


def built(builder: Callable[[Path], Path], name: str) -> Callable[[Path], Path]:
    return lambda tmp: builder(tmp / name)


def real_ifc(tmp: Path) -> Path:
    return THREE_ROOMS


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
    file makers), assessor, out (callable tmp -> output folder), min_speed_percent.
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
        (tmp / "out" / name).mkdir(parents=True)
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


# --- running a case --------------------------------------------------------------------------


def output_dir(case: Case, tmp: Path) -> Path:
    maker = case.options.get("out")
    return maker(tmp) if maker else tmp / "out"


def library_config(case: Case, tmp: Path) -> bimnav.MissionConfig:
    """The :class:`bimnav.MissionConfig` the CLI builds for this case."""
    o = case.options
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
    return bimnav.MissionConfig(floor=floor, robot=robot, danger=danger, fields=o.get("field", {}),
                                outputs={"reproducible": True})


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
    result = bimnav.run_mission(model, config, start=o.get("start", START), goal=o.get("goal", GOAL))
    return write_outputs(out, result)


def cli_argv(case: Case, tmp: Path) -> list[str]:
    """The command line for this case."""
    o = case.options
    model = case.model(tmp)
    argv = [case.command, str(model), "--out", str(output_dir(case, tmp)), "--quiet"]
    if case.command == "plan":
        start, goal = o.get("start", START), o.get("goal", GOAL)
        argv += [f"--start={start[0]},{start[1]}", f"--goal={goal[0]},{goal[1]}",
                 "--robot-radius", str(o.get("robot_radius", 0.2))]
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
    return argv
