"""How danger ratings become field scales: used as they are, or scaled the way the paper does."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from bimnav.errors import InputError

NORMALIZE_MODES = ("none", "paper")
PAPER_TOTAL = 0.5


def normalize_scales(ratings: npt.ArrayLike, mode: str | None = None,
                     total: float = PAPER_TOTAL) -> npt.NDArray[np.float64]:
    """Field scales for per-family ``ratings`` in [0, 1].

    ``mode`` None/"none" keeps each rating as its family's scale. ``"paper"`` multiplies all of
    them by one factor so that their sum is at most ``total`` (0.5 in the paper); ratings whose
    sum is already below it are kept. Ratios between families are preserved either way.

    >>> normalize_scales(np.array([0.2, 0.5, 0.8, 0.9]), "paper").round(4).tolist()
    [0.0417, 0.1042, 0.1667, 0.1875]
    >>> normalize_scales(np.array([0.2, 0.1]), "paper").tolist()
    [0.2, 0.1]
    """
    values = np.asarray(ratings, dtype=np.float64)
    if mode is None or mode == "none":
        return values.copy()
    if mode != "paper":
        raise InputError(f"Unknown normalisation {mode!r}.", hint="use 'none' or 'paper'")
    s = float(values.sum())
    return values * (total / s) if s > total else values.copy()
