import math

import numpy as np
import pytest
from scipy import ndimage

from bimnav.fields import FieldParams, attractive_field, build_fields, repulsive_field, repulsive_reach, smooth
from bimnav.search import geodesic_distance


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


def rooms_labels() -> np.ndarray:
    """Two rooms split by a wall (object 0) with a door gap at the bottom, a pillar (object 1) in the right one."""
    labels = np.full((40, 60), -1)
    labels[:32, 29:31] = 0
    labels[10:14, 44:48] = 1
    return labels


def test_geodesic_attraction_has_no_minimum_but_the_goal():
    """The classic potential-field failure: a straight-line pull has a minimum behind a wall."""
    labels = rooms_labels()
    free = labels < 0
    goal = (5, 50)
    for params, expect_minima in ((FieldParams(), False), (FieldParams(attraction="euclidean"), True)):
        f = build_fields(labels, goal, {0: 0.5, 1: 0.9}, 0.1, params, walkable=free)
        total = np.where(free, f.total, np.inf)
        padded = np.pad(total, 1, constant_values=np.inf)
        neighbours = np.stack([padded[1 + dr : 41 + dr, 1 + dc : 61 + dc]
                               for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc])  # fmt: skip
        minima = free & (total <= neighbours.min(axis=0))
        minima[goal] = False
        assert bool(minima.any()) == expect_minima


def test_geodesic_attraction_is_half_k_att_times_the_walk():
    labels = rooms_labels()
    free = labels < 0
    f = build_fields(labels, (5, 50), {0: 0.5}, 0.1, FieldParams(detour_weight=0.0, k_att=3.0), walkable=free)
    walk = geodesic_distance(free, (5, 50)) * 0.1
    np.testing.assert_allclose(f.goal_distance[free], walk[free], rtol=1e-5)
    np.testing.assert_allclose(f.attractive, 1.5 * f.goal_distance, rtol=1e-6)
    assert f.goal_distance[5, 10] > 1.5 * 4.0  # round the wall, through the gap: far more than 4 m straight
    assert f.reached[free].all() and not f.reached[~free].any()
    assert (f.walk_length == f.goal_distance).all()


def test_detour_weight_prices_danger_along_the_walk():
    labels = rooms_labels()
    free = labels < 0
    plain = build_fields(labels, (5, 50), {0: 0.5, 1: 0.9}, 0.1, FieldParams(detour_weight=0.0), walkable=free)
    weighted = build_fields(labels, (5, 50), {0: 0.5, 1: 0.9}, 0.1, FieldParams(detour_weight=2.0), walkable=free)
    assert (weighted.goal_distance[free] >= plain.goal_distance[free] - 1e-5).all()
    assert (weighted.walk_length[free] >= plain.walk_length[free] - 1e-5).all()
    assert (weighted.goal_distance[free] >= weighted.walk_length[free] - 1e-5).all()
    assert weighted.goal_distance[35, 5] > plain.goal_distance[35, 5] * 1.05


def test_cells_the_walk_cannot_reach_stay_finite_and_far():
    labels = rooms_labels()
    labels[32:, 29:31] = 0  # close the door: the left room is cut off
    free = labels < 0
    f = build_fields(labels, (5, 50), {0: 0.5}, 0.1, FieldParams(), walkable=free)
    assert np.isfinite(f.total).all()
    left = f.goal_distance[:, :29]
    assert (left > f.goal_distance[f.reached].max()).all() and not f.reached[:, :29].any()


def test_euclidean_attraction_is_the_papers_straight_line():
    labels = rooms_labels()
    f = build_fields(labels, (5, 50), {0: 0.5}, 0.1, FieldParams(attraction="euclidean"))
    np.testing.assert_allclose(f.attractive, attractive_field(labels.shape, (5, 50), 0.1), atol=1e-6)
    assert f.reached is None
