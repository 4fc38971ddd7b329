"""Seeded test floors for the live map and the service: rooms, a wall with doors, varied objects."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from bimnav.io.scene_json import parse_scene

FAMILIES = ["Pallet", "Grinder", "Chair-Breuer", "Column:Concrete 300x300", "Welding machine", "Shelf"]


def two_rooms(seed: int = 0, width: float = 12.0, depth: float = 6.0, n: int = 8) -> dict:
    """Two rooms side by side, a partition with two doors (north ``D-north``, south ``D-south``), ``n`` objects."""
    rng = np.random.default_rng(seed)
    wall_x = width / 2
    obstacles = [
        {"family": "Basic Wall:Partition", "name": "partition south", "ifc_class": "IfcWall", "shape": "rectangle",
         "center": [wall_x, 0.9], "size": [0.2, 1.8]},
        {"family": "Basic Wall:Partition", "name": "partition middle", "ifc_class": "IfcWall", "shape": "rectangle",
         "center": [wall_x, depth / 2], "size": [0.2, depth - 2 * 1.8 - 2 * 0.9 + 0.0001]},
        {"family": "Basic Wall:Partition", "name": "partition north", "ifc_class": "IfcWall", "shape": "rectangle",
         "center": [wall_x, depth - 0.9], "size": [0.2, 1.8]},
    ]
    for k in range(n):
        fam = FAMILIES[int(rng.integers(len(FAMILIES)))]
        x = float(rng.uniform(0.8, width - 0.8))
        if abs(x - wall_x) < 0.8:
            x += 1.6
        y = float(rng.uniform(0.8, depth - 0.8))
        if rng.random() < 0.5:
            obstacles.append({"family": fam, "name": f"o{k}", "shape": "rectangle", "center": [x, y],
                              "size": [float(rng.uniform(0.2, 0.9)), float(rng.uniform(0.2, 0.9))],
                              "angle_deg": float(rng.uniform(0, 90))})
        else:
            obstacles.append({"family": fam, "name": f"o{k}", "shape": "circle", "center": [x, y],
                              "radius": float(rng.uniform(0.1, 0.4))})
    doors = [{"name": "D-south", "shape": "rectangle", "center": [wall_x, 1.8 + 0.45], "size": [0.2, 0.9]},
             {"name": "D-north", "shape": "rectangle", "center": [wall_x, depth - 1.8 - 0.45], "size": [0.2, 0.9]}]
    return {"format": "bimnav-scene", "version": 1, "name": f"two rooms {seed}",
            "storey": {"name": "Level 1", "elevation": 0.0},
            "floor": [{"name": "west", "points": [[0, 0], [wall_x - 0.1, 0], [wall_x - 0.1, depth], [0, depth]]},
                      {"name": "east", "points": [[wall_x + 0.1, 0], [width, 0], [width, depth], [wall_x + 0.1, depth]]}],
            "obstacles": obstacles, "doors": doors}


def scene_of(doc: dict):
    return parse_scene(doc, source=doc["name"])


def write(doc: dict, folder: Path, name: str) -> Path:
    p = folder / f"{name}.json"
    p.write_text(json.dumps(doc), encoding="utf-8")
    return p
