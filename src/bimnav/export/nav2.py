"""Nav2-ready files: the floor as a map_server map, the danger field as a costmap-filter mask, the path.

Conventions are those of ``nav2_map_server`` (``map_io.cpp``) and ``nav2_costmap_2d``:

* **map** (``map.yaml`` + ``map.pgm``, ``mode: trinary``): binary P5 PGM, row 0 = top row
  (largest y), ``origin`` = world ``[x, y, yaw=0]`` of the lower-left pixel. Pixels are 254 (free),
  0 (occupied) and 205 (unknown), as ``map_saver`` writes them. map_server reads a pixel ``v`` as
  occupancy ``p = 1 - v / 255``; ``free_thresh`` is 0.196 (not 0.25) so that 205
  (``p = 0.19608``) stays *unknown* instead of turning free. Every non-walkable cell (obstacles
  and everything outside the floor) is written occupied, so Nav2 never plans outside the building.
* **danger mask** (``danger_mask.yaml`` + ``danger_mask.pgm``, ``mode: scale``,
  ``free_thresh: 0.0``, ``occupied_thresh: 1.0``): map_server turns a pixel into the
  OccupancyGrid value ``rint(100 * (1 - v / 255))``; we write ``v = round(255 * (1 - m / 100))`` for
  a mask value ``m`` in 0..100, which that formula reads back exactly. ``m`` is the
  danger-weighted repulsive potential relative to ``k_rep`` (the potential at the surface of an
  object of danger 1): ``m = min(99, rint(100 * U_rep / k_rep))`` on walkable cells and 100 on
  non-walkable ones. A KeepoutFilter turns ``m`` into the cost ``rint(m * 254 / 100)`` (so free
  floor stays below the lethal 254 and the inscribed 253), a SpeedFilter into a speed limit
  ``base + multiplier * m`` (``m = 0``: no limit).
* **path** (``nav_msgs/Path``): ``header.frame_id: map``, one ``geometry_msgs/PoseStamped`` per
  waypoint, ``z = 0``, orientation the yaw towards the next waypoint (the last keeps the one before).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .._files import atomic_path, write_json, write_text
from ..errors import InputError, OutputError
from ..fields import FieldParams, emitter_labels, repulsive_potential
from ..grid import Grid

FREE_PIXEL = 254
OCCUPIED_PIXEL = 0
UNKNOWN_PIXEL = 205
MAP_OCCUPIED_THRESH = 0.65
MAP_FREE_THRESH = 0.196
#: Highest mask value on walkable floor: 99 -> Keepout cost 251, below Nav2's inscribed 253 / lethal 254.
MASK_FREE_MAX = 99
MASK_OCCUPIED = 100
FRAME_ID = "map"
FILTER_TYPES = {"keepout": 0, "speed_percent": 1, "speed_absolute": 2}


# --- images and map YAML ---------------------------------------------------------------------


def map_pixels(grid: Grid) -> np.ndarray:
    """Trinary map pixels: 254 on walkable cells, 0 elsewhere (row 0 = top row, as the grid).

    Examples
    --------
    >>> g = Grid(0.5, (0.0, 0.0), np.array([[True, False]]), np.full((1, 2), -1))
    >>> map_pixels(g).tolist()
    [[254, 0]]
    """
    return np.where(grid.walkable, FREE_PIXEL, OCCUPIED_PIXEL).astype(np.uint8)


def pgm_bytes(pixels: np.ndarray) -> bytes:
    """A binary (P5) 8-bit PGM image of a 2-D uint8 array, first row at the top.

    Examples
    --------
    >>> pgm_bytes(np.array([[0, 254]], np.uint8))
    b'P5\\n2 1\\n255\\n\\x00\\xfe'
    """
    a = np.ascontiguousarray(pixels, dtype=np.uint8)
    if a.ndim != 2 or a.size == 0:
        raise InputError("a map image must be a non-empty 2-D array")
    rows, cols = a.shape
    return f"P5\n{cols} {rows}\n255\n".encode("ascii") + a.tobytes()


def map_yaml_text(image: str, grid: Grid, *, mode: str = "trinary", occupied_thresh: float = MAP_OCCUPIED_THRESH,
                  free_thresh: float = MAP_FREE_THRESH) -> str:
    """The map_server YAML for an image laid over ``grid`` (all keys Nav2's loader requires).

    Floats are written with ``repr`` so the origin and resolution read back bit for bit.
    """
    ox, oy = grid.origin
    return (f"image: {image}\n"
            f"mode: {mode}\n"
            f"resolution: {grid.resolution!r}\n"
            f"origin: [{ox!r}, {oy!r}, 0.0]\n"
            f"negate: 0\n"
            f"occupied_thresh: {occupied_thresh!r}\n"
            f"free_thresh: {free_thresh!r}\n")


# --- the danger mask -------------------------------------------------------------------------


def danger_potential(grid: Grid, coefficients: Mapping[int, float], params: FieldParams | None = None) -> np.ndarray:
    """The danger-weighted repulsive potential the planners use, smoothed as ``params`` says.

    ``coefficients`` is ``{emitter label: danger}`` (:func:`bimnav.fields.object_coefficients`);
    labels are :func:`bimnav.fields.emitter_labels` (open doors silent, the floor edge one emitter).
    """
    return repulsive_potential(emitter_labels(grid), coefficients, grid.resolution, params or FieldParams())[1]


def mask_values(potential: np.ndarray, walkable: np.ndarray, k_rep: float) -> np.ndarray:
    """OccupancyGrid values 0..100 of the danger mask (see the module docstring).

    Examples
    --------
    >>> mask_values(np.array([[0.0, 0.25, 2.0, 0.3]]), np.array([[True, True, True, False]]), 1.0).tolist()
    [[0, 25, 99, 100]]
    """
    if not (math.isfinite(k_rep) and k_rep > 0):
        raise InputError(f"k_rep must be a positive number to scale the danger mask, got {k_rep!r}")
    u = np.nan_to_num(np.asarray(potential, dtype=np.float64), nan=0.0, posinf=np.inf, neginf=0.0)
    m = np.rint(np.clip(100.0 * u / k_rep, 0.0, float(MASK_FREE_MAX))).astype(np.uint8)
    m[~np.asarray(walkable, dtype=bool)] = MASK_OCCUPIED
    return m


def scale_pixels(values: np.ndarray) -> np.ndarray:
    """Pixels that map_server (``mode: scale``, thresholds 0 and 1, ``negate: 0``) reads as ``values``.

    Examples
    --------
    >>> scale_pixels(np.array([0, 1, 50, 100])).tolist()
    [255, 252, 128, 0]
    """
    v = np.asarray(values, dtype=np.float64)
    return np.round(255.0 * (1.0 - v / 100.0)).astype(np.uint8)


def mask_yaml_text(image: str, grid: Grid) -> str:
    """The map_server YAML of the danger mask (``mode: scale``, proportional values)."""
    return map_yaml_text(image, grid, mode="scale", occupied_thresh=1.0, free_thresh=0.0)


def filter_info_params(*, mask_yaml: str = "danger_mask.yaml", min_speed_percent: float = 30.0,
                       namespace: str = "danger") -> dict[str, Any]:
    """ROS 2 parameters for the mask's map_server and two CostmapFilterInfoServers (keepout and speed).

    The keepout server uses ``base 0, multiplier 1`` (the only values KeepoutFilter accepts); the
    speed server ``type 1`` (percent of maximum speed) maps mask 100 to ``min_speed_percent`` and
    mask 1 to nearly full speed: ``speed % = 100 - (100 - min_speed_percent) / 100 * mask``.
    """
    if not (math.isfinite(min_speed_percent) and 0 < min_speed_percent <= 100):
        raise InputError(f"the minimum speed must be in (0, 100] percent, got {min_speed_percent!r}")
    mask_topic = f"/{namespace}_filter_mask"
    return {
        f"{namespace}_filter_mask_server": {"ros__parameters": {
            "yaml_filename": mask_yaml, "topic_name": mask_topic, "frame_id": FRAME_ID}},
        f"{namespace}_keepout_filter_info_server": {"ros__parameters": {
            "type": FILTER_TYPES["keepout"], "filter_info_topic": f"/{namespace}_keepout_filter_info",
            "mask_topic": mask_topic, "base": 0.0, "multiplier": 1.0}},
        f"{namespace}_speed_filter_info_server": {"ros__parameters": {
            "type": FILTER_TYPES["speed_percent"], "filter_info_topic": f"/{namespace}_speed_filter_info",
            "mask_topic": mask_topic, "base": 100.0,
            "multiplier": -round((100.0 - min_speed_percent) / 100.0, 6)}},
    }


def costmap_filter_params(namespace: str = "danger") -> dict[str, Any]:
    """The costmap parameters that load the mask through a KeepoutFilter (global) and a SpeedFilter (local)."""
    keepout = {"plugin": "nav2_costmap_2d::KeepoutFilter", "enabled": True,
               "filter_info_topic": f"/{namespace}_keepout_filter_info"}
    # separate copies: YAML anchors/aliases are not read by every ROS 2 parameter parser
    speed = {"plugin": "nav2_costmap_2d::SpeedFilter", "enabled": True,
             "filter_info_topic": f"/{namespace}_speed_filter_info", "speed_limit_topic": "/speed_limit"}
    return {
        "global_costmap": {"global_costmap": {"ros__parameters": {
            "filters": [f"{namespace}_keepout_filter"], f"{namespace}_keepout_filter": keepout}}},
        "local_costmap": {"local_costmap": {"ros__parameters": {
            "filters": [f"{namespace}_keepout_filter", f"{namespace}_speed_filter"],
            f"{namespace}_keepout_filter": copy.deepcopy(keepout), f"{namespace}_speed_filter": speed}}},
    }


def params_yaml_text(params: Mapping[str, Any], comment: str) -> str:
    """A ROS 2 parameters file (block YAML, keys in the given order) with a leading comment."""
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    return head + yaml.safe_dump(dict(params), sort_keys=False, default_flow_style=False)


# --- the path --------------------------------------------------------------------------------


def path_yaws(waypoints: np.ndarray) -> np.ndarray:
    """Yaw of each waypoint towards the next one; the last keeps the previous yaw (0 for one point).

    Examples
    --------
    >>> np.round(path_yaws(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])), 4).tolist()
    [0.0, 1.5708, 1.5708]
    """
    p = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    if len(p) < 2:
        return np.zeros(len(p))
    d = np.diff(p, axis=0)
    yaw = np.arctan2(d[:, 1], d[:, 0])
    return np.append(yaw, yaw[-1])


def yaw_quaternion(yaw: float) -> dict[str, float]:
    """A rotation about z as a geometry_msgs/Quaternion dict.

    Examples
    --------
    >>> yaw_quaternion(0.0)
    {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0}
    """
    return {"x": 0.0, "y": 0.0, "z": round(math.sin(yaw / 2.0), 9) + 0.0, "w": round(math.cos(yaw / 2.0), 9) + 0.0}


def path_message(waypoints: np.ndarray, frame_id: str = FRAME_ID) -> dict[str, Any]:
    """A ``nav_msgs/Path`` as plain data (the form ``ros2 topic pub`` and rosbridge take), stamp 0."""
    p = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    if len(p) == 0 or not np.isfinite(p).all():
        raise InputError("a path needs at least one finite waypoint")
    header = {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id}
    poses = [{"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
              "pose": {"position": {"x": round(float(x), 4), "y": round(float(y), 4), "z": 0.0},
                       "orientation": yaw_quaternion(float(yaw))}}
             for (x, y), yaw in zip(p, path_yaws(p))]
    return {"header": header, "poses": poses}


def waypoints_csv_text(waypoints: np.ndarray) -> str:
    """``x,y,yaw`` lines (metres, radians) with a header row.

    Examples
    --------
    >>> print(waypoints_csv_text(np.array([[0.0, 0.0], [0.0, 1.0]])), end="")
    x,y,yaw
    0.0,0.0,1.570796
    0.0,1.0,1.570796
    """
    p = np.asarray(waypoints, dtype=np.float64).reshape(-1, 2)
    rows = [f"{round(float(x), 4)!r},{round(float(y), 4)!r},{round(float(t), 6)!r}"
            for (x, y), t in zip(p, path_yaws(p))]
    return "x,y,yaw\n" + "".join(r + "\n" for r in rows)


# --- writers ---------------------------------------------------------------------------------


@contextmanager
def output_errors(out_dir: str | Path) -> Iterator[None]:
    """Turn an OS error while writing into ``out_dir`` (a folder where a file should go, a full disk)
    into an :class:`OutputError` naming the file."""
    try:
        yield
    except OSError as exc:
        name = Path(getattr(exc, "filename2", None) or exc.filename or out_dir).name
        raise OutputError(f"cannot write {name} in {out_dir}: {exc.strerror or exc}", "choose another --out") from None


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` atomically (temporary name, then rename)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_map(out_dir: str | Path, grid: Grid, name: str = "map") -> dict[str, Path]:
    """``{name}.pgm`` then ``{name}.yaml`` (the YAML never points at a missing image)."""
    out = Path(out_dir)
    image = write_bytes(out / f"{name}.pgm", pgm_bytes(map_pixels(grid)))
    meta = write_text(out / f"{name}.yaml", map_yaml_text(image.name, grid))
    return {"map_pgm": image, "map_yaml": meta}


def write_danger_mask(out_dir: str | Path, grid: Grid, potential: np.ndarray, k_rep: float, *,
                      min_speed_percent: float = 30.0, name: str = "danger_mask") -> dict[str, Path]:
    """The danger mask (PGM, YAML), ``filter_info.yaml`` (servers) and ``costmap_filters.yaml`` (costmap)."""
    out = Path(out_dir)
    values = mask_values(potential, grid.walkable, k_rep)
    info = filter_info_params(mask_yaml=f"{name}.yaml", min_speed_percent=min_speed_percent)
    image = write_bytes(out / f"{name}.pgm", pgm_bytes(scale_pixels(values)))
    meta = write_text(out / f"{name}.yaml", mask_yaml_text(image.name, grid))
    filters = write_text(out / "filter_info.yaml", params_yaml_text(
        info, "bimnav danger mask: map_server + CostmapFilterInfoServer parameters (see docs/nav2.md).\n"
              "Set yaml_filename to the absolute path of danger_mask.yaml on the robot."))
    costmap = write_text(out / "costmap_filters.yaml", params_yaml_text(
        costmap_filter_params(), "Merge into your Nav2 params file: the costmaps read the danger mask "
                                 "through a KeepoutFilter (graded cost) and a SpeedFilter."))
    return {"mask_pgm": image, "mask_yaml": meta, "filter_info": filters, "costmap_filters": costmap}


def write_path(out_dir: str | Path, waypoints: np.ndarray) -> dict[str, Path]:
    """``path_nav2.yaml``, ``path_nav2.json`` (nav_msgs/Path) and ``waypoints.csv``."""
    out = Path(out_dir)
    msg = path_message(waypoints)
    text = yaml.safe_dump(msg, sort_keys=False, default_flow_style=None, width=120)
    return {"path_nav2_yaml": write_text(out / "path_nav2.yaml", "# nav_msgs/msg/Path, frame 'map', metres\n" + text),
            "path_nav2_json": write_json(out / "path_nav2.json", msg),
            "waypoints_csv": write_text(out / "waypoints.csv", waypoints_csv_text(waypoints))}
