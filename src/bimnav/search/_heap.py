"""A binary min-heap in preallocated numpy arrays, for the numba kernels.

Entries are ``(key, tie, payload)``, ordered by ``key`` then ``tie`` (both
ascending); the kernels store ``tie = -g`` so that among equal keys the state with
the larger g comes out first. Nothing is ever decreased or removed in place: a
kernel pushes a fresh entry when a state improves and skips the outdated ones when
they surface ("lazy deletion"). The payload is the flat cell index (int32), or for
MHA* that index with a version number in the upper 32 bits (int64).

The functions work on one heap given as three equally long 1-D arrays plus its
size; the caller grows the arrays (:func:`grown`) before they fill up.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .. import _jit  # noqa: F401  (numba cache directory, before any @njit)


@njit(cache=True, inline="always")
def _before(key_a: float, tie_a: float, key_b: float, tie_b: float) -> bool:
    return key_a < key_b or (key_a == key_b and tie_a < tie_b)


@njit(cache=True)
def push(keys, ties, payload, size, key, tie, item):  # pragma: no cover - compiled
    """Insert one entry (capacity must allow it); return the new size."""
    i = size
    while i > 0:
        parent = (i - 1) >> 1
        if not _before(key, tie, keys[parent], ties[parent]):
            break
        keys[i] = keys[parent]
        ties[i] = ties[parent]
        payload[i] = payload[parent]
        i = parent
    keys[i] = key
    ties[i] = tie
    payload[i] = item
    return size + 1


@njit(cache=True)
def pop(keys, ties, payload, size):  # pragma: no cover - compiled
    """Remove the top entry (read it first from index 0); return the new size."""
    size -= 1
    if size <= 0:
        return 0
    key = keys[size]
    tie = ties[size]
    item = payload[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and _before(keys[right], ties[right], keys[child], ties[child]):
            child = right
        if not _before(keys[child], ties[child], key, tie):
            break
        keys[i] = keys[child]
        ties[i] = ties[child]
        payload[i] = payload[child]
        i = child
    keys[i] = key
    ties[i] = tie
    payload[i] = item
    return size


@njit(cache=True)
def grown(array, size):  # pragma: no cover - compiled
    """A copy of the 1-D ``array`` with twice the capacity and the first ``size`` items."""
    bigger = np.empty(2 * array.shape[0], array.dtype)
    bigger[:size] = array[:size]
    return bigger


@njit(cache=True)
def grown_rows(array):  # pragma: no cover - compiled
    """A copy of the 2-D ``array`` (one heap per row) with twice as many columns."""
    bigger = np.empty((array.shape[0], 2 * array.shape[1]), array.dtype)
    bigger[:, : array.shape[1]] = array
    return bigger
