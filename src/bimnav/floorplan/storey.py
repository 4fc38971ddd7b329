"""Choosing a storey and finding its floor height."""

from __future__ import annotations

import math

from ..errors import StoreyError
from ..scene import Scene, Storey


def select_storey(scene: Scene, storey: str | float | None = None) -> Storey | None:
    """The storey to plan on.

    ``storey`` may be a name, an elevation in metres (the nearest storey within 0.5 m) or None:
    then the lowest storey that has walkable space (spaces or slabs) is taken. Scenes without
    storeys give None (plan over everything).
    """
    if not scene.storeys:
        return None
    if storey is None:
        with_area = {o.storey for o in scene.objects if o.role in ("space", "slab")}
        candidates = [s for s in scene.storeys if s.name in with_area] or list(scene.storeys)
        return min(candidates, key=lambda s: floor_height(scene, s))
    if isinstance(storey, str):
        found = scene.storey(storey)
        if found is not None:
            return found
        try:
            storey = float(storey)
        except ValueError:
            names = ", ".join(repr(s.name) for s in scene.storeys)
            raise StoreyError(f"no storey named {storey!r}", f"the model has {names}") from None
    target = float(storey)
    known = [(abs(s.elevation_m - target), s) for s in scene.storeys if s.elevation_m is not None]
    off, best = min(known, key=lambda ds: ds[0], default=(math.inf, None))
    if best is None or off > 0.5:
        levels = ", ".join(f"{s.name!r} @ {s.elevation_m}" for s in scene.storeys)
        raise StoreyError(f"no storey at elevation {storey} m", f"the model has {levels}")
    return best


def floor_height(scene: Scene, storey: Storey | None) -> float:
    """World z of the storey's floor.

    Its elevation when known; else the lowest bottom of its spaces; else the lowest top of its
    slabs; else 0.

    Examples
    --------
    >>> from bimnav.scene import SceneObject
    >>> s = Scene([SceneObject(0, "room", role="space", storey="L1", z_range=(0.02, 2.5))], [Storey("L1")])
    >>> floor_height(s, s.storeys[0])
    0.02
    """
    if storey is not None and storey.elevation_m is not None:
        return float(storey.elevation_m)
    objects = scene.on_storey(storey.name if storey else None)
    bottoms: list[float] = []
    tops: list[float] = []
    for o in objects:
        if o.role not in ("space", "slab"):
            continue
        z_range = o.mesh.z_range if o.mesh is not None else o.z_range
        if z_range is not None:
            (bottoms if o.role == "space" else tops).append(z_range[0] if o.role == "space" else z_range[1])
    zs = bottoms or tops
    return float(min(zs)) if zs else 0.0
