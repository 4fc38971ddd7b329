"""End-to-end stages of a mission on the shared IFC models, and the warm/cold CLI.

Every stage is timed in one process (warm: the model cache and the numba cache filled by a
first round), so the sum can be compared with a warm ``bimnav plan`` run as a user runs it.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SHARED_IFC = Path(os.environ.get("BIMNAV_SHARED_IFC", ROOT.parent / "shared" / "data" / "ifc"))


def shared_models() -> list[Path]:
    """The shared IFC models, largest file first (none when the folder is absent)."""
    if not SHARED_IFC.is_dir():
        return []
    return sorted(SHARED_IFC.glob("*.ifc"), key=lambda p: -p.stat().st_size)


def far_pair(floor) -> tuple[tuple[float, float], tuple[float, float]]:
    """World start/goal: the cells of the largest traversable region nearest two opposite corners."""
    from scipy import ndimage

    lab, n = ndimage.label(floor.traversable)
    if n == 0:
        raise RuntimeError("no traversable cell")
    sizes = np.bincount(lab.ravel())
    sizes[0] = 0
    rows, cols = np.nonzero(lab == int(np.argmax(sizes)))
    d = rows + cols
    a, b = int(np.argmin(d)), int(np.argmax(d))
    xy = floor.grid.cell_to_world(np.array([[rows[a], cols[a]], [rows[b], cols[b]]]))
    return (float(xy[0, 0]), float(xy[0, 1])), (float(xy[1, 0]), float(xy[1, 1]))


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def stages(model: Path, repeat: int = 3, planner: str = "mha") -> dict:
    """Median seconds of each stage of ``bimnav plan`` on ``model`` (warm caches), in this process."""
    from bimnav.floorplan.cspace import clearance_map, configuration_space
    from bimnav.mission import MissionConfig, plan_floor
    from bimnav.mission.run import MissionResult, assess_families, cut_floor, floor_families, load_model, prepare_floor
    from bimnav.report.write import write_outputs

    config = MissionConfig(planners=(planner,))
    floor = prepare_floor(model, config)  # fills the model cache
    start, goal = far_pair(floor)
    samples: dict[str, list[float]] = {}

    def add(name: str, seconds: float) -> None:
        samples.setdefault(name, []).append(seconds)

    with tempfile.TemporaryDirectory(prefix="bimnav-e2e-") as out:
        for _ in range(repeat + 1):  # first round warms everything, not kept
            scene, t_load = _timed(lambda: load_model(model, config))
            grid, t_cut = _timed(lambda: cut_floor(scene, config))
            (clear, trav), t_cs = _timed(lambda: (lambda c: (c, configuration_space(c, config.robot.radius_m,
                                                                                    grid.walkable)))(
                clearance_map(grid.walkable, grid.resolution)))
            fams, t_fam = _timed(lambda: floor_families(scene, grid))
            _, t_assess = _timed(lambda: assess_families(fams, config))
            plans, t_plan = _timed(lambda: plan_floor(floor, start, goal, config))
            fields_search = sum(p.metrics["time_s"] for p in plans)
            result = MissionResult(config=config, floor=floor, start=start, goal=goal, plans=plans)
            _, t_write = _timed(lambda: write_outputs(out, result))
            nofig = config.model_copy(update={"outputs": config.outputs.model_copy(update={"figures": False})})
            result_nf = MissionResult(config=nofig, floor=floor, start=start, goal=goal, plans=plans)
            _, t_write_nf = _timed(lambda: write_outputs(out, result_nf))
            for name, s in (("load (cached)", t_load), ("cut floor", t_cut), ("clearance + c-space", t_cs),
                            ("families", t_fam), ("assess", t_assess), ("plan (all planners)", t_plan),
                            ("fields + search", fields_search), ("outputs with figures", t_write),
                            ("outputs, no figures", t_write_nf)):
                add(name, s)
    med = {k: statistics.median(v[1:]) for k, v in samples.items()}
    return {"model": model.name, "shape": list(floor.grid.shape), "objects": len(floor.grid.objects),
            "start": start, "goal": goal, "stages_s": med}


def cli_plan_seconds(model: Path, start, goal, repeat: int = 3, extra: tuple[str, ...] = (),
                     env: dict | None = None) -> float:
    """Median wall time of ``python -m bimnav.cli plan`` (a fresh interpreter each time)."""
    times = []
    with tempfile.TemporaryDirectory(prefix="bimnav-cli-") as out:
        cmd = [sys.executable, "-m", "bimnav.cli", "plan", str(model), "--start", f"{start[0]},{start[1]}",
               "--goal", f"{goal[0]},{goal[1]}", "--out", out, "--quiet", *extra]
        for _ in range(repeat):
            t = time.perf_counter()
            proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env={**os.environ, **(env or {})})
            times.append(time.perf_counter() - t)
            if proc.returncode != 0:
                raise RuntimeError(f"{cmd} failed:\n{proc.stderr[-2000:]}")
    return statistics.median(times)


if __name__ == "__main__":
    import json

    for m in shared_models()[: int(sys.argv[1]) if len(sys.argv) > 1 else None]:
        r = stages(m, repeat=2)
        r["cli_warm_s"] = cli_plan_seconds(m, r["start"], r["goal"], repeat=2)
        r["cli_warm_nofig_s"] = cli_plan_seconds(m, r["start"], r["goal"], repeat=2, extra=("--no-figures",))
        print(json.dumps(r))
