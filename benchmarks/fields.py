"""Field-build timing: every per-object repulsive field plus smoothing, against one full-grid EDT.

The floor's obstacles are cut into objects along a 10 x 10 block grid (walls fall into
segments, as an IFC model splits them) and the 50 largest pieces emit, each with a danger
coefficient, with the default parameters (k_rep 1, lambda 0.3 m, smoothing sigma 0.5 m at
5 cm cells). ``repulsive+smoothing`` is the part the issue's target names;
``fields-build`` is all of :func:`bimnav.fields.build_fields`, the danger-weighted walking
distance of the attraction included.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy import ndimage

from .grids import Case

N_OBJECTS = 50
BLOCKS = 10
RESOLUTION = 0.05


def object_labels(walkable: np.ndarray, n_objects: int = N_OBJECTS, blocks: int = BLOCKS) -> np.ndarray:
    """Labels of the ``n_objects`` largest obstacle pieces (-1 elsewhere), ids 0..n-1, deterministic."""
    rows, cols = walkable.shape
    block = (np.arange(rows)[:, None] * blocks // rows) * blocks + np.arange(cols)[None, :] * blocks // cols
    pieces, count = ndimage.label(~walkable)
    key = np.where(pieces > 0, (pieces - 1) * blocks * blocks + block, -1)
    values, inverse, sizes = np.unique(key, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(key.shape)
    order = [i for i in np.argsort(-sizes, kind="stable") if values[i] >= 0][:n_objects]
    lut = np.full(len(values), -1, dtype=np.int32)
    lut[order] = np.arange(len(order), dtype=np.int32)
    return lut[inverse]


def bench_fields(case: Case, repeat: int = 5) -> list[dict]:
    """Median time of the field build (50 objects + smoothing) and of one full-grid EDT."""
    from bimnav.fields import FieldParams, build_fields, repulsive_field, smooth

    labels = object_labels(case.walkable)
    coefficients = {i: 0.2 + 0.7 * (i % 5) / 4 for i in range(int(labels.max()) + 1)}
    params = FieldParams()

    def repulsion():
        rep = repulsive_field(labels, coefficients, RESOLUTION, k_rep=params.k_rep, decay=params.decay_m,
                              epsilon=params.epsilon)  # fmt: skip
        smooth(rep, params.smoothing_sigma_m, RESOLUTION)

    def fields():
        build_fields(labels, case.goal, coefficients, RESOLUTION, params, walkable=case.walkable)

    def edt():
        ndimage.distance_transform_edt(case.walkable)

    timings = {}
    for name, step in (("repulsive+smoothing", repulsion), ("fields-build", fields), ("full-grid-edt", edt)):
        step()
        samples = []
        for _ in range(repeat):
            t = time.perf_counter()
            step()
            samples.append(time.perf_counter() - t)
        timings[name] = statistics.median(samples)
    rows = [{"kind": "plan", "case": case.name, "planner": name, "model": "fields", "median_s": s, "min_s": s,
             "found": True, "length": 0.0, "expansions": -1} for name, s in timings.items()]
    rows.append({"kind": "ratio", "case": case.name, "ratio": f"{len(coefficients)} object fields + smoothing / EDT",
                 "value": timings["repulsive+smoothing"] / timings["full-grid-edt"], "target": 2.0})
    rows.append({"kind": "ratio", "case": case.name, "ratio": "all fields, attraction too / EDT",
                 "value": timings["fields-build"] / timings["full-grid-edt"], "target": None})
    return rows
