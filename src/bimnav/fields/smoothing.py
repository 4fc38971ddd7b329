"""Gaussian smoothing of a field, with sigma in metres."""

from __future__ import annotations

import numpy as np
from scipy import ndimage


def smooth(field: np.ndarray, sigma_m: float, resolution: float) -> np.ndarray:
    """Convolve ``field`` with a Gaussian of standard deviation ``sigma_m`` metres.

    ``sigma_m <= 0`` returns a copy. Edges use the nearest value, so a field is not pulled
    down at the border of the map.

    Examples
    --------
    >>> f = np.zeros((9, 9), np.float32); f[4, 4] = 1.0
    >>> round(float(smooth(f, 1.0, 1.0).sum()), 3)
    1.0
    """
    if sigma_m <= 0:
        return field.astype(np.float32, copy=True)
    out = ndimage.gaussian_filter(field.astype(np.float32, copy=False), sigma=sigma_m / resolution,
                                  mode="nearest", truncate=3.0)
    return out.astype(np.float32, copy=False)
