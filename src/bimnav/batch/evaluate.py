"""``bimnav evaluate`` on the batch machinery: the same seeded missions, any scheduler."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..mission import BASELINE, MissionConfig
from ..mission.evaluate import Evaluation, summarize
from .engine import run_tasks
from .worker import config_hash


def evaluate_on(model: str | Path, config: MissionConfig, *, missions: int = 20, seed: int = 0,
                scheduler: str = "serial", workers: int | None = None,
                client: Any = None) -> tuple[Evaluation, str | None]:
    """:func:`bimnav.mission.evaluate.evaluate` with its missions run as tasks on ``scheduler``.

    Each worker prepares the model once (its floor cache) and plans the missions it is given;
    the result has the missions in their sampled order, as the serial run gives them.

    Returns
    -------
    (Evaluation, storey)
        The evaluation and the name of the storey its missions ran on.
    """
    if config.baseline is None:
        config = config.with_(baseline=BASELINE)
    data = config.model_dump(mode="json", exclude_unset=True)
    tasks = [{"task_id": config_hash([str(model), data, k, missions, seed, "evaluation"]), "job": 0, "kind": "evaluation",
              "model": str(model), "storey": config.floor.storey, "mission": k,
              "spec": {"random": k, "n": missions, "seed": seed}, "config": data} for k in range(missions)]
    got: dict[int, list[dict[str, Any]]] = {}
    run_tasks(tasks, scheduler=scheduler, workers=workers, client=client,
              on_rows=lambda task, rows: got.__setitem__(task["mission"], rows))
    rows: list[dict[str, Any]] = []
    failures: list[dict[str, Any]] = []
    storey = next((r["storey"] for k in sorted(got) for r in got[k]), config.floor.storey)
    for k in sorted(got):
        for r in got[k]:
            (rows if r["planned"] else failures).append(r["record"])
    return summarize(rows, failures, config.planner_keys), storey
