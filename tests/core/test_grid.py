import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bimnav.errors import InputError, MissionError
from bimnav.grid import Grid


def make(rows=4, cols=6, res=0.5, origin=(1.0, 2.0)):
    return Grid(res, origin, np.ones((rows, cols), bool), np.full((rows, cols), -1))


def test_row_zero_is_the_top_row_like_map_server():
    g = make()
    # lower-left cell is the last row, first column
    assert g.world_to_cell((1.01, 2.01)).tolist() == [3, 0]
    # upper-right cell is row 0, last column
    assert g.world_to_cell((3.99, 3.99)).tolist() == [0, 5]
    assert g.cell_to_world((0, 0)).tolist() == [1.25, 3.75]
    assert g.extent == (1.0, 4.0, 2.0, 4.0)


@settings(max_examples=200, deadline=None)
@given(rows=st.integers(1, 300), cols=st.integers(1, 300), res=st.floats(0.01, 2.0),
       ox=st.floats(-1e4, 1e4), oy=st.floats(-1e4, 1e4), data=st.data())
def test_cell_world_round_trip(rows, cols, res, ox, oy, data):
    g = Grid(res, (ox, oy), np.ones((rows, cols), bool), np.full((rows, cols), -1))
    rc = np.array([[data.draw(st.integers(0, rows - 1)), data.draw(st.integers(0, cols - 1))] for _ in range(5)])
    assert (g.world_to_cell(g.cell_to_world(rc)) == rc).all()


def test_cell_of_rejects_off_map_and_nan():
    g = make()
    with pytest.raises(MissionError, match="off the map"):
        g.cell_of((0.0, 0.0), "start")
    with pytest.raises(MissionError, match="finite"):
        g.cell_of((float("nan"), 2.5), "goal")


@pytest.mark.parametrize("res", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_resolution_is_refused(res):
    with pytest.raises(InputError):
        make(res=res)
