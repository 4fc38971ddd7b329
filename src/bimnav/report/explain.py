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


def _exposure_lines(chosen: Mapping[str, Any], baseline: Mapping[str, Any] | None) -> list[str]:
    if chosen.get("exposure") is None:
        return []
    hz = chosen.get("hazard_clearance_m")
    text = (f"Its danger exposure (the integral of sum c_i exp(-d_i/lambda) along the path) is {chosen['exposure']:.3f} m"
            + (f"; the closest it comes to an object of danger 0.7 or more is {hz:.2f} m." if hz is not None
               else "; no object of danger 0.7 or more is on this floor."))
    if baseline is not None and baseline is not chosen and baseline.get("exposure"):
        text += (f" The shortest path's exposure is {baseline['exposure']:.3f} m "
                 f"({chosen['exposure'] / baseline['exposure']:.2f}x)")
        bh = baseline.get("hazard_clearance_m")
        text += (f" and its hazard clearance {bh:.2f} m." if bh is not None and hz is not None else ".")
    if chosen.get("max_detour") is not None:
        text += (f" It is the least-exposure path found within the detour budget of {100 * chosen['max_detour']:.0f}% "
                 f"(weight {chosen.get('weight', 0):.3g}); it is {100 * chosen.get('detour', 0):.1f}% longer than "
                 "the shortest path that keeps the same margins.")
    return ["", text]


def _keep_out_lines(chosen: Mapping[str, Any]) -> list[str]:
    rows = chosen.get("keep_out") or []
    if not rows:
        return []
    out = ["", "## Keep-out margins", ""]
    for r in rows:
        o = r["object"]
        name = o.get("name") or o.get("family")
        line = f"- **{name}** ({o.get('family')}, danger {r['danger']:.2f}): asked {r['asked_m']:.2f} m, kept {r['kept_m']:.2f} m"
        if r.get("relaxed"):
            line += f" — relaxed to {r['constraint_m']:.2f} m: no route keeps more"
        if r.get("start_inside"):
            line += " — the start is inside its zone; the path leaves it the shortest way"
        if r.get("goal_inside"):
            line += " — the goal is inside its zone; the path enters it the shortest way"
        out.append(line + ".")
    out += ["", "Kept distances are measured from the path (a polyline through cell centres) to the object's "
                "footprint, minus the robot radius."]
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
    lines += _exposure_lines(chosen, baseline)
    lines += _keep_out_lines(chosen)
    near = _by_family(chosen.get("closest_approach", []))
    base_near = _by_family(baseline.get("closest_approach", [])) if baseline and baseline is not chosen else {}
    danger_of = {f["family"]: float(f.get("danger", 0.0)) for f in families}
    ranked = sorted(near.values(), key=lambda r: (-danger_of.get(r["family"], r["danger"]), r["closest_m"]))

    def item(row: Mapping[str, Any], delta: float | None) -> str:
        fam = row["family"]
        info = reasons.get(fam, {})
        why = (info.get("reason") or "no reason recorded").rstrip(". ")
        text = f"- **{fam}** (danger {danger_of.get(fam, row['danger']):.2f}: {why}) — closest {row['closest_m']:.2f} m"
        if delta is not None:
            text += f" (shortest path: {base_near[fam]['closest_m']:.2f} m, {delta:+.2f} m)"
        return text + "."

    if not base_near:
        if ranked:
            lines += ["", "## What the path passes", ""] + [item(r, None) for r in ranked[:most]]
    else:
        tol = 1e-6
        farther = [r for r in ranked if r["family"] in base_near
                   and r["closest_m"] > base_near[r["family"]]["closest_m"] + tol]
        closer = [r for r in ranked if r["family"] in base_near
                  and r["closest_m"] < base_near[r["family"]]["closest_m"] - tol]
        if farther:
            lines += ["", "## What the path keeps away from", "",
                      "Objects this path keeps farther from than the shortest path (naive A*) does:", ""]
            lines += [item(r, r["closest_m"] - base_near[r["family"]]["closest_m"]) for r in farther[:most]]
        if closer:
            lines += ["", "## What the path comes closer to", "",
                      "Objects this path passes closer than the shortest path (naive A*) does:", ""]
            lines += [item(r, r["closest_m"] - base_near[r["family"]]["closest_m"]) for r in closer[:most]]
        if not farther and not closer:
            lines += ["", "The path passes every object at the same distance as the shortest path."]
    lines += ["", "Danger coefficients come from "
              + (", ".join(sorted({str(f.get('source', '?')) for f in families})) or "the default 0.5")
              + "; every number above is in metres, measured on the floor-plan grid."]
    return "\n".join(lines) + "\n"
