import numpy as np
import pytest

from bimnav.floorplan import clearance_map
from bimnav.grid import Grid
from bimnav.metrics import average_distance_to_obstacle, closest_approaches, path_length_cells, path_metrics
from bimnav.scene import SceneObject


def corridor():
    """A 7 x 9 grid at 1 m: walls on the top and bottom rows, an object (id 0) at (3, 6)."""
    walk = np.ones((7, 9), bool)
    walk[[0, 6], :] = False
    labels = np.full((7, 9), -1)
    labels[3, 6] = 0
    walk[3, 6] = False
    return Grid(1.0, (0.0, 0.0), walk, labels, objects=[SceneObject(0, "Grinder")])


def test_ado_by_hand():
    g = corridor()
    clear = clearance_map(g.walkable, 1.0)
    path = np.array([[3, 0], [3, 1], [3, 2], [2, 3]])
    # distances to the nearest non-walkable cell, by hand: (3,0): the map edge counts as a wall -> 1;
    # (3,1): 2 (edge at col -1 is 2 away; walls rows 0/6 are 3 away); (3,2): 3; (2,3): 2 (wall row 0)
    assert clear[3, 0] == 1 and clear[3, 1] == 2 and clear[3, 2] == 3 and clear[2, 3] == 2
    assert average_distance_to_obstacle(path, clear) == pytest.approx((1 + 2 + 3 + 2) / 4)
    m = path_metrics(g, path, clear)
    assert m["min_clearance_m"] == 1
    assert m["path_length_m"] == pytest.approx(2 + np.sqrt(2))


def test_closest_approach_per_object():
    g = corridor()
    path = np.array([[3, 2], [3, 3], [2, 4], [1, 5]])
    rows = closest_approaches(g, path, [0], {0: 0.9})
    assert len(rows) == 1
    assert rows[0]["family"] == "Grinder" and rows[0]["danger"] == 0.9
    assert rows[0]["closest_m"] == pytest.approx(np.hypot(1, 2), abs=1e-4)  # (2,4)->(3,6), rounded to 0.1 mm


def test_length_of_short_paths():
    assert path_length_cells(np.zeros((0, 2), int)) == 0
    assert path_length_cells(np.array([[0, 0]])) == 0
