"""An independent reading of Nav2 files, written from nav2_map_server/src/map_io.cpp and
nav2_costmap_2d (Costmap2D(OccupancyGrid), KeepoutFilter, SpeedFilter), not from bimnav's code.

OccupancyGrid values: -1 unknown, 0..100 occupancy. ``data`` is returned in image row order
(row 0 = top) to compare with bimnav grids; Nav2 itself stores row 0 at the bottom.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import yaml

UNKNOWN = -1


def read_pgm(path: Path) -> np.ndarray:
    """A binary P5 8-bit PGM as a (rows, cols) uint8 array; refuses anything else."""
    data = Path(path).read_bytes()
    m = re.match(rb"P5\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
    assert m, "not a binary P5 PGM"
    cols, rows, maxval = (int(g) for g in m.groups())
    assert maxval == 255
    body = data[m.end():]
    assert len(body) == rows * cols, f"PGM body has {len(body)} bytes, expected {rows * cols}"
    return np.frombuffer(body, dtype=np.uint8).reshape(rows, cols)


def load_map(yaml_path: Path) -> tuple[dict, np.ndarray]:
    """(metadata, OccupancyGrid values) the way map_server's loadMapYaml + loadMapFromFile compute them."""
    meta = yaml.safe_load(Path(yaml_path).read_text())
    for key in ("image", "resolution", "origin", "free_thresh", "occupied_thresh", "negate"):
        assert key in meta, f"map_server requires {key!r}"
    assert len(meta["origin"]) == 3, "map_server requires a 3-element origin"
    mode = meta.get("mode", "trinary")
    pixels = read_pgm(Path(yaml_path).parent / meta["image"]).astype(np.float64)
    out = np.empty(pixels.shape, dtype=np.int16)
    for idx, v in np.ndenumerate(pixels):
        shade = v / 255.0
        occ = shade if meta["negate"] else 1.0 - shade
        if mode == "trinary":
            cell = 100 if meta["occupied_thresh"] < occ else 0 if occ < meta["free_thresh"] else UNKNOWN
        elif mode == "scale":  # PGM has no alpha: every pixel is opaque
            if meta["occupied_thresh"] < occ:
                cell = 100
            elif occ < meta["free_thresh"]:
                cell = 0
            else:
                span = meta["occupied_thresh"] - meta["free_thresh"]
                cell = int(np.rint((occ - meta["free_thresh"]) / span * 100.0))
        else:
            q = round(shade * 255)
            cell = q if 0 <= q <= 100 else UNKNOWN
        out[idx] = cell
    return meta, out


def keepout_cost(values: np.ndarray) -> np.ndarray:
    """Costmap2D(OccupancyGrid): 0..100 -> round(v * 254 / 100), -1 -> 255 (no information)."""
    v = np.asarray(values, dtype=np.float64)
    return np.where(v < 0, 255, np.round(v * 254.0 / 100.0)).astype(np.int16)


def speed_limit(value: int, base: float, multiplier: float, percent: bool = True) -> float:
    """SpeedFilter::getSpeedLimitAtPose: 0 -> no limit (0.0), else base + multiplier * value."""
    if value == 0:
        return 0.0
    limit = value * multiplier + base
    if percent and not 0.0 <= limit <= 100.0:
        return 0.0
    return limit


def yaw_of(q: dict) -> float:
    """Yaw of a planar quaternion."""
    return math.atan2(2.0 * (q["w"] * q["z"] + q["x"] * q["y"]), 1.0 - 2.0 * (q["y"] ** 2 + q["z"] ** 2))
