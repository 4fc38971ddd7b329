"""The rules assessor on the public danger benchmark (tests/data/danger_names.csv).

    PYTHONPATH=src python -m benchmarks.danger [FILE] [--json]

Same figures as ``bimnav assess --benchmark [FILE]``: per-tier medians, pairwise ordering accuracy,
tier confusion, high-tier names below 0.6, low-tier names with a hazard floor and the time per 200
families (warm and with cold word caches).
"""

from __future__ import annotations

import json
import sys

from bimnav.semantics.benchmark import format_score, load_benchmark, score


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    as_json = "--json" in args
    paths = [a for a in args if a != "--json"]
    s = score(load_benchmark(paths[0] if paths else None))
    print(json.dumps(s, ensure_ascii=False, indent=1) if as_json else format_score(s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
