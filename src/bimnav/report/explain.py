"""Plain-language account of a mission: what the path keeps away from, by how much, why, at what cost."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..mission import planner_label


def in_sentence(key: str) -> str:
    """A planner's label as it reads inside a sentence ("naive A*", but "MHA* with smoothing")."""
    label = planner_label(key)
    return label[0].lower() + label[1:] if len(label) > 1 and label[1].islower() else label


def _by_family(closest: Sequence[Mapping[str, Any]]) -> dict[str, Mapping[str, Any]]:
    out: dict[str, Mapping[str, Any]] = {}
    for row in closest:
        best = out.get(row["family"])
        if best is None or row["closest_m"] < best["closest_m"]:
            out[row["family"]] = row
    return out


def explain(chosen: Mapping[str, Any], baseline: Mapping[str, Any] | None, families: Sequence[Mapping[str, Any]],
            mission: Mapping[str, Any], most: int = 6) -> str:
    """Markdown explanation of the chosen plan against the naive baseline.

    Parameters
    ----------
    chosen, baseline
        Plan summaries (:meth:`bimnav.mission.Plan.summary`); ``baseline`` is naive A*.
    families
        The danger table (dicts with ``family``, ``danger``, ``reason``, ``source``).
    mission
        ``start``, ``goal`` (world metres), ``robot_radius_m`` and optionally ``storey``, ``model``.
    """
    name = in_sentence(chosen["planner"])
    reasons = {f["family"]: f for f in families}
    start, goal = mission["start"], mission["goal"]
    where = f" on storey {mission['storey']!r}" if mission.get("storey") else ""
    lines = [
        f"# Mission{where}: ({start[0]:.2f}, {start[1]:.2f}) to ({goal[0]:.2f}, {goal[1]:.2f})",
        "",
        f"The robot (radius {mission['robot_radius_m']:.2f} m) follows the **{name}** path: "
        f"{chosen['path_length_m']:.2f} m long, keeping on average {chosen['ado_m']:.2f} m from the nearest "
        f"obstacle and never coming closer than {chosen['min_clearance_m']:.2f} m (cell centre to cell centre).",
    ]
    if baseline is not None and baseline is not chosen:
        extra = chosen["path_length_m"] / baseline["path_length_m"] - 1.0 if baseline["path_length_m"] else 0.0
        ado_gain = chosen["ado_m"] / baseline["ado_m"] if baseline["ado_m"] else float("inf")
        lines += ["", (
            f"The shortest path (naive A*) is {baseline['path_length_m']:.2f} m with an average distance to obstacles "
            f"of {baseline['ado_m']:.2f} m and a closest approach of {baseline['min_clearance_m']:.2f} m. "
            f"Keeping away from danger costs {100 * extra:+.1f}% in length and gives {ado_gain:.2f}x the average distance."
        )]
    bound = chosen.get("bound")
    if chosen["planner"].startswith("mha") and bound:
        shortest = baseline["path_length_m"] if baseline else 0.0
        lines += ["", f"MHA* guarantees a path at most w1*w2 = {bound:.2f} times the shortest one; this one is "
                      + (f"{chosen['path_length_m'] / shortest:.2f} times." if shortest else "within it.")]
    near = _by_family(chosen.get("closest_approach", []))
    base_near = _by_family(baseline.get("closest_approach", [])) if baseline else {}
    ranked = sorted(near.values(), key=lambda r: (-r["danger"], r["closest_m"]))[:most]
    if ranked:
        lines += ["", "## What the path keeps away from", ""]
        for row in ranked:
            fam = row["family"]
            info = reasons.get(fam, {})
            why = (info.get("reason") or "no reason recorded").rstrip(". ")
            text = f"- **{fam}** (danger {row['danger']:.2f}: {why}) — closest {row['closest_m']:.2f} m"
            if fam in base_near:
                delta = row["closest_m"] - base_near[fam]["closest_m"]
                text += f" (shortest path: {base_near[fam]['closest_m']:.2f} m, {delta:+.2f} m)"
            lines.append(text + ".")
    lines += ["", "Danger coefficients come from "
              + (", ".join(sorted({str(f.get('source', '?')) for f in families})) or "the default 0.5")
              + "; every number above is in metres, measured on the floor-plan grid."]
    return "\n".join(lines) + "\n"
