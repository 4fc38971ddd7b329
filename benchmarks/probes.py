"""Measurements that need a fresh process: JIT first-call cost and peak memory.

Run as ``python -m benchmarks.probes memory CASE PLANNER`` or
``python -m benchmarks.probes first-call``; each prints one JSON object.
:func:`first_call_costs` and :func:`peak_memory` spawn those and parse the output.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _spawn(args: list[str], env: dict[str, str] | None = None) -> dict:
    proc = subprocess.run(
        [sys.executable, "-m", "benchmarks.probes", *args],
        cwd=ROOT, env={**os.environ, **(env or {})}, capture_output=True, text=True, check=False,
    )  # fmt: skip
    if proc.returncode != 0:
        raise RuntimeError(f"probe {args} failed:\n{proc.stderr[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def first_call_costs() -> list[dict]:
    """Import and first-call times with an empty compile cache, then again with it warm.

    Both runs use the same fresh ``NUMBA_CACHE_DIR``, so the first compiles every
    kernel and the second only loads them from disk.
    """
    with tempfile.TemporaryDirectory(prefix="bimnav-numba-") as cache:
        cold = _spawn(["first-call"], {"NUMBA_CACHE_DIR": cache})
        warm = _spawn(["first-call"], {"NUMBA_CACHE_DIR": cache})
    return [{"cache": "cold", **cold}, {"cache": "warm", **warm}]


def peak_memory(case: str, planner: str) -> dict:
    """Peak resident memory of a process planning ``case`` once with ``planner``."""
    return _spawn(["memory", case, planner])


def _maxrss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def _status_mib(field: str) -> float | None:
    """A memory line of /proc/self/status (VmRSS, VmHWM) in MiB, or None off Linux."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


def _reset_peak() -> bool:
    """Reset the kernel's resident-set high-water mark (Linux >= 4.0), so VmHWM covers only what follows."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
        return True
    except OSError:
        return False


def _first_call() -> dict:
    import numpy as np

    t0 = time.perf_counter()
    from bimnav.search import astar, cost_astar, mhastar
    from bimnav.search.geodesic import geodesic_distance

    out: dict = {"import_s": time.perf_counter() - t0}
    free = np.ones((32, 32), bool)
    guide = [np.zeros(free.shape)]
    calls = {
        "astar": lambda: astar(free, (0, 0), (31, 31)),
        "cost_astar": lambda: cost_astar(free, (0, 0), (31, 31), np.zeros(free.shape)),
        "mhastar-shared": lambda: mhastar(free, (0, 0), (31, 31), guide, anchor_heuristic="geodesic"),
        "mhastar-independent": lambda: mhastar(free, (0, 0), (31, 31), guide, variant="independent",
                                               anchor_heuristic="geodesic"),
        "walking-distance": lambda: geodesic_distance(free, (31, 31), cost=np.ones(free.shape)),
    }
    for name, call in calls.items():
        t = time.perf_counter()
        call()
        first = time.perf_counter() - t
        t = time.perf_counter()
        call()
        out[name] = {"first_s": first, "second_s": time.perf_counter() - t}
    return out


def _memory(case_name: str, planner_name: str) -> dict:
    from .grids import Case, benchmark_cases, corner_mission, office_floor
    from .planners import PLANNERS, inputs_for

    kind, size = case_name.rsplit("-", 1)
    cases = benchmark_cases(sizes=(int(size),) if kind == "office" else (), random_size=int(size) if kind != "office" else None)
    case = next(c for c in cases if c.name == case_name)
    planner = next(p for p in PLANNERS if p.name == planner_name)
    small_free = office_floor(400)
    small = Case("warm-up", small_free, *corner_mission(small_free))
    warm = planner.prepare(small, inputs_for(small))
    if warm is None:
        return {"case": case_name, "planner": planner_name, "skipped": True}
    warm()  # compile or load the kernels before measuring
    run = planner.prepare(case, inputs_for(case))
    before = _status_mib("VmRSS")
    isolated = _reset_peak()
    found, length, expansions = run()
    peak = _status_mib("VmHWM") if isolated else _maxrss_mib()
    return {
        "case": case_name,
        "planner": planner_name,
        "peak_rss_mib": round(peak, 1),  # whole process during the plan (interpreter, inputs, search)
        "rss_before_plan_mib": round(before, 1) if before is not None else None,
        "found": found,
    }


def _ifc_load(path: str) -> dict:
    """Seconds of bimnav's IFC load without its cache (parse, tessellate, objects), imports excluded."""
    import ifcopenshell.geom  # noqa: F401 - imported before the clock, as in _ifc_iterator

    from bimnav.io import load

    t = time.perf_counter()
    scene = load(path, cache=False)
    return {"seconds": time.perf_counter() - t, "objects": len(scene.objects)}


def _ifc_iterator(path: str) -> dict:
    """Seconds of the bare ifcopenshell geometry iterator over the file (open + iterate), same settings."""
    import ifcopenshell
    import ifcopenshell.geom

    from bimnav.io.ifc import GEOMETRY_SETTINGS

    t = time.perf_counter()
    model = ifcopenshell.open(path)
    settings = ifcopenshell.geom.settings()
    for name, value in GEOMETRY_SETTINGS.items():
        settings.set(name, value)
    it = ifcopenshell.geom.iterator(settings, model, 1)
    shapes = 0
    if it.initialize():
        while True:
            shape = it.get()
            shape.geometry.verts, shape.geometry.faces  # noqa: B018 - what a reader reads
            shapes += 1
            if not it.next():
                break
    return {"seconds": time.perf_counter() - t, "shapes": shapes}


def ifc_load_costs(path: str) -> dict:
    """bimnav's cold load and the bare iterator on one file, each in a fresh process."""
    return {"load_s": _spawn(["ifc-load", path])["seconds"], "iterator_s": _spawn(["ifc-iterator", path])["seconds"]}


def main(argv: list[str]) -> None:
    if argv[:1] == ["first-call"]:
        print(json.dumps(_first_call()))
    elif argv[:1] == ["ifc-load"] and len(argv) == 2:
        print(json.dumps(_ifc_load(argv[1])))
    elif argv[:1] == ["ifc-iterator"] and len(argv) == 2:
        print(json.dumps(_ifc_iterator(argv[1])))
    elif argv[:1] == ["memory"] and len(argv) == 3:
        print(json.dumps(_memory(argv[1], argv[2])))
    else:
        raise SystemExit("usage: python -m benchmarks.probes first-call | memory CASE PLANNER | ifc-load F | ifc-iterator F")


if __name__ == "__main__":
    main(sys.argv[1:])
