"""JOBS.yaml: which models, which missions, which planners and settings; expanded into tasks.

The file (see docs/batch.md)::

    jobs:
      - model: building.ifc
        storey: Level 1            # optional; default: the lowest storey with walkable space
        missions: 50               # N seeded random missions ...
        seed: 0
        planners: [mha, cost]      # naive A* (the baseline) is always run too
        settings: {robot_radius: 0.3, resolution: 0.1}
      - model: other.ifc
        missions:                  # ... or explicit ones
          - {start: [1.0, 2.0], goal: [8.5, 3.0]}

``settings`` takes the CLI's setting names (``robot_radius``, ``resolution``, ``k_rep``,
``heuristic``, ... — ``-`` or ``_``) or :class:`~bimnav.mission.MissionConfig` sections
(``robot: {radius_m: 0.3}``). Relative model paths are relative to the jobs file.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from ..errors import InputError
from ..mission import MissionConfig
from .worker import config_hash

#: Setting names a job may use besides the CLI's: the config's own sections.
SECTIONS = tuple(MissionConfig.model_fields)
JOB_KEYS = ("model", "storey", "missions", "seed", "planners", "baseline", "settings")
MAX_MISSIONS = 100_000


def job_config(job: Mapping[str, Any], names: Mapping[str, tuple[str | None, str]] | None = None,
               base: MissionConfig | None = None, where: str = "job") -> MissionConfig:
    """The :class:`MissionConfig` of one job: ``base``, then its ``settings``, storey and planners.

    ``names`` maps a CLI setting name (argparse dest) to its config ``(section, field)``.

    Examples
    --------
    >>> job_config({"planners": ["cost"], "settings": {"robot": {"radius_m": 0.3}}}).robot.radius_m
    0.3
    >>> job_config({"settings": {"robot_radius": 0.3}}, {"robot_radius": ("robot", "radius_m")}).robot.radius_m
    0.3
    """
    settings = job.get("settings") or {}
    if not isinstance(settings, Mapping):
        raise InputError(f"{where}: settings must be a mapping of setting names to values")
    sections: dict[str, Any] = {}
    top: dict[str, Any] = {}
    for raw, value in settings.items():
        key = str(raw).replace("-", "_")
        if key in SECTIONS:
            if isinstance(value, Mapping):
                sections[key] = {**sections.get(key, {}), **value}
            else:
                top[key] = value
            continue
        target = (names or {}).get(key)
        if target is None:
            known = sorted(set(names or ()) | set(SECTIONS))
            raise InputError(f"{where}: unknown setting {raw!r}", f"use one of {', '.join(known)}")
        section, name = target
        if section is None:
            top[name] = value
        else:
            sections.setdefault(section, {})[name] = value
    if job.get("storey") is not None:
        sections.setdefault("floor", {})["storey"] = str(job["storey"])
    if job.get("planners") is not None:
        planners = job["planners"]
        top["planners"] = tuple([planners] if isinstance(planners, str) else planners)
    if "baseline" in job:
        top["baseline"] = job["baseline"]
    top.setdefault("outputs", {"figures": False})
    return (base or MissionConfig()).with_(**sections, **top)


def _point(value: Any, what: str) -> list[float]:
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise InputError(f"{what} must be [x, y] in metres, got {value!r}")
    try:
        out = [float(value[0]), float(value[1])]
    except (TypeError, ValueError):
        raise InputError(f"{what} must be [x, y] in metres, got {value!r}") from None
    if not all(math.isfinite(v) for v in out):
        raise InputError(f"{what} must be finite, got {value!r}")
    return out


def mission_specs(job: Mapping[str, Any], where: str) -> list[dict[str, Any]]:
    """The job's missions: ``{"random": k, "n": N, "seed": S}`` or ``{"start": [x, y], "goal": [x, y]}``."""
    missions = job.get("missions", 20)
    if isinstance(missions, bool):
        raise InputError(f"{where}: missions must be a number or a list of {{start, goal}}")
    if isinstance(missions, int):
        if not 1 <= missions <= MAX_MISSIONS:
            raise InputError(f"{where}: missions must be between 1 and {MAX_MISSIONS}, got {missions}")
        seed = job.get("seed", 0)
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise InputError(f"{where}: seed must be an integer, got {seed!r}")
        return [{"random": k, "n": missions, "seed": seed} for k in range(missions)]
    if isinstance(missions, list) and missions:
        out = []
        for k, m in enumerate(missions):
            if not isinstance(m, Mapping) or set(m) - {"start", "goal"} or "start" not in m or "goal" not in m:
                raise InputError(f"{where}: mission {k} must be {{start: [x, y], goal: [x, y]}}, got {m!r}")
            out.append({"start": _point(m["start"], f"{where} mission {k} start"),
                        "goal": _point(m["goal"], f"{where} mission {k} goal")})
        return out
    raise InputError(f"{where}: missions must be a number or a non-empty list of {{start, goal}}, got {missions!r}")


def read_jobs(path: str | Path) -> list[dict[str, Any]]:
    """The ``jobs:`` list of a JOBS.yaml file, each job's model path made absolute.

    Raises
    ------
    InputError
        The file cannot be read, is not YAML, has no ``jobs:`` list, or a job has an unknown key
        or a model that does not exist.
    """
    p = Path(path)
    try:
        doc = yaml.safe_load(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the jobs file {p}: {getattr(exc, 'strerror', None) or exc}") from None
    except yaml.YAMLError as exc:
        raise InputError(f"the jobs file {p} is not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(doc, Mapping) or not isinstance(doc.get("jobs"), list) or not doc["jobs"]:
        raise InputError(f"the jobs file {p} must hold 'jobs:', a non-empty list of jobs")
    jobs = []
    for i, job in enumerate(doc["jobs"]):
        where = f"{p.name} job {i}"
        if not isinstance(job, Mapping) or "model" not in job:
            raise InputError(f"{where}: each job needs 'model: PATH'")
        unknown = sorted(set(job) - set(JOB_KEYS))
        if unknown:
            raise InputError(f"{where}: unknown key {unknown[0]!r}", f"a job has {', '.join(JOB_KEYS)}")
        model = Path(str(job["model"])).expanduser()
        if not model.is_absolute():
            model = (p.parent / model).resolve()
        if not model.exists():
            raise InputError(f"{where}: model {job['model']!r} does not exist")
        jobs.append({**job, "model": str(model)})
    return jobs


def expand_jobs(jobs: Sequence[Mapping[str, Any]], names: Mapping[str, tuple[str | None, str]] | None = None,
                base: MissionConfig | None = None) -> list[dict[str, Any]]:
    """One task per mission of every job (what :func:`bimnav.batch.worker.run_task` takes).

    A task's ``task_id`` hashes its model, settings and mission, so a rerun (resume) knows it
    again and two jobs never share one.
    """
    tasks = []
    for i, job in enumerate(jobs):
        where = f"job {i} ({Path(str(job['model'])).name})"
        config = job_config(job, names, base, where)
        data = config.model_dump(mode="json", exclude_unset=True)
        specs = mission_specs(job, where)
        for k, spec in enumerate(specs):
            tasks.append({"task_id": config_hash([str(job["model"]), data, spec, i]), "job": i,
                          "model": str(job["model"]), "storey": job.get("storey"), "mission": k,
                          "spec": spec, "config": data})
    return tasks
