"""What ``plan``, ``compare``, ``demo``, ``evaluate`` and ``export`` share: the prepared floor, the danger table."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..mission import Floor, MissionConfig, prepare_floor
from .assess import print_warnings


def prepare(args: argparse.Namespace, config: MissionConfig, say: Callable[[str], None]) -> Floor:
    """Load the model, cut its floor, assess its families; assessor warnings go to stderr."""
    floor = prepare_floor(args.model, config, None if getattr(args, "quiet", False) else say)
    print_warnings(floor.warnings)
    return floor


def print_families(rows: list[dict[str, Any]]) -> None:
    from ..semantics import danger_table

    print(danger_table(rows))
