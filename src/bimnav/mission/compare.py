"""Tables and ratios over the plans of one mission: the paper's Table 1 and the gains over naive A*."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .plan import Plan


def results_table(plans: Sequence[Plan]) -> str:
    """A plain-text table like the paper's Table 1 (plus clearance, bound, expansions, time)."""
    head = f"{'Algorithm':<26} {'Path length (m)':>15} {'ADO (m)':>8} {'Min clear. (m)':>14} {'Bound':>6} {'Expansions':>10} {'Time (s)':>9}"
    lines = [head, "-" * len(head)]
    for p in plans:
        m = p.metrics
        lines.append(f"{p.label:<26} {m['path_length_m']:>15.2f} {m['ado_m']:>8.2f} {m['min_clearance_m']:>14.2f} "
                     f"{m['bound']:>6.2f} {m['expansions']:>10d} {m['time_s']:>9.3f}")
    return "\n".join(lines)


def ratios(plan_: Plan, baseline: Plan) -> dict[str, float]:
    """Length and ADO of a plan relative to the baseline (naive A*), and the clearance gained."""
    b = baseline.metrics
    m = plan_.metrics
    return {
        "length_ratio": float(m["path_length_m"] / b["path_length_m"]) if b["path_length_m"] else float(np.nan),
        "ado_ratio": float(m["ado_m"] / b["ado_m"]) if b["ado_m"] else float(np.nan),
        "min_clearance_gain_m": float(m["min_clearance_m"] - b["min_clearance_m"]),
    }
