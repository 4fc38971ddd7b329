"""The detour-budget search against one A* search on the same floor: ``python -m benchmarks.budget``.

The floor is :func:`benchmarks.grids.office_floor` (2000 x 2000 cells by default, a 100 m square
at 5 cm) with machines (3 x 3 m blocks, danger 0.6-1.0, 40 per 1000 x 1000 cells) dropped into its rooms; the exposure
rate is ``sum c_i exp(-d_i / 0.3 m)`` (:func:`bimnav.metrics.exposure_field`'s formula). Both
sides use the Euclidean heuristic; the budget search's time includes its own shortest path.
Target: the budget search costs at most 8 A* searches.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from bimnav.fields import repulsive_field
from bimnav.search import astar, budget_astar

from .grids import corner_mission, largest_region, office_floor
from .planners import RESOLUTION_M, Case, Inputs, Run, _result, register


def machine_floor(size: int, machines: int | None = None, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(walkable, exposure rate): an office floor with ``machines`` dangerous blocks in it."""
    rng = np.random.default_rng(seed)
    machines = machines if machines is not None else round(40 * (size / 1000) ** 2)
    free = office_floor(size, seed)
    labels = np.full(free.shape, -1, np.int64)
    coeffs = {}
    side = round(3.0 / RESOLUTION_M)
    for k in range(machines):
        r, c = rng.integers(0, size - side, size=2)
        free[r:r + side, c:c + side] = False
        labels[r:r + side, c:c + side] = k
        coeffs[k] = float(rng.uniform(0.6, 1.0))
    rate = repulsive_field(labels, coeffs, RESOLUTION_M, k_rep=1.0, decay=0.3, epsilon=1e-4)
    return largest_region(free), rate.astype(np.float64)


def measure(size: int, max_detour: float, repeat: int) -> dict:
    free, rate = machine_floor(size)
    start, goal = corner_mission(free)
    astar(free, start, goal)  # compile
    budget_astar(free, start, goal, rate, max_detour)
    t_a, t_b, res = [], [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        a = astar(free, start, goal)
        t_a.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        res = budget_astar(free, start, goal, rate, max_detour)
        t_b.append(time.perf_counter() - t0)
    a_s, b_s = min(t_a), min(t_b)
    return {"size": size, "max_detour": max_detour, "astar_s": round(a_s, 4), "budget_s": round(b_s, 4),
            "ratio": round(b_s / a_s, 2), "searches": res.searches, "weight": res.weight,
            "detour": round(res.result.length / a.length - 1, 4), "gap": round(res.gap / max(res.exposure, 1e-12), 4)}


@register("budget-0.15", note="least exposure within +15 % (weight bisection; its own shortest path included)")
def _budget(case: Case, inputs: Inputs) -> Run:
    return lambda: _result(budget_astar(case.walkable, case.start, case.goal, inputs.potential, 0.15).result)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.budget", description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=2000)
    ap.add_argument("--max-detour", type=float, default=0.15)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)
    row = measure(args.size, args.max_detour, args.repeat)
    print(" ".join(f"{k}={v}" for k, v in row.items()))
    print(f"budget search = {row['ratio']}x one A* search (target <= 8x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
