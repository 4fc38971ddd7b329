"""Binary min-heaps of packed int64 pairs, for the numba kernels.

A heap array has shape ``(queues, capacity, 2)``; entry ``[q, i]`` is ``(key, item)``:

* ``key`` - the priority (a float64) mapped to an int64 with the same order
  (:func:`order_key`), so comparisons are integer compares;
* ``item`` - ``(tie << 32) | cell`` where ``tie`` orders equal keys by *larger* g
  first (:func:`tie_item`) and ``cell`` is the flat cell index (< 2**31).

Entries are ordered by ``(key, item)``. Nothing is decreased or removed in place:
a kernel pushes a fresh entry when a state improves and skips outdated ones when
they reach the top ("lazy deletion"). The kernels never grow a heap themselves:
they return when fewer than 8 free slots remain and the Python driver doubles the
capacity (:func:`grown`). Rebinding arrays inside a numba loop stops LLVM from
keeping their data pointers in registers and made the loop 3-4x slower.
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

from .. import _jit  # noqa: F401  (numba cache directory, before any @njit)

CELL_MASK = (1 << 32) - 1
_MAGNITUDE = (1 << 63) - 1


@intrinsic
def _float64_bits(typingctx, x):  # pragma: no cover - compiled
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.int64))

    return types.int64(types.float64), codegen


@intrinsic
def _float32_bits(typingctx, x):  # pragma: no cover - compiled
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], context.get_value_type(types.int32))

    return types.int32(types.float32), codegen


@njit(cache=True, inline="always")
def order_key(x):  # pragma: no cover - compiled
    """An int64 that sorts like the float64 ``x`` (negative values included)."""
    bits: np.int64 = _float64_bits(x)  # type: ignore[call-arg]  # numba intrinsic: the typing context is implicit
    return bits ^ ((bits >> 63) & _MAGNITUDE)


@njit(cache=True, inline="always")
def tie_item(g, cell):  # pragma: no cover - compiled
    """The item word for ``cell`` reached with cost ``g >= 0``: larger g sorts first."""
    return (np.int64(0x7FFFFFFF - _float32_bits(np.float32(g))) << 32) | cell  # type: ignore[call-arg]  # numba intrinsic


@njit(cache=True, inline="always")
def _before(key_a, item_a, key_b, item_b):  # pragma: no cover - compiled
    # bitwise, not short-circuit: no hard-to-predict branch when keys tie often
    return (key_a < key_b) | ((key_a == key_b) & (item_a < item_b))


@njit(cache=True, inline="always")
def _sift_up(heaps, q, i, key, item):  # pragma: no cover - compiled
    """Place ``(key, item)`` at hole ``i`` of heap ``q`` or above it, moving larger parents down."""
    while i > 0:
        parent = (i - 1) >> 1
        if not _before(key, item, heaps[q, parent, 0], heaps[q, parent, 1]):
            break
        heaps[q, i, 0] = heaps[q, parent, 0]
        heaps[q, i, 1] = heaps[q, parent, 1]
        i = parent
    heaps[q, i, 0] = key
    heaps[q, i, 1] = item


@njit(cache=True, inline="always")
def push(heaps, q, size, key, item):  # pragma: no cover - compiled
    """Insert ``(key, item)`` into heap ``q`` holding ``size`` entries; return the new size."""
    _sift_up(heaps, q, size, key, item)
    return size + 1


@njit(cache=True, inline="always")
def pop(heaps, q, size):  # pragma: no cover - compiled
    """Remove the top of heap ``q`` (read it first at ``[q, 0]``); return the new size.

    Floyd's variant: walk the hole down to a leaf along the smaller children, then
    sift the former last entry up from there (fewer comparisons than the textbook
    sift-down, as in libstdc++'s ``pop_heap``).
    """
    size -= 1
    if size <= 0:
        return 0
    key = heaps[q, size, 0]
    item = heaps[q, size, 1]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and _before(heaps[q, child + 1, 0], heaps[q, child + 1, 1], heaps[q, child, 0], heaps[q, child, 1]):
            child += 1
        heaps[q, i, 0] = heaps[q, child, 0]
        heaps[q, i, 1] = heaps[q, child, 1]
        i = child
    _sift_up(heaps, q, i, key, item)
    return size


def new_heaps(queues: int, capacity: int) -> np.ndarray:
    """Empty heap storage for ``queues`` heaps of ``capacity`` entries each."""
    return np.empty((queues, capacity, 2), dtype=np.int64)


def grown(heaps: np.ndarray) -> np.ndarray:
    """A copy of ``heaps`` with twice the capacity per queue."""
    bigger = new_heaps(heaps.shape[0], 2 * heaps.shape[1])
    bigger[:, : heaps.shape[1]] = heaps
    return bigger


@njit(cache=True)
def push_value(heaps, q, size, key, g, cell):  # pragma: no cover - compiled
    """:func:`push` with a float key and the state's g (for seeding heaps from Python)."""
    return push(heaps, q, size, order_key(key), tie_item(g, cell))


@njit(cache=True)
def heapify(heaps, q, size):  # pragma: no cover - compiled
    """Restore the heap order of ``heaps[q, :size]`` in O(size) (bottom-up sift-down)."""
    for start in range(size // 2 - 1, -1, -1):
        key = heaps[q, start, 0]
        item = heaps[q, start, 1]
        i = start
        while True:
            child = 2 * i + 1
            if child >= size:
                break
            if child + 1 < size and _before(heaps[q, child + 1, 0], heaps[q, child + 1, 1], heaps[q, child, 0], heaps[q, child, 1]):
                child += 1
            if not _before(heaps[q, child, 0], heaps[q, child, 1], key, item):
                break
            heaps[q, i, 0] = heaps[q, child, 0]
            heaps[q, i, 1] = heaps[q, child, 1]
            i = child
        heaps[q, i, 0] = key
        heaps[q, i, 1] = item
