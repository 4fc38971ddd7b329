import math

import numpy as np
import pytest
from scipy import ndimage

from bimnav.fields import FieldParams, attractive_field, build_fields, repulsive_field, repulsive_reach, smooth


def test_repulsive_values_follow_the_formula_at_known_distances():
    labels = np.full((1, 41), -1)
    labels[0, 0] = 3
    res, k, lam, c = 0.1, 2.0, 0.5, 0.7
    field = repulsive_field(labels, {3: c}, res, k_rep=k, decay=lam, epsilon=1e-6)
    for cells in (0, 1, 5, 10, 20, 40):
        d = cells * res
        assert field[0, cells] == pytest.approx(k * c * math.exp(-d / lam), rel=1e-5)


def test_windowed_field_equals_full_grid_sum_within_epsilon():
    rng = np.random.default_rng(4)
    labels = np.full((300, 400), -1, dtype=np.int32)
    coeffs = {}
    for i in range(25):
        r, c = rng.integers(0, 290), rng.integers(0, 390)
        labels[r:r + rng.integers(2, 10), c:c + rng.integers(2, 10)] = i
        coeffs[i] = float(rng.uniform(0.1, 1.0))
    eps, res = 1e-3, 0.05
    fast = repulsive_field(labels, coeffs, res, k_rep=1.0, decay=0.4, epsilon=eps)
    full = np.zeros(labels.shape)
    for i, c in coeffs.items():
        if (labels == i).any():
            d = ndimage.distance_transform_edt(labels != i) * res
            full += c * np.exp(-d / 0.4)
    # each object's dropped tail is below epsilon
    assert np.abs(fast - full).max() <= eps * len(coeffs)
    assert fast.dtype == np.float32


def test_reach_is_where_the_term_drops_below_epsilon():
    reach = repulsive_reach(1.5, 0.8, 0.3, 1e-3)
    assert 1.5 * 0.8 * math.exp(-reach / 0.3) == pytest.approx(1e-3)
    assert repulsive_reach(1.0, 0.0, 0.3, 1e-3) == 0.0


def test_attractive_is_half_k_att_times_distance():
    f = attractive_field((30, 40), (10, 20), 0.25, k_att=3.0)
    assert f[10, 20] == 0
    assert f[13, 24] == pytest.approx(0.5 * 3.0 * 5 * 0.25)


def test_smoothing_preserves_mass_and_spreads():
    f = np.zeros((61, 61), np.float32)
    f[30, 30] = 1.0
    s = smooth(f, 0.5, 0.1)  # sigma = 5 cells
    assert s.sum() == pytest.approx(1.0, rel=1e-3)
    assert s[30, 30] < 0.01 and s[30, 35] > 0
    assert smooth(f, 0.0, 0.1).sum() == 1.0


def test_total_uses_the_standard_sign_by_default_and_the_papers_as_option():
    labels = np.full((20, 20), -1)
    labels[0, 0] = 0
    std = build_fields(labels, (19, 19), {0: 0.5}, 0.1, FieldParams())
    assert std.total[19, 19] < std.total[10, 10], "standard potential falls toward the goal"
    paper = build_fields(labels, (19, 19), {0: 0.5}, 0.1, FieldParams(sign="paper"))
    assert paper.total[19, 19] > paper.total[10, 10], "the paper's literal F_total rises toward the goal"
    np.testing.assert_allclose(paper.total, paper.repulsive_smoothed - paper.attractive, atol=1e-6)
