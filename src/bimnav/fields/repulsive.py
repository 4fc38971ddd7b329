"""Per-object repulsive potentials ``k_rep * c_i * exp(-D_i / decay)``, summed over objects."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy import ndimage


def repulsive_reach(k_rep: float, coefficient: float, decay: float, epsilon: float) -> float:
    """Distance in metres beyond which an object's term falls below ``epsilon``.

    Examples
    --------
    >>> round(repulsive_reach(1.0, 0.5, 0.5, 1e-3), 3)
    3.107
    """
    strength = k_rep * coefficient
    if strength <= epsilon:
        return 0.0
    return decay * math.log(strength / epsilon)


def _bounding_boxes(labels: np.ndarray, ids: np.ndarray) -> dict[int, tuple[slice, slice]]:
    """Bounding slices of each label value in ``ids`` (one pass with ndimage.find_objects)."""
    shifted = np.where(labels >= 0, labels + 1, 0)
    boxes = ndimage.find_objects(shifted)
    return {int(i): boxes[i] for i in ids if i < len(boxes) and boxes[i] is not None}


def repulsive_field(labels: np.ndarray, coefficients: Mapping[int, float], resolution: float, *,
                    k_rep: float = 1.0, decay: float = 0.5, epsilon: float = 1e-3) -> np.ndarray:
    """Sum over objects of ``k_rep * c_i * exp(-D_i / decay)``.

    Parameters
    ----------
    labels
        Object id per cell (-1 for none), as :attr:`bimnav.grid.Grid.labels`.
    coefficients
        ``{object id: c_i}``; objects not listed emit nothing. ``c_i`` is the object's danger
        coefficient (the paper's scaling factor, 0.5 when nothing else is known).
    resolution
        Metres per cell.
    k_rep, decay, epsilon
        Strength, decay length ``lambda`` in metres, and the value below which a term is cut
        off: each object's distance transform is computed only in a window of
        :func:`repulsive_reach` around it (one compiled pass over all objects), so many
        objects on a big floor stay cheap.

    Returns
    -------
    ndarray of float32
        The summed potential; ``D_i`` is the distance in metres from a cell centre to the
        nearest cell of object i (0 on the object).

    Examples
    --------
    >>> lab = np.full((1, 5), -1); lab[0, 0] = 7
    >>> np.round(repulsive_field(lab, {7: 1.0}, 1.0, decay=1.0).astype(float), 3).tolist()
    [[1.0, 0.368, 0.135, 0.05, 0.018]]
    """
    field = np.zeros(labels.shape, dtype=np.float32)
    ids = np.array([i for i, c in coefficients.items() if c > 0], dtype=np.int64)
    if ids.size == 0:
        return field
    boxes = _bounding_boxes(labels, ids)
    rows, cols = labels.shape
    order, windows, strengths, reaches = [], [], [], []
    for obj_id, (rs, cs) in boxes.items():
        c = float(coefficients[obj_id])
        reach = repulsive_reach(k_rep, c, decay, epsilon)
        pad = math.ceil(reach / resolution)
        order.append(obj_id)
        windows.append((max(0, rs.start - pad), min(rows, rs.stop + pad), max(0, cs.start - pad), min(cols, cs.stop + pad)))
        strengths.append(k_rep * c)
        reaches.append(reach)
    if order:
        from ._repulsive_kernel import add_object_terms

        # one compiled pass: each object's exact EDT in its own window (no Python per object)
        add_object_terms(np.ascontiguousarray(labels), np.array(order, np.int64), np.array(windows, np.int64),
                         np.array(strengths, np.float64), np.array(reaches, np.float64), float(resolution),
                         float(decay), field)
    return field
