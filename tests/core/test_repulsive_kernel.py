"""The compiled per-object field equals scipy's windowed EDT, object by object, on random layouts."""

import math

import numpy as np
from scipy import ndimage

from bimnav.fields import repulsive_field, repulsive_reach


def _scipy_reference(labels, coefficients, resolution, k_rep=1.0, decay=0.5, epsilon=1e-3):
    field = np.zeros(labels.shape, dtype=np.float32)
    rows, cols = labels.shape
    for obj_id, c in coefficients.items():
        if c <= 0 or not (labels == obj_id).any():
            continue
        rr, cc = np.nonzero(labels == obj_id)
        reach = repulsive_reach(k_rep, c, decay, epsilon)
        pad = math.ceil(reach / resolution)
        r0, r1 = max(0, rr.min() - pad), min(rows, rr.max() + 1 + pad)
        c0, c1 = max(0, cc.min() - pad), min(cols, cc.max() + 1 + pad)
        dist = ndimage.distance_transform_edt(labels[r0:r1, c0:c1] != obj_id, sampling=resolution).astype(np.float32)
        term = np.float32(k_rep * c) * np.exp(-dist / np.float32(decay))
        term[dist > reach] = 0.0
        field[r0:r1, c0:c1] += term
    return field


def test_compiled_field_equals_scipy_windowed_edt():
    rng = np.random.default_rng(7)
    for _ in range(40):
        labels = np.full((int(rng.integers(3, 70)), int(rng.integers(3, 70))), -1, np.int64)
        for k in range(int(rng.integers(1, 8))):
            labels[rng.random(labels.shape) < rng.uniform(0.001, 0.08)] = k
        coefficients = {k: float(rng.choice([0.0, rng.uniform(0.05, 1.0)])) for k in range(9)}
        resolution = float(rng.choice([0.05, 0.1, 0.25]))
        decay = float(rng.uniform(0.1, 1.0))
        expected = _scipy_reference(labels, coefficients, resolution, decay=decay)
        got = repulsive_field(labels, coefficients, resolution, decay=decay)
        assert got.dtype == np.float32
        np.testing.assert_allclose(got, expected, rtol=0, atol=2e-6)


def test_one_cell_objects_and_full_rows():
    labels = np.full((9, 9), -1)
    labels[4, :] = 0  # a wall across the grid
    labels[0, 0] = 1
    got = repulsive_field(labels, {0: 1.0, 1: 0.5}, 1.0, decay=1.0)
    np.testing.assert_allclose(got, _scipy_reference(labels, {0: 1.0, 1: 0.5}, 1.0, decay=1.0), atol=2e-6)
