"""Which cells emit a repulsive potential, and with which danger coefficient."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..grid import Grid
from ..scene import roles_where

#: Roles whose cells repel: read from :data:`bimnav.scene.ROLE_POLICY` (open doors never do).
EMITTING_ROLES: tuple[str, ...] = roles_where(emits=True)


BOUNDARY_FAMILY = "Floor boundary"


def boundary_id(grid: Grid) -> int:
    """The label the pipeline gives to non-walkable cells that belong to no object (outside the floor)."""
    return len(grid.objects)


def emitter_labels(grid: Grid) -> np.ndarray:
    """Labels for the repulsive field: open doors emit nothing; unlabelled non-walkable cells (the edge
    of the floor, unknown map cells) form one extra 'floor boundary' emitter so paths do not hug it."""
    labels = grid.labels.copy()
    for door in grid.metadata.get("open_door_ids", []):
        labels[labels == door] = -1
    labels[(labels < 0) & ~grid.walkable] = boundary_id(grid)
    return labels


def object_coefficients(grid: Grid, dangers: Mapping[str, float] | None = None,
                        default: float = 0.5, boundary: float = 0.2) -> dict[int, float]:
    """Danger coefficient of every object present in the grid that emits a repulsive potential.

    Open doors stay passable and emit nothing. With ``dangers=None`` every object gets
    ``default`` (the paper's uniform scaling factor); otherwise an object's coefficient is its
    family's assessed danger, else a danger given in the model itself, else ``default``.
    The floor boundary (:func:`emitter_labels`) counts as static structure: ``boundary`` when
    danger-weighted, ``default`` when uniform.
    """
    open_doors = set(grid.metadata.get("open_door_ids", []))
    present = np.unique(grid.labels[grid.labels >= 0])
    out: dict[int, float] = {}
    for obj_id in present.tolist():
        obj = grid.objects[obj_id]
        if obj_id in open_doors or obj.role not in EMITTING_ROLES:
            continue
        if dangers is None:
            c = default
        elif obj.family in dangers:
            c = dangers[obj.family]
        elif obj.danger is not None:
            c = obj.danger
        else:
            c = default
        out[obj_id] = float(min(1.0, max(0.0, c)))
    if ((grid.labels < 0) & ~grid.walkable).any():
        out[boundary_id(grid)] = default if dangers is None else boundary
    return out

