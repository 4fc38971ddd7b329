"""Deterministic benchmark grids and missions.

* :func:`office_floor` - rooms from a recursive split of the floor, walls 2-3 cells
  thick, one door gap per wall, desks and cabinets inside the rooms.
* :func:`random_obstacles` - independent random blocked cells (20 % by default).
* :func:`corner_mission` - start and goal in opposite corners of the largest free
  region (4-connected, which is exactly what an 8-connected search without corner
  cutting can reach).

Everything is seeded, so the same call returns the same array on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

ROOM_MIN, ROOM_MAX = 60, 180  # room sides in cells (3-9 m at 5 cm cells)
DOOR_WIDTH = 18  # cells (0.9 m at 5 cm)


@dataclass
class Case:
    """One benchmark mission: a walkable mask and start/goal cells."""

    name: str
    walkable: np.ndarray
    start: tuple[int, int]
    goal: tuple[int, int]

    @property
    def size(self) -> int:
        return int(self.walkable.shape[0])


def office_floor(size: int, seed: int = 0) -> np.ndarray:
    """An office-like ``size x size`` walkable mask (True = free).

    Examples
    --------
    >>> a = office_floor(400); b = office_floor(400)
    >>> a.shape, bool((a == b).all()), bool(0.6 < a.mean() < 0.95)
    ((400, 400), True, True)
    """
    rng = np.random.default_rng(seed)
    free = np.ones((size, size), bool)
    thickness = lambda: int(rng.integers(2, 4))  # noqa: E731 - walls 2 or 3 cells
    t = 3
    free[:t, :] = free[-t:, :] = free[:, :t] = free[:, -t:] = False  # outer walls
    rooms: list[tuple[int, int, int, int]] = []
    _split(free, rng, t, t, size - t, size - t, rooms, thickness)
    for r0, c0, r1, c1 in rooms:
        _furnish(free, rng, r0, c0, r1, c1)
    return free


def _split(free, rng, r0, c0, r1, c1, rooms, thickness) -> None:
    """Recursively split the free box [r0, r1) x [c0, c1) by walls with one door each."""
    height, width = r1 - r0, c1 - c0
    can_cut_rows = height > 2 * ROOM_MIN
    can_cut_cols = width > 2 * ROOM_MIN
    if (height <= ROOM_MAX and width <= ROOM_MAX) or not (can_cut_rows or can_cut_cols):
        rooms.append((r0, c0, r1, c1))
        return
    cut_rows = can_cut_rows and (not can_cut_cols or height >= width)
    t = thickness()
    if cut_rows:
        at = int(rng.integers(r0 + ROOM_MIN, r1 - ROOM_MIN - t))
        free[at : at + t, c0:c1] = False
        door = int(rng.integers(c0 + 2, c1 - DOOR_WIDTH - 2))
        free[at : at + t, door : door + DOOR_WIDTH] = True
        _split(free, rng, r0, c0, at, c1, rooms, thickness)
        _split(free, rng, at + t, c0, r1, c1, rooms, thickness)
    else:
        at = int(rng.integers(c0 + ROOM_MIN, c1 - ROOM_MIN - t))
        free[r0:r1, at : at + t] = False
        door = int(rng.integers(r0 + 2, r1 - DOOR_WIDTH - 2))
        free[door : door + DOOR_WIDTH, at : at + t] = True
        _split(free, rng, r0, c0, r1, at, rooms, thickness)
        _split(free, rng, r0, at + t, r1, c1, rooms, thickness)


def _furnish(free, rng, r0, c0, r1, c1) -> None:
    """Desks and cabinets: rectangles kept a door's width away from the room's walls."""
    margin = DOOR_WIDTH + 4
    if r1 - r0 <= 2 * margin + 8 or c1 - c0 <= 2 * margin + 8:
        return
    for _ in range(int(rng.integers(1, 5))):
        h = int(rng.integers(6, 25))
        w = int(rng.integers(6, 25))
        top = int(rng.integers(r0 + margin, max(r0 + margin + 1, r1 - margin - h)))
        left = int(rng.integers(c0 + margin, max(c0 + margin + 1, c1 - margin - w)))
        free[top : top + h, left : left + w] = False


def random_obstacles(size: int, density: float = 0.2, seed: int = 0) -> np.ndarray:
    """A ``size x size`` mask with each cell blocked independently with probability ``density``."""
    return np.random.default_rng(seed).random((size, size)) >= density


def largest_region(walkable: np.ndarray) -> np.ndarray:
    """Mask of the largest 4-connected free region."""
    labels, count = ndimage.label(walkable)
    if count == 0:
        raise ValueError("the grid has no free cell")
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    return labels == int(np.argmax(sizes))


def corner_mission(walkable: np.ndarray) -> tuple[tuple[int, int], tuple[int, int]]:
    """Start nearest the top-left and goal nearest the bottom-right corner, both in the largest region.

    Examples
    --------
    >>> free = np.ones((4, 5), bool); free[0, 0] = False
    >>> corner_mission(free)
    ((0, 1), (3, 4))
    """
    rows, cols = np.nonzero(largest_region(walkable))
    diagonal = rows + cols
    first, last = int(np.argmin(diagonal)), int(np.argmax(diagonal))
    return (int(rows[first]), int(cols[first])), (int(rows[last]), int(cols[last]))


def benchmark_cases(sizes=(400, 1000, 2000), random_size: int | None = 1000) -> list[Case]:
    """Office floors at ``sizes`` plus (if ``random_size``) the 20 %-random grid."""
    cases = []
    for size in sizes:
        free = office_floor(size)
        cases.append(Case(f"office-{size}", free, *corner_mission(free)))
    if random_size:
        free = random_obstacles(random_size)
        cases.append(Case(f"random20-{random_size}", free, *corner_mission(free)))
    return cases


def clearance(walkable: np.ndarray) -> np.ndarray:
    """Euclidean distance (cells) from each cell to the nearest blocked cell or the map edge."""
    return ndimage.distance_transform_edt(np.pad(walkable, 1, constant_values=False))[1:-1, 1:-1]


def apf_heuristics(
    walkable: np.ndarray, goal: tuple[int, int], k_rep: float = 30.0, decay: float = 4.0, weight: float = 0.5
) -> tuple[list[np.ndarray], np.ndarray]:
    """The two MHA* guides the benchmark uses, in cell units, and the normalised potential.

    Returns ``([apf, euclid + weight * repulsive], potential)`` where
    ``repulsive = k_rep * exp(-clearance / decay)``, ``apf = distance_to_goal + repulsive``
    (attraction ``0.5 * k_att * D_goal`` with ``k_att = 2``) and ``potential`` is
    ``repulsive / k_rep`` in [0, 1] (the cost map for cost-aware A*).
    """
    potential = np.exp(-clearance(walkable) / decay)
    rows, cols = np.indices(walkable.shape, dtype=np.float64)
    to_goal = np.hypot(rows - goal[0], cols - goal[1])
    repulsive = k_rep * potential
    return [to_goal + repulsive, to_goal + weight * repulsive], potential
