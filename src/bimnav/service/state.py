"""The models a service serves: names in one folder, each loaded once, its floors kept live.

A model's floors are :class:`bimnav.mission.LiveMap` objects, one per (storey, robot, floor
and danger settings). Changes are kept per storey in a log: every live map of that storey
applies them (a live map opened later replays the log), so all report the same scene version.
"""

from __future__ import annotations

import re
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import BimnavError, BusyError, NotFoundError
from ..floorplan.storey import select_storey
from ..io import load
from ..mission import LiveMap, MissionConfig
from ..scene import Scene
from .settings import ServiceSettings

MODEL_SUFFIXES = (".ifc", ".json", ".yaml", ".yml", ".gltf", ".glb", ".obj")
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]{0,254}")


def valid_name(name: str) -> bool:
    """Whether ``name`` is a plain file name a client may ask for (no folders, no ``..``).

    >>> [valid_name(n) for n in ("corridor.json", "../etc/passwd", "a/b.ifc", "..", ".hidden", "x..y.ifc")]
    [True, False, False, False, False, False]
    """
    return bool(_NAME.fullmatch(name)) and ".." not in name and name.lower().endswith(MODEL_SUFFIXES)


@dataclass
class ModelEntry:
    name: str
    path: Path
    scene: Scene | None = None
    load_lock: threading.Lock = field(default_factory=threading.Lock)
    write_lock: threading.RLock = field(default_factory=threading.RLock)
    maps: OrderedDict = field(default_factory=OrderedDict)  # key -> LiveMap
    logs: dict[str | None, list[list[dict[str, Any]]]] = field(default_factory=dict)
    running: int = 0
    count_lock: threading.Lock = field(default_factory=threading.Lock)


class ModelStore:
    """Model names -> loaded scenes and live floors, within the limits of :class:`ServiceSettings`."""

    def __init__(self, settings: ServiceSettings, config: MissionConfig) -> None:
        self.settings, self.config = settings, config
        self.folder = Path(settings.models_dir).resolve()
        if not self.folder.is_dir():
            raise NotFoundError(f"the models folder {settings.models_dir} does not exist", "pass --models-dir DIR")
        self._entries: dict[str, ModelEntry] = {}
        self._lock = threading.Lock()

    def names(self) -> list[Path]:
        return sorted(p for p in self.folder.iterdir() if p.is_file() and valid_name(p.name))

    def loaded(self) -> int:
        return sum(e.scene is not None for e in self._entries.values())

    def entry(self, name: str) -> ModelEntry:
        """The model called ``name``: a file directly in the models folder, never a path."""
        missing = NotFoundError(f"no model {name!r}", "GET /v1/models lists the names (file names, no folders)")
        if not valid_name(name):
            raise missing
        path = (self.folder / name).resolve()
        if path.parent != self.folder or not path.is_file():
            raise missing
        with self._lock:
            e = self._entries.get(name)
            if e is None:
                e = self._entries[name] = ModelEntry(name, path)
            return e

    def scene(self, e: ModelEntry) -> Scene:
        with e.load_lock:
            if e.scene is None:
                e.scene = load(e.path, cache=self.config.floor.cache)
            return e.scene

    def storey_name(self, e: ModelEntry, storey: str | None) -> str | None:
        """The storey a request means (its name), or a 404 for one the model does not have."""
        scene = self.scene(e)
        if scene.raster is not None:
            return None
        chosen = select_storey(scene, storey)
        return chosen.name if chosen else None

    def mission_config(self, e: ModelEntry, storey: str | None, **sections: Any) -> MissionConfig:
        name = self.storey_name(e, storey)
        cfg = self.config.with_(**sections) if sections else self.config
        return cfg.with_(floor={"storey": name}) if name is not None else cfg

    def live(self, e: ModelEntry, config: MissionConfig) -> LiveMap:
        """The live floor of ``config`` (storey, robot, floor, danger), opened and caught up if needed."""
        storey = config.floor.storey
        key = (storey, config.robot.model_dump_json(), config.floor.model_dump_json(),
               config.danger.model_dump_json(), config.danger.api_key)
        with e.write_lock:
            live = e.maps.get(key)
            if live is None:
                live = LiveMap(self.scene(e), config, max_cells=self.settings.max_cells)
                for batch in e.logs.get(storey, []):
                    live.apply(batch)
                e.maps[key] = live
                while len(e.maps) > self.settings.max_live_maps:
                    e.maps.popitem(last=False)
            e.maps.move_to_end(key)
            return live

    def apply(self, e: ModelEntry, storey: str | None, changes: list[dict[str, Any]],
              base_version: int | None) -> tuple[str | None, int]:
        """Apply a batch to every live floor of the storey (all or none); returns (storey, version)."""
        config = self.mission_config(e, storey)
        name = config.floor.storey
        with e.write_lock:
            first = self.live(e, config)
            version = first.apply(changes, base_version=base_version)
            for key, other in list(e.maps.items()):
                if other is not first and other.config.floor.storey == name:
                    try:
                        other.apply(changes)
                    except BimnavError:  # cannot happen for the same scene; never serve a stale floor
                        del e.maps[key]
            e.logs.setdefault(name, []).append(changes)
            return name, version

    def begin_plan(self, e: ModelEntry) -> None:
        with e.count_lock:
            if e.running >= self.settings.max_plans_per_model:
                raise BusyError(f"model {e.name!r} is busy: {e.running} plans running (the limit is "
                                f"{self.settings.max_plans_per_model})", "try again shortly")
            e.running += 1

    def end_plan(self, e: ModelEntry) -> None:
        with e.count_lock:
            e.running -= 1
