"""Compiled sum of per-object repulsive terms: one exact windowed EDT per object, no Python per object.

Each object's Euclidean distance transform is computed only inside its window (its bounding
box grown by its reach), exactly as ``scipy.ndimage.distance_transform_edt`` of the window
would: a column pass of 1-D distances, then the lower envelope of parabolas along each row
(Felzenszwalb & Huttenlocher 2012), in squared cells, so the distances are exact.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import _jit  # noqa: F401  (numba cache directory, before any @njit)

_INF = 1e30


@njit(cache=True)
def add_object_terms(labels, ids, windows, strengths, reaches, resolution, decay, field):  # pragma: no cover
    """``field[window] += strength * exp(-D / decay)`` where ``D <= reach`` (metres), for every object.

    ``windows[k] = (r0, r1, c0, c1)``; ``D`` is the distance from a cell centre to the nearest
    cell of label ``ids[k]`` inside that window.
    """
    n_objects = ids.shape[0]
    for k in range(n_objects):
        obj = ids[k]
        r0, r1, c0, c1 = windows[k, 0], windows[k, 1], windows[k, 2], windows[k, 3]
        h = r1 - r0
        w = c1 - c0
        if h <= 0 or w <= 0:
            continue
        strength = strengths[k]
        reach = reaches[k]
        reach_cells2 = (reach / resolution) ** 2
        g = np.empty((h, w), np.float64)
        # column pass: squared 1-D distance to the nearest object cell in the column
        for c in range(w):
            d = _INF
            for r in range(h):
                if labels[r0 + r, c0 + c] == obj:
                    d = 0.0
                elif d < _INF:
                    d += 1.0
                g[r, c] = d
            d = _INF
            for r in range(h - 1, -1, -1):
                if g[r, c] == 0.0:
                    d = 0.0
                elif d < _INF:
                    d += 1.0
                g[r, c] = min(g[r, c], d)
        f = np.empty(w, np.float64)
        v = np.empty(w, np.int64)
        z = np.empty(w + 1, np.float64)
        for r in range(h):
            for c in range(w):
                x = g[r, c]
                f[c] = x * x if x < _INF else _INF
            # lower envelope of the parabolas (c - q)^2 + f[q] over the finite f[q]
            m = -1
            for q in range(w):
                if f[q] >= _INF:
                    continue
                if m < 0:
                    m = 0
                    v[0] = q
                    z[0] = -_INF
                    z[1] = _INF
                    continue
                while True:
                    p = v[m]
                    s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p))
                    if s <= z[m] and m > 0:
                        m -= 1
                    else:
                        break
                if s <= z[m]:  # m == 0 and the new parabola beats it everywhere
                    v[0] = q
                    z[0] = -_INF
                    z[1] = _INF
                    continue
                m += 1
                v[m] = q
                z[m] = s
                z[m + 1] = _INF
            if m < 0:
                continue
            j = 0
            for c in range(w):
                while z[j + 1] < c:
                    j += 1
                q = v[j]
                d2 = (c - q) * (c - q) + f[q]
                if d2 <= reach_cells2:
                    field[r0 + r, c0 + c] += np.float32(strength * math.exp(-math.sqrt(d2) * resolution / decay))
