"""ROS map_server maps (YAML + PGM/PNG), read the way Nav2's map_server reads them.

Occupancy of a pixel with value ``v`` (0..255; colour: the mean of R, G, B; alpha ignored),
in map_server's order (``nav2_map_server/src/map_io.cpp``): ``shade = v / 255``,
``p = 1 - shade`` (or ``shade`` with ``negate: 1``); ``occupied_thresh < p`` is occupied,
*else* ``p < free_thresh`` free, anything else unknown (``scale`` mode: a cost between the
two, which bimnav treats as not walkable). Occupied is tested first, so a map whose
``occupied_thresh`` is below its ``free_thresh`` reads as map_server reads it. In ``raw``
mode ``round(v)`` is the occupancy in percent (0 free, 100 occupied, 1..99 a cost, others
unknown; ``negate`` ignored). Unknown and cost cells are not walkable. ``origin`` is ``[x, y, yaw]`` of the lower-left pixel; a non-zero yaw is refused
(Nav2 itself ignores it in most planners).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any, Literal

import numpy as np
from PIL import Image, UnidentifiedImageError
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .._readers import (
    MAX_IMAGE_BYTES,
    check_regular,
    decode_text,
    parse_yaml,
    read_bytes,
)
from ..errors import InputError, ResourceLimitError, StoreyError, UnsupportedFormatError
from ..geometry.rasterize import MAX_CELLS
from ..grid import NO_OBJECT, Grid
from ..scene import Scene, SceneObject


class MapYaml(BaseModel):
    model_config = ConfigDict(extra="allow")

    image: str = Field(min_length=1)
    resolution: float = Field(gt=0, le=1000, allow_inf_nan=False)
    origin: list[float] = Field(min_length=2, max_length=3)
    negate: int = Field(0, ge=0, le=1)
    occupied_thresh: float = Field(0.65, ge=0, le=1)
    free_thresh: float = Field(0.25, ge=0, le=1)
    mode: Literal["trinary", "scale", "raw"] = "trinary"


def occupancy_classes(pixels: np.ndarray, meta: MapYaml) -> tuple[np.ndarray, np.ndarray]:
    """(free, occupied) bool masks from map pixel values, as Nav2's map_server classifies them.

    Examples
    --------
    >>> meta = MapYaml(image="m.pgm", resolution=0.05, origin=[0, 0], occupied_thresh=0.2, free_thresh=0.6)
    >>> free, occupied = occupancy_classes(np.array([[0, 160, 254]]), meta)
    >>> free.tolist(), occupied.tolist()   # occupied_thresh < free_thresh: occupied wins
    ([[False, False, True]], [[True, True, False]])
    """
    shade = pixels.astype(np.float64) / 255.0
    if meta.mode == "raw":
        percent = np.round(shade * 255.0)
        return percent == 0, percent == 100
    p = shade if meta.negate else 1.0 - shade
    occupied = meta.occupied_thresh < p
    return ~occupied & (p < meta.free_thresh), occupied


def _gray(im: Image.Image) -> np.ndarray:
    """Pixel values 0..255; colour images use the (unrounded) mean of R, G, B as map_server does."""
    if im.mode in ("1", "L", "LA", "I", "I;16", "F"):
        return np.asarray(im.convert("L"))
    return np.asarray(im.convert("RGB"), dtype=np.float64).mean(axis=2)


def load_rosmap(path: str | Path, *, progress: Any = None, cache: bool = True) -> Scene:
    """Read a map_server YAML and its image into a pre-rasterised scene.

    All occupied pixels form one object of family ``"Occupied (map)"`` so that repulsive fields
    and clearance reports still have something to name. ``progress`` and ``cache`` are accepted
    for symmetry with the other readers. Files are read bounded (:mod:`bimnav._readers`).
    """
    p = Path(path)
    data = parse_yaml(decode_text(read_bytes(p, "the map YAML"), p.name), p.name)
    if not isinstance(data, dict):
        raise InputError(f"{p.name} is not a ROS map YAML (expected keys image, resolution, origin)")
    try:
        meta = MapYaml.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(x) for x in err["loc"])
        raise InputError(f"{p.name}: map field {where}: {err['msg']}",
                         "see the map_server YAML format (image, resolution, origin, ...)") from None
    if not all(math.isfinite(v) for v in meta.origin):
        raise InputError(f"{p.name}: origin must be finite numbers")
    if len(meta.origin) == 3 and abs(meta.origin[2]) > 1e-9:
        raise UnsupportedFormatError(f"{p.name}: a rotated map origin (yaw {meta.origin[2]}) is not supported",
                                     "re-export the map with yaw 0")
    image_path = (p.parent / meta.image) if not Path(meta.image).is_absolute() else Path(meta.image)
    if not image_path.exists():
        raise InputError(f"{p.name} points at a missing image {meta.image!r}", f"expected it at {image_path}")
    check_regular(image_path, "the map image", MAX_IMAGE_BYTES, "MAX_IMAGE_BYTES")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # the size is checked below
            with Image.open(image_path) as im:
                if im.width * im.height > MAX_CELLS:
                    raise ResourceLimitError(f"{meta.image} has {im.width} x {im.height} pixels, over the MAX_CELLS "
                                             f"limit of {MAX_CELLS / 1e6:.0f} M cells", "downsample the map")
                pixels = _gray(im)
    except Image.DecompressionBombError:
        raise ResourceLimitError(f"{meta.image} is too large to plan on (over the MAX_CELLS limit)") from None
    except (UnidentifiedImageError, OSError, SyntaxError) as exc:
        raise InputError(f"cannot read map image {meta.image!r}: {exc}") from None
    free, occupied = occupancy_classes(pixels, meta)
    if not free.any():
        raise StoreyError(f"{p.name} has no walkable (free) cell",
                          "check negate, free_thresh and occupied_thresh against the image")
    obstacle = SceneObject(id=0, family="Occupied (map)", role="obstacle", name="map obstacles",
                           description=f"occupied cells of {p.name}")
    labels = np.where(occupied, 0, NO_OBJECT).astype(np.int32)
    grid = Grid(resolution=meta.resolution, origin=(meta.origin[0], meta.origin[1]), walkable=free,
                labels=labels, objects=[obstacle],
                metadata={"source": str(p), "unknown_cells": int((~free & ~occupied).sum())})
    return Scene(objects=[obstacle], source=str(p), format="rosmap", raster=grid,
                 metadata={"map": meta.model_dump()})
