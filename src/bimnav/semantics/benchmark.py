"""The danger benchmark: family names with a tier each, and how well an assessment orders them.

The file (``tests/data/danger_names.csv``) has the columns ``name, tier, style, ifc_class,
justification``; tier is high, medium or low. :func:`score` rates every name with the rules (or
any ratings you pass) and reports per-tier medians, pairwise ordering accuracy (the share of
(high, low), (high, medium) and (medium, low) pairs ordered strictly right), the tier confusion
(tiers by value: low <= 0.3 < medium < 0.65 <= high), floors on low-tier names and the time the
rules take per 200 families.
"""

from __future__ import annotations

import csv
import statistics
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bimnav.errors import InputError
from bimnav.scene import Family

TIERS = ("high", "medium", "low")
LOW_MAX, HIGH_MIN = 0.3, 0.65  # value -> tier, for the confusion table


@dataclass(frozen=True)
class BenchmarkName:
    """One benchmark row."""

    name: str
    tier: str
    style: str
    ifc_class: str | None
    justification: str

    def family(self) -> Family:
        cls = self.ifc_class or None
        return Family(self.name, cls, 1, [], [], {}, [], [0], classes=[cls] if cls else [])


def default_benchmark() -> Path:
    """``tests/data/danger_names.csv`` of a source checkout."""
    return Path(__file__).resolve().parents[3] / "tests" / "data" / "danger_names.csv"


def load_benchmark(path: str | Path | None = None) -> list[BenchmarkName]:
    """The rows of a benchmark CSV (``name, tier[, style, ifc_class, justification]``).

    Raises
    ------
    InputError
        Missing file, missing columns, an unknown tier or a duplicate name.
    """
    p = Path(path) if path is not None else default_benchmark()
    if not p.is_file():
        raise InputError(f"No benchmark file {str(p)!r}.", hint="give a CSV with the columns name, tier")
    with p.open(encoding="utf-8", newline="") as fh:
        reader = csv.DictReader(fh)
        if not reader.fieldnames or not {"name", "tier"} <= set(reader.fieldnames):
            raise InputError(f"Benchmark {p.name} needs the columns name and tier.", hint="see docs/danger.md")
        rows, seen = [], set()
        for i, r in enumerate(reader, start=2):
            tier = (r.get("tier") or "").strip().lower()
            name = r.get("name") or ""
            if tier not in TIERS:
                raise InputError(f"{p.name} line {i}: tier {tier!r} is not high, medium or low.")
            if not name.strip() or name in seen:
                raise InputError(f"{p.name} line {i}: empty or duplicate name {name!r}.")
            seen.add(name)
            rows.append(BenchmarkName(name, tier, (r.get("style") or "").strip(), (r.get("ifc_class") or "").strip()
                                      or None, (r.get("justification") or "").strip()))
    return rows


def _tier_of(value: float) -> str:
    return "low" if value <= LOW_MAX else "high" if value >= HIGH_MIN else "medium"


def _pairs(a: np.ndarray, b: np.ndarray) -> float:
    """Share of pairs (x in a, y in b) with x > y."""
    if not len(a) or not len(b):
        return float("nan")
    return float((a[:, None] > b[None, :]).mean())


