"""The one table of planners: every name a user can pick, what it runs, and how it is labelled.

``plan --planner``, ``compare --planners``, ``evaluate --planners``, the report, the
explanation and the figures all read this table. Adding a planner is a row here (and, for a
new search, a branch in :func:`bimnav.mission.plan.plan`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ..errors import InputError

Search = Literal["astar", "mha", "cost", "budget", "nav2"]


@dataclass(frozen=True)
class PlannerSpec:
    """A named planner: which search, whether the field is smoothed, whether dangers weigh it.

    Attributes
    ----------
    key
        The name users type (``--planner``, ``--planners``, ``report.json``'s ``planner``).
    label
        The row label in tables, figures and explanations.
    search
        ``astar`` (no field), ``mha`` (Multi-Heuristic A*), ``cost`` (cost-aware A*), ``budget``
        (least exposure within a detour budget) or ``nav2`` (Nav2's inflation costmap and Smac 2D cost).
    smoothing
        Whether the field keeps its Gaussian smoothing (``False`` sets sigma to 0).
    danger_weighted
        Whether each object's coefficient is its family's assessed danger (``False``: every
        object gets ``FieldParams.default_danger``, the paper's uniform scaling).
    """

    key: str
    label: str
    search: Search
    smoothing: bool
    danger_weighted: bool


PLANNERS: dict[str, PlannerSpec] = {s.key: s for s in (
    PlannerSpec("astar", "Naive A*", "astar", False, False),
    PlannerSpec("mha_unsmoothed", "MHA* without smoothing", "mha", False, False),
    PlannerSpec("mha_smoothed", "MHA* with smoothing", "mha", True, False),
    PlannerSpec("mha", "Danger-weighted MHA*", "mha", True, True),
    PlannerSpec("cost", "Cost-aware A*", "cost", True, True),
    PlannerSpec("budget", "Least exposure within budget", "budget", False, True),
    PlannerSpec("nav2", "Nav2 Smac 2D (inflation)", "nav2", False, False),
)}
"""Every planner, by key."""

BASELINE = "astar"
"""The planner every other is compared against (the paper's naive A*)."""

PAPER_PLANNERS: tuple[str, ...] = ("astar", "mha_unsmoothed", "mha_smoothed", "mha")
"""The rows of the paper's Table 1, in its order."""

COMPARE_PLANNERS: tuple[str, ...] = (*PAPER_PLANNERS, "cost", "nav2")
"""What ``compare`` and ``evaluate`` run by default."""


def planner_spec(key: str) -> PlannerSpec:
    """The :class:`PlannerSpec` named ``key``; an unknown name is an :class:`InputError`.

    Examples
    --------
    >>> planner_spec("mha").label
    'Danger-weighted MHA*'
    >>> planner_spec("dijkstra")
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: unknown planner 'dijkstra' (choose from astar, mha_unsmoothed, mha_smoothed, mha, cost, budget, nav2)
    """
    try:
        return PLANNERS[key]
    except KeyError:
        raise InputError(f"unknown planner {key!r}", f"choose from {', '.join(PLANNERS)}") from None


def planner_label(key: str) -> str:
    """The label of a planner key (the key itself when it is not in the table)."""
    spec = PLANNERS.get(key)
    return spec.label if spec else key
