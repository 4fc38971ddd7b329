"""Tables and ratios over the plans of one mission: the paper's Table 1 and the gains over naive A*."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .plan import Plan


def results_table(plans: Sequence[Plan]) -> str:
    """A plain-text table like the paper's Table 1 (plus clearance, bound, expansions, time)."""
    head = (f"{'Algorithm':<30} {'Path length (m)':>15} {'ADO (m)':>8} {'Min clear. (m)':>14} {'Exposure':>9} "
            f"{'Hazard clear. (m)':>17} {'Detour':>7} {'Bound':>6} {'Expansions':>10} {'Time (s)':>9}")
    lines = [head, "-" * len(head)]
    for p in plans:
        m = p.metrics
        hz = "-" if m.get("hazard_clearance_m") is None else f"{m['hazard_clearance_m']:.2f}"
        detour = f"{100 * m['detour']:+.1f}%" if m.get("detour") is not None else "-"
        lines.append(f"{p.label:<30} {m['path_length_m']:>15.2f} {m['ado_m']:>8.2f} {m['min_clearance_m']:>14.2f} "
                     f"{m.get('exposure', float('nan')):>9.3f} {hz:>17} {detour:>7} "
                     f"{m['bound']:>6.2f} {m['expansions']:>10d} {m['time_s']:>9.3f}")
    return "\n".join(lines)


def ratios(plan_: Plan, baseline: Plan) -> dict[str, float]:
    """Length, ADO and exposure of a plan relative to the baseline (naive A*), and the clearances gained."""
    b = baseline.metrics
    m = plan_.metrics
    return {
        "length_ratio": float(m["path_length_m"] / b["path_length_m"]) if b["path_length_m"] else float(np.nan),
        "ado_ratio": float(m["ado_m"] / b["ado_m"]) if b["ado_m"] else float(np.nan),
        "min_clearance_gain_m": float(m["min_clearance_m"] - b["min_clearance_m"]),
        "exposure_ratio": (float(m["exposure"] / b["exposure"]) if b.get("exposure")
                           else 1.0 if m.get("exposure") == 0 else float(np.nan)),  # 0/0: no danger met by either
        "hazard_clearance_gain_m": (float(m["hazard_clearance_m"] - b["hazard_clearance_m"])
                                    if m.get("hazard_clearance_m") is not None
                                    and b.get("hazard_clearance_m") is not None else float(np.nan)),
    }
