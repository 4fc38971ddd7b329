"""``bimnav storeys``: the storeys of a model, with their floor heights and what is on them."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("storeys", help="list the storeys of a model (name, elevation, counts)",
                       description="List a model's storeys with their elevation, floor height and the number "
                                   "of elements, spaces and doors on each; '*' marks the default storey.")
    p.add_argument("model", help="model file: .ifc, .json scene, .gltf/.glb/.obj")
    p.add_argument("--json", action="store_true", help="print a JSON list instead of a table")
    p.add_argument("--no-cache", action="store_true", help="do not use the on-disk geometry cache")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=run)


def storey_table(scene: Scene) -> list[dict[str, Any]]:
    """One JSON-ready record per storey, lowest first.

    Keys: ``name``, ``elevation_m`` (None when the model leaves it unset), ``floor_z_m`` (the
    height the floor plan cuts from), ``global_id``, ``elements`` (objects other than spaces),
    ``spaces``, ``doors``, ``windows``, ``stairs`` and ``default`` (the storey picked when none
    is asked for).
    """
    from ..floorplan.storey import floor_height, select_storey

    default = select_storey(scene, None)
    rows = []
    for s in scene.storeys:
        on = scene.on_storey(s.name)
        rows.append({
            "name": s.name,
            "elevation_m": s.elevation_m,
            "floor_z_m": round(floor_height(scene, s), 4),
            "global_id": s.global_id,
            "elements": sum(o.role != "space" for o in on),
            "spaces": sum(o.role == "space" for o in on),
            "doors": sum(o.role == "door" for o in on),
            "windows": sum(o.role == "window" for o in on),
            "stairs": sum(o.role == "stair" for o in on),
            "default": default is not None and s.name == default.name,
        })
    return rows


def run(args: argparse.Namespace) -> int:
    from ..io import load

    options: dict[str, Any] = {}
    if str(args.model).lower().endswith(".ifc"):
        options = {"progress": not args.quiet, "cache": not args.no_cache}
    scene = load(args.model, **options)
    rows = storey_table(scene)
    if args.json:
        print(json.dumps(rows, indent=2, ensure_ascii=False))
        return 0
    if not rows:
        print(f"{args.model}: no storeys (the floor plan covers the whole model)")
        return 0
    width = max(len(r["name"]) for r in rows)
    print(f"  {'storey':<{width}}  {'elevation':>10}  {'floor z':>8}  {'elements':>8}  {'spaces':>6}  {'doors':>5}")
    for r in rows:
        elevation = "unset" if r["elevation_m"] is None else f"{r['elevation_m']:.3f} m"
        print(f"{'*' if r['default'] else ' '} {r['name']:<{width}}  {elevation:>10}  {r['floor_z_m']:>6.3f} m"
              f"  {r['elements']:>8}  {r['spaces']:>6}  {r['doors']:>5}")
    return 0
