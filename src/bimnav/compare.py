"""Several planners on one mission, sharing the configuration space: the paper's tables."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .fields import FieldParams
from .floorplan.inflate import clearance_map
from .grid import Grid
from .pipeline import Plan, SearchParams, configuration_space, plan


@dataclass(frozen=True)
class Variant:
    """A named planner setting: which search, whether the field is smoothed, whether dangers weigh it."""

    name: str
    planner: str
    smoothing: bool
    danger_weighted: bool
    label: str


PAPER_VARIANTS: tuple[Variant, ...] = (
    Variant("astar", "astar", False, False, "Naive A*"),
    Variant("mha", "mha", False, False, "MHA* without smoothing"),
    Variant("mha_smooth", "mha", True, False, "MHA* with smoothing"),
    Variant("mha_danger", "mha", True, True, "Danger-weighted MHA*"),
)
COST_VARIANT = Variant("cost", "cost", True, True, "Cost-aware A*")
VARIANTS: dict[str, Variant] = {v.name: v for v in (*PAPER_VARIANTS, COST_VARIANT)}


def run_variants(grid: Grid, start_xy: tuple[float, float], goal_xy: tuple[float, float],
                 variants: Sequence[Variant] = PAPER_VARIANTS, *, dangers: Mapping[str, float] | None = None,
                 robot_radius: float = 0.2, field_params: FieldParams = FieldParams(),
                 search_params: SearchParams = SearchParams(),
                 progress: Callable[[str], None] | None = None, clearance: np.ndarray | None = None) -> list[Plan]:
    """Plan the same mission with each variant; ``Plan.planner`` is the variant's name.

    Un-weighted variants give every object the same coefficient (``field_params.default_danger``);
    danger-weighted ones use ``dangers``. Unsmoothed variants set the smoothing sigma to 0.
    ``clearance`` (:func:`bimnav.floorplan.clearance_map` of the grid) may be passed to reuse it.
    """
    if clearance is None:
        clearance = clearance_map(grid.walkable, grid.resolution)
    traversable = configuration_space(grid, clearance, robot_radius)
    plans = []
    for v in variants:
        if progress:
            progress(f"planning with {v.label}")
        fp = field_params if v.smoothing else field_params.model_copy(update={"smoothing_sigma_m": 0.0})
        p = plan(grid, start_xy, goal_xy, planner=v.planner, robot_radius=robot_radius,
                 dangers=dangers if v.danger_weighted else None, field_params=fp, search_params=search_params,
                 traversable=traversable, clearance=clearance)
        p.planner = v.name
        p.params["label"] = v.label
        plans.append(p)
    return plans


def results_table(plans: Sequence[Plan]) -> str:
    """A plain-text table like the paper's Table 1 (plus clearance, bound, expansions, time)."""
    head = f"{'Algorithm':<26} {'Path length (m)':>15} {'ADO (m)':>8} {'Min clear. (m)':>14} {'Bound':>6} {'Expansions':>10} {'Time (s)':>9}"
    lines = [head, "-" * len(head)]
    for p in plans:
        m = p.metrics
        label = p.params.get("label", p.planner)
        lines.append(f"{label:<26} {m['path_length_m']:>15.2f} {m['ado_m']:>8.2f} {m['min_clearance_m']:>14.2f} "
                     f"{m['bound']:>6.2f} {m['expansions']:>10d} {m['time_s']:>9.3f}")
    return "\n".join(lines)


def ratios(plan_: Plan, baseline: Plan) -> dict[str, float]:
    """Length and ADO of a plan relative to the baseline (naive A*)."""
    b = baseline.metrics
    m = plan_.metrics
    return {
        "length_ratio": float(m["path_length_m"] / b["path_length_m"]) if b["path_length_m"] else float(np.nan),
        "ado_ratio": float(m["ado_m"] / b["ado_m"]) if b["ado_m"] else float(np.nan),
        "min_clearance_gain_m": float(m["min_clearance_m"] - b["min_clearance_m"]),
    }
