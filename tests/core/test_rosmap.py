import numpy as np
import pytest
import yaml
from PIL import Image

import bimnav
from bimnav.errors import InputError, UnsupportedFormatError


def write_map(tmp_path, pixels, **meta):
    Image.fromarray(np.asarray(pixels, dtype=np.uint8)).save(tmp_path / "m.pgm")
    doc = {"image": "m.pgm", "resolution": 0.1, "origin": [-1.0, 2.0, 0.0], "negate": 0,
           "occupied_thresh": 0.65, "free_thresh": 0.25, "mode": "trinary", **meta}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path / "m.yaml"


def test_trinary_classification_and_origin_like_nav2(tmp_path):
    # 254 = free, 0 = occupied, 205 = unknown (what map_saver writes, with free_thresh 0.196)
    px = np.full((3, 4), 254)
    px[0, 0] = 0
    px[2, 3] = 205
    g = bimnav.floorplan(bimnav.load(write_map(tmp_path, px, free_thresh=0.196)))
    assert g.resolution == 0.1 and g.origin == (-1.0, 2.0)
    assert not g.walkable[0, 0] and g.labels[0, 0] == 0
    assert not g.walkable[2, 3] and g.labels[2, 3] == -1  # unknown: not walkable, no object
    assert g.walkable.sum() == 10
    # row 0 is the top of the image: its world y is origin_y + (rows - 0.5) * res
    assert g.cell_to_world((0, 0)).tolist() == pytest.approx([-0.95, 2.25])


def test_negate_and_raw_modes(tmp_path):
    px = np.array([[0, 255, 100]])
    g = bimnav.floorplan(bimnav.load(write_map(tmp_path, px, negate=1)))
    assert g.walkable.tolist() == [[True, False, False]]
    g = bimnav.floorplan(bimnav.load(write_map(tmp_path, px, mode="raw")))
    assert g.walkable.tolist() == [[True, False, False]] and g.labels[0, 2] == 0


@pytest.mark.parametrize("meta, message", [
    ({"resolution": 0}, "resolution"),
    ({"resolution": -0.05}, "resolution"),
    ({"image": "missing.pgm"}, "missing image"),
    ({"origin": [0.0]}, "origin"),
    ({"mode": "colour"}, "mode"),
])
def test_bad_map_yaml(tmp_path, meta, message):
    with pytest.raises(InputError, match=message):
        bimnav.load(write_map(tmp_path, np.full((2, 2), 254), **meta))


def test_rotated_origin_is_refused(tmp_path):
    with pytest.raises(UnsupportedFormatError, match="yaw"):
        bimnav.load(write_map(tmp_path, np.full((2, 2), 254), origin=[0, 0, 0.3]))


def test_not_yaml_and_not_an_image(tmp_path):
    (tmp_path / "x.yaml").write_text("image: [unclosed")
    with pytest.raises(InputError, match="YAML"):
        bimnav.load(tmp_path / "x.yaml")
    (tmp_path / "m.pgm").write_bytes(b"not an image")
    (tmp_path / "y.yaml").write_text(yaml.safe_dump({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0]}))
    with pytest.raises(InputError, match="cannot read map image"):
        bimnav.load(tmp_path / "y.yaml")
