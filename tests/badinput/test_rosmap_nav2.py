"""The ROS-map reader against a direct transcription of Nav2 map_server's decision order.

``nav2_map_server/src/map_io.cpp`` (``loadMapFromFile``), for a pixel without alpha::

    shade = mean(R, G, B) / 255            # a grey pixel: its value / 255
    occ = negate ? shade : 1.0 - shade
    Trinary: if (occupied_thresh < occ) OCCUPIED  else if (occ < free_thresh) FREE  else UNKNOWN
    Scale:   if (occupied_thresh < occ) OCCUPIED  else if (occ < free_thresh) FREE
             else rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100)   # a cost
    Raw:     p = round(shade * 255); 0 <= p <= 100 ? p : UNKNOWN                      # negate ignored

bimnav walks only FREE (0) cells; OCCUPIED (100) cells are its obstacles.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from bimnav.io.rosmap import MapYaml, load_rosmap, occupancy_classes

FREE, OCCUPIED, UNKNOWN = 0, 100, -1


def map_server_cell(value: float, mode: str, negate: int, occupied_thresh: float, free_thresh: float) -> int:
    """One pixel as map_server classifies it (transcribed, branch for branch)."""
    shade = value / 255.0
    occ = shade if negate else 1.0 - shade
    if mode == "trinary":
        if occupied_thresh < occ:
            return OCCUPIED
        elif occ < free_thresh:
            return FREE
        return UNKNOWN
    if mode == "scale":
        if occupied_thresh < occ:
            return OCCUPIED
        elif occ < free_thresh:
            return FREE
        cost = int(np.rint((occ - free_thresh) / (occupied_thresh - free_thresh) * 100.0)) \
            if occupied_thresh != free_thresh else 0
        return min(max(cost, 1), 99)  # strictly between FREE and OCCUPIED: neither for bimnav
    percent = math.floor(shade * 255 + 0.5)  # std::round: half away from zero (values are >= 0)
    return percent if FREE <= percent <= OCCUPIED else UNKNOWN


thresholds = st.floats(min_value=0.0, max_value=1.0, allow_nan=False)
modes = st.sampled_from(["trinary", "scale", "raw"])


@settings(max_examples=300, deadline=None)
@given(pixels=st.lists(st.integers(0, 255), min_size=1, max_size=64), mode=modes, negate=st.integers(0, 1),
       occupied=thresholds, free=thresholds)
def test_classes_match_map_server(pixels, mode, negate, occupied, free):
    meta = MapYaml(image="m.pgm", resolution=0.05, origin=[0.0, 0.0], negate=negate, occupied_thresh=occupied,
                   free_thresh=free, mode=mode)
    is_free, is_occupied = occupancy_classes(np.array([pixels], dtype=np.uint8), meta)
    expected = [map_server_cell(v, mode, negate, occupied, free) for v in pixels]
    assert is_free[0].tolist() == [c == FREE for c in expected]
    assert is_occupied[0].tolist() == [c == OCCUPIED for c in expected]


@settings(max_examples=200, deadline=None)
@given(rgb=st.lists(st.tuples(st.integers(0, 255), st.integers(0, 255), st.integers(0, 255)), min_size=1,
                    max_size=32), negate=st.integers(0, 1), occupied=thresholds, free=thresholds)
def test_colour_pixels_use_the_unrounded_mean(rgb, negate, occupied, free):
    from PIL import Image

    from bimnav.io.rosmap import _gray

    meta = MapYaml(image="m.png", resolution=0.05, origin=[0.0, 0.0], negate=negate, occupied_thresh=occupied,
                   free_thresh=free)
    im = Image.fromarray(np.array([rgb], dtype=np.uint8), "RGB")
    is_free, is_occupied = occupancy_classes(_gray(im), meta)
    expected = [map_server_cell(sum(c) / 3.0, "trinary", negate, occupied, free) for c in rgb]
    assert is_free[0].tolist() == [c == FREE for c in expected]
    assert is_occupied[0].tolist() == [c == OCCUPIED for c in expected]


@settings(max_examples=40, deadline=None)
@given(pixels=st.lists(st.integers(0, 255), min_size=12, max_size=12), negate=st.integers(0, 1),
       occupied=thresholds, free=thresholds, mode=st.sampled_from(["trinary", "scale"]))
def test_a_real_map_file_reads_like_map_server(tmp_path_factory, pixels, negate, occupied, free, mode):
    """End to end through the YAML and PGM files: the walkable mask is map_server's FREE cells."""
    folder = tmp_path_factory.mktemp("map")
    grid = np.array(pixels, dtype=np.uint8).reshape(3, 4)
    grid[0, 0] = 0 if negate else 254  # at least one cell free for any thresholds > 0.004
    (folder / "m.pgm").write_bytes(b"P5\n4 3\n255\n" + grid.tobytes())
    (folder / "m.yaml").write_text(f"image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: {negate}\n"
                                   f"occupied_thresh: {occupied!r}\nfree_thresh: {free!r}\nmode: {mode}\n")
    expected = np.array([[map_server_cell(v, mode, negate, occupied, free) for v in row] for row in grid])
    if not (expected == FREE).any():
        return  # bimnav refuses a map with no free cell (a StoreyError), tested in the corpus
    scene = load_rosmap(folder / "m.yaml")
    # bimnav's grid keeps the image's rows: row 0 is the top of the map (the largest y)
    assert (scene.raster.walkable == (expected == FREE)).all()
    assert ((scene.raster.labels >= 0) == (expected == OCCUPIED)).all()


def test_occupied_below_free_is_occupied_first():
    """The issue's case: occupied_thresh 0.3 < free_thresh 0.5, a pixel with occ 0.4 is a wall."""
    meta = MapYaml(image="m.pgm", resolution=0.05, origin=[0.0, 0.0], occupied_thresh=0.3, free_thresh=0.5)
    is_free, is_occupied = occupancy_classes(np.array([[153]]), meta)  # occ = 1 - 153/255 = 0.4
    assert not is_free[0, 0] and is_occupied[0, 0]
    assert map_server_cell(153, "trinary", 0, 0.3, 0.5) == OCCUPIED