def score(rows: list[BenchmarkName], ratings: Mapping[str, float] | None = None,
          floors: Mapping[str, float | None] | None = None) -> dict[str, Any]:
    """Benchmark figures for ``rows``; with no ``ratings`` the rules rate them (and are timed).

    >>> rows = [BenchmarkName("Grinder", "high", "", None, ""), BenchmarkName("Chair", "medium", "", None, ""),
    ...         BenchmarkName("Wall", "low", "", None, "")]
    >>> s = score(rows)
    >>> s["pairs"]["high>low"], s["medians"]["medium"]
    (1.0, 0.5)
    """
    from bimnav.semantics.rules import _match_family as match_family
    from bimnav.semantics.rules import _normalise, ifc_ancestors, taxonomy

    fams = [r.family() for r in rows]
    ms_per_200 = ms_cold = None
    if ratings is None:
        taxonomy(), ifc_ancestors("IfcWall"), _normalise("qxzvbnmk")  # one-time loads and imports
        _normalise.cache_clear()  # the first 200 with cold word caches
        t0 = time.perf_counter()
        for f in fams[:200]:
            match_family(f)
        ms_cold = (time.perf_counter() - t0) * 1000 * 200 / max(1, min(200, len(fams)))
        matches = [match_family(f) for f in fams]
        ratings = {r.name: m.danger for r, m in zip(rows, matches)}
        floors = {r.name: m.floor for r, m in zip(rows, matches)}
        times = []
        for _ in range(3):
            sample = fams[:200]
            t0 = time.perf_counter()
            for f in sample:
                match_family(f)
            times.append((time.perf_counter() - t0) * 1000 * 200 / max(1, len(sample)))
        ms_per_200 = min(times)
    floors = floors or {}
    by_tier = {t: np.array([ratings[r.name] for r in rows if r.tier == t]) for t in TIERS}
    confusion = {t: {u: 0 for u in TIERS} for t in TIERS}
    for r in rows:
        confusion[r.tier][_tier_of(ratings[r.name])] += 1
    wrong = [(r.tier, r.name, ratings[r.name]) for r in rows if _tier_of(ratings[r.name]) != r.tier]
    return {
        "names": len(rows),
        "per_tier": {t: len(by_tier[t]) for t in TIERS},
        "medians": {t: float(statistics.median(by_tier[t])) if len(by_tier[t]) else None for t in TIERS},
        "pairs": {"high>low": _pairs(by_tier["high"], by_tier["low"]),
                  "high>medium": _pairs(by_tier["high"], by_tier["medium"]),
                  "medium>low": _pairs(by_tier["medium"], by_tier["low"])},
        "confusion": confusion,
        "high_below_0.6": sorted(r.name for r in rows if r.tier == "high" and ratings[r.name] < 0.6),
        "low_with_floor": sorted(r.name for r in rows if r.tier == "low" and floors.get(r.name) is not None),
        "misplaced": wrong,
        "ms_per_200": ms_per_200,
        "ms_per_200_cold": ms_cold,
    }


def format_score(s: Mapping[str, Any]) -> str:
    """The figures of :func:`score` as a short plain-text report."""
    lines = [f"danger benchmark: {s['names']} names ("
             + ", ".join(f"{t} {s['per_tier'][t]}" for t in TIERS) + ")",
             "median per tier: " + ", ".join(f"{t} {s['medians'][t]:.2f}" for t in TIERS
                                             if s["medians"][t] is not None),
             "pairwise ordering: " + ", ".join(f"{k} {v:.1%}" for k, v in s["pairs"].items()),
             "confusion (rows: benchmark tier, columns: rated tier low<=0.3<medium<0.65<=high):",
             "           " + "".join(f"{t:>8}" for t in TIERS)]
    for t in TIERS:
        lines.append(f"  {t:<9}" + "".join(f"{s['confusion'][t][u]:>8}" for u in TIERS))
    lines.append(f"high-tier names below 0.6: {len(s['high_below_0.6'])}"
                 + (f" ({', '.join(s['high_below_0.6'][:8])})" if s["high_below_0.6"] else ""))
    lines.append(f"low-tier names with a hazard floor: {len(s['low_with_floor'])}"
                 + (f" ({', '.join(s['low_with_floor'][:8])})" if s["low_with_floor"] else ""))
    if s.get("ms_per_200") is not None:
        lines.append(f"time per 200 families: {s['ms_per_200']:.1f} ms (first pass, cold word caches: "
                     f"{s['ms_per_200_cold']:.1f} ms)")
    if s["misplaced"]:
        lines.append("rated outside their tier:")
        lines += [f"  {tier:<6} {value:.2f}  {name}" for tier, name, value in s["misplaced"][:40]]
    return "\n".join(lines)
