"""``bimnav floorplan``: a storey of a model as floorplan.png, floorplan.npz and objects.json.

``objects.json`` is ``{"objects": [...], "audit": {...}}``: one record per object (identity,
role, door state, cells) and the floor plan's audit — counts by IFC class of the elements that
``block``, ``repel``, open a ``passage``, are ``floor``, are ``not_floor`` (voids, stair wells)
and were ``skipped`` (by reason), see :func:`bimnav.floorplan.build.floor_audit`. The command
prints the audit in short.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from ..grid import Grid
from ..mission import cut_floor, load_model
from ..scene import Scene
from .common import add_model_options, mission_config, progress_printer


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("floorplan", help="cut a storey at robot height and write its picture, grid and object table",
                       description="Rasterise one storey of a model at the robot's height band and write "
                                   "floorplan.png, floorplan.npz and objects.json into --out.")
    p.add_argument("model", help="model file: .ifc, .json scene, ROS map .yaml, .gltf/.glb/.obj")
    p.add_argument("--out", required=True, help="output folder")
    add_model_options(p)
    p.set_defaults(func=run)


def object_table(scene: Scene, grid: Grid) -> list[dict[str, Any]]:
    """The objects as JSON records: identity, role, the door state used and the cells each labels."""
    counts = np.bincount(grid.labels[grid.labels >= 0].ravel(), minlength=len(scene.objects))
    closed = set(grid.metadata.get("closed_door_ids", []))
    rows = []
    for o in scene.objects:
        row = {k: v for k, v in o.summary().items() if k not in ("danger",)}
        if o.role == "door":
            row["state"] = "closed" if o.id in closed else "open"
        row["tags"] = list(o.tags)
        row["cells"] = int(counts[o.id]) if o.id < len(counts) else 0
        rows.append(row)
    return rows


def write_floorplan(out: str | Path, scene: Scene, grid: Grid, title: str) -> dict[str, Path]:
    """Write floorplan.png, floorplan.npz and objects.json into ``out``, all or none (staged)."""
    from .._files import moved, staged_output

    with staged_output(out, last=("floorplan.npz",)) as stage:
        files = _write_floorplan_files(stage, scene, grid, title)
    return moved(files, stage, out)


def _write_floorplan_files(folder: Path, scene: Scene, grid: Grid, title: str) -> dict[str, Path]:
    from .._files import atomic_path, write_json
    from ..report.figures import floorplan_figure, save

    npz = folder / "floorplan.npz"
    with atomic_path(npz) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(fh, walkable=grid.walkable, labels=grid.labels,
                            resolution=np.float64(grid.resolution), origin=np.asarray(grid.origin, dtype=np.float64),
                            storey=np.str_(grid.storey or ""), floor_z=np.float64(grid.metadata.get("floor_z", 0.0)),
                            band=np.asarray(grid.metadata.get("band", [np.nan, np.nan]), dtype=np.float64))
    objects = write_json(folder / "objects.json", {"objects": object_table(scene, grid),
                                                   "audit": grid.metadata.get("audit", {})})
    png = save(floorplan_figure(grid, title), folder / "floorplan.png")
    return {"png": png, "npz": npz, "objects": objects}


def _counts(counts: dict[str, int]) -> str:
    return ", ".join(f"{n} {c}" for c, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))) or "none"


def audit_lines(audit: dict[str, Any]) -> list[str]:
    """The audit as short lines: what blocks, repels, opens a passage, is not floor, was skipped.

    Examples
    --------
    >>> audit_lines({"block": {"IfcWall": 4}, "repel": {"IfcWall": 4}, "passage": {"IfcDoor": 1},
    ...              "not_floor": {}, "skipped": {"outside the height band": {"IfcBeam": 2}}})[0]
    'blocks: 4 IfcWall'
    """
    lines = [f"{label}: {_counts(audit.get(key, {}))}"
             for key, label in (("block", "blocks"), ("repel", "repels"), ("passage", "passages"),
                                ("not_floor", "not floor"))]
    for why, counts in audit.get("skipped", {}).items():
        lines.append(f"skipped ({why}): {_counts(counts)}")
    return lines


def run(args: argparse.Namespace) -> int:
    say = progress_printer(args.quiet)
    config = mission_config(args)
    scene = load_model(args.model, config, None if args.quiet else say)
    grid = cut_floor(scene, config, say)
    where = f"storey {grid.storey!r}" if grid.storey else "the whole model"
    if grid.storey and config.floor.storey is None:
        where += " (the lowest storey with walkable space; choose another with --storey)"
    lo, hi = grid.metadata.get("band", (float("nan"), float("nan")))
    title = (f"{Path(args.model).name} · {grid.storey or 'all'} · {grid.resolution:g} m cells · "
             f"band {lo:.2f}–{hi:.2f} m")
    files = write_floorplan(args.out, scene, grid, title)
    rows, cols = grid.shape
    print(f"{where}: {rows} x {cols} cells at {grid.resolution:g} m, "
          f"{int(grid.walkable.sum()) * grid.resolution ** 2:.1f} m² walkable, "
          f"{len(grid.metadata.get('blocking_ids', []))} obstacles")
    for line in audit_lines(grid.metadata.get("audit", {})):
        print("  " + line)
    print("wrote " + ", ".join(str(p) for p in files.values()))
    return 0
