"""Field rules that earlier mutations of the code survived: each test here fails if the rule is dropped.

* an open door is a passage: it emits no repulsion (only closed doors and obstacles do);
* smoothing keeps the border value (``mode="nearest"``), so a field is not pulled down at the map edge;
* a danger coefficient is clamped to [0, 1] whatever the mapping says.
"""

from __future__ import annotations

import numpy as np
import pytest

import bimnav
from bimnav.fields import emitter_labels, object_coefficients, smooth
from bimnav.io.scene_json import parse_scene


def _room_with_door(state: str):
    """Two rooms joined by a door in a wall, with a grinder in the left room."""
    scene = parse_scene({
        "floor": [{"points": [[0, 0], [8, 0], [8, 3], [0, 3]]}],
        "obstacles": [
            {"family": "Wall", "shape": "rectangle", "center": [4.0, 0.6], "size": [0.2, 1.2]},
            {"family": "Wall", "shape": "rectangle", "center": [4.0, 2.4], "size": [0.2, 1.2]},
            {"family": "Grinder", "shape": "rectangle", "center": [1.5, 1.5], "size": [0.4, 0.4]},
        ],
        "doors": [{"name": "D1", "family": "Door", "shape": "rectangle", "center": [4.0, 1.5], "size": [0.2, 0.6]}],
    })
    return bimnav.floorplan(scene, resolution=0.05, door_states={"D1": state})


def test_open_doors_emit_nothing_and_closed_doors_do():
    open_grid = _room_with_door("open")
    door = next(o.id for o in open_grid.objects if o.role == "door")
    assert (open_grid.labels == door).any()
    assert not (emitter_labels(open_grid) == door).any()
    assert door not in object_coefficients(open_grid, None)
    closed_grid = _room_with_door("closed")
    assert (emitter_labels(closed_grid) == door).any()
    assert object_coefficients(closed_grid, None)[door] == 0.5


def test_smoothing_keeps_the_border_value():
    field = np.ones((20, 20), np.float32)
    out = smooth(field, 0.5, 0.05)
    np.testing.assert_allclose(out, 1.0, rtol=1e-6)  # zero padding would pull the rim towards 0
    ramp = np.tile(np.linspace(0, 1, 30, dtype=np.float32), (30, 1))
    edge = smooth(ramp, 0.2, 0.05)
    assert edge[:, -1].min() > 0.9


@pytest.mark.parametrize("given, expected", [(5.0, 1.0), (-2.0, 0.0), (0.7, 0.7)])
def test_coefficients_are_clamped_to_the_unit_interval(given, expected):
    grid = _room_with_door("open")
    grinder = next(o.id for o in grid.objects if o.family == "Grinder")
    assert object_coefficients(grid, {"Grinder": given})[grinder] == pytest.approx(expected)
