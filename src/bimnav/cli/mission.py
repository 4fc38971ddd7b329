"""What ``plan``, ``compare`` and ``demo`` share: the danger table and the run's outputs."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..grid import Grid
from ..scene import Scene


def floor_families(scene: Scene, grid: Grid):
    """Families of the objects that appear on the floor plan (what the robot can meet)."""
    present = np.unique(grid.labels[grid.labels >= 0]).tolist()
    return scene.families([grid.objects[i] for i in present])


def assess_floor(args: argparse.Namespace, scene: Scene, grid: Grid, say) -> tuple[dict[str, float], list[dict[str, Any]]]:
    """Run the chosen assessor on the floor's families: ({family: danger}, danger table rows)."""
    from .assess import assess_from_args

    families = floor_families(scene, grid)
    say(f"assessing {len(families)} families with the {args.assessor} assessor")
    dangers = assess_from_args(args, families)
    return {d.family: d.danger for d in dangers}, [d.as_dict() for d in dangers]


def print_families(rows: list[dict[str, Any]]) -> None:
    from ..semantics import danger_table

    print(danger_table(rows))
