"""Run mission tasks serially or on Dask, stream their rows to Parquet or JSON Lines, resume.

Schedulers:

``serial``
    In this process, one task after another (what ``bimnav evaluate`` does by default).
``local``
    A ``distributed.LocalCluster`` of worker processes on this machine (one thread each;
    ``workers`` of them, default: the CPU count), on loopback.
``tcp://HOST:PORT``
    An existing Dask scheduler; its workers need bimnav and the model files at the same paths.

Every task goes to Dask with a key derived from its ``task_id`` and ``pure=True``; a worker
that dies takes its running tasks with it, and the scheduler gives them to another worker
(Dask's ``allowed-failures``, default 3). Rows arrive as tasks finish and are appended at
once to a journal (``OUT`` itself for ``.jsonl``, ``OUT.part.jsonl`` next to a ``.parquet``),
so a killed batch loses nothing it finished; the Parquet file is written from the journal
(and any rows already in ``OUT``) when the batch ends or is interrupted. A second run reads
both and skips every task whose rows are already there.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError, OutputError
from .worker import run_task

#: The columns of every output row, in order (docs/batch.md describes each).
COLUMNS: tuple[str, ...] = (
    "task_id", "job", "model", "storey", "mission", "planner", "status", "error",
    "start_x", "start_y", "goal_x", "goal_y", "path_length_m", "ado_m", "min_clearance_m",
    "exposure", "hazard_clearance_m", "time_s", "expansions", "from_region", "to_region",
)
_FLOATS = ("start_x", "start_y", "goal_x", "goal_y", "path_length_m", "ado_m", "min_clearance_m", "exposure",
           "hazard_clearance_m", "time_s")
_INTS = ("job", "mission", "expansions")


@dataclass
class BatchSummary:
    """What a batch did: tasks in all, skipped (already in the output), run now, rows written."""

    tasks: int
    skipped: int
    ran: int
    rows: int
    failed_rows: int
    out: Path
    elapsed_s: float = 0.0
    by_status: dict[str, int] = field(default_factory=dict)

    @property
    def missions_per_s(self) -> float:
        return self.ran / self.elapsed_s if self.elapsed_s > 0 else math.nan


def _is_jsonl(out: Path) -> bool:
    return out.name.lower().endswith((".jsonl", ".ndjson"))


def journal_path(out: Path) -> Path:
    """Where rows stream while a batch runs: ``OUT`` for JSON Lines, else ``OUT.part.jsonl``."""
    return out if _is_jsonl(out) else out.with_name(out.name + ".part.jsonl")


def _read_journal(path: Path) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    if not path.exists():
        return rows
    with path.open(encoding="utf-8") as fh:
        for line in fh:
            line = line.strip()
            if not line:
                continue
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError:
                continue  # the half-written last line of a killed run: that task runs again
    return rows


def _ends_mid_line(path: Path) -> bool:
    if not path.exists() or path.stat().st_size == 0:
        return False
    with path.open("rb") as fh:
        fh.seek(-1, os.SEEK_END)
        return fh.read(1) != b"\n"


def read_rows(out: str | Path) -> list[dict[str, Any]]:
    """Every row already in ``out`` (Parquet or JSON Lines) and in its journal."""
    out = Path(out)
    rows: list[dict[str, Any]] = []
    if not _is_jsonl(out) and out.exists():
        pq = _need("pyarrow.parquet", "reading a Parquet output")

        try:
            rows.extend(pq.read_table(out).to_pylist())
        except Exception as exc:
            raise InputError(f"cannot read the existing output {out} to resume: {exc}",
                             "delete it, or pick another --out") from None
    rows.extend(_read_journal(journal_path(out)))
    seen: set[tuple[Any, Any]] = set()
    unique = []
    for r in rows:  # a run killed between writing the Parquet and removing the journal has both
        key = (r.get("task_id"), r.get("planner"))
        if key not in seen:
            seen.add(key)
            unique.append(r)
    return unique


def done_tasks(rows: Iterable[dict[str, Any]]) -> set[str]:
    """The task ids present in ``rows`` (each task writes all its rows at once)."""
    return {r["task_id"] for r in rows if r.get("task_id")}


def _clean(row: dict[str, Any]) -> dict[str, Any]:
    out = {}
    for c in COLUMNS:
        v = row.get(c)
        if c in _FLOATS:
            v = None if v is None or (isinstance(v, float) and not math.isfinite(v)) else float(v)
        elif c in _INTS:
            v = None if v is None else int(v)
        elif v is not None:
            v = str(v)
        out[c] = v
    return out


def write_parquet(out: Path, rows: list[dict[str, Any]]) -> Path:
    """Write ``rows`` to ``out`` as Parquet with :data:`COLUMNS`, atomically (NaN stored as null)."""
    pa = _need("pyarrow", "a Parquet output (.jsonl needs nothing)")
    pq = _need("pyarrow.parquet", "a Parquet output")
    schema = pa.schema([(c, pa.float64() if c in _FLOATS else pa.int64() if c in _INTS else pa.string())
                        for c in COLUMNS])
    table = pa.Table.from_pylist([_clean(r) for r in rows], schema=schema)
    tmp = out.with_name(out.name + ".tmp")
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, out)
    except OSError as exc:
        raise OutputError(f"cannot write {out}: {exc.strerror or exc}") from None
    return out


def _need(module: str, what: str) -> Any:
    """Import an optional dependency, or say in one line how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise InputError(f"{what} needs {module.split('.')[0]}", "pip install 'bimnav[batch]'") from None


@contextmanager
def _client(scheduler: str, workers: int | None) -> Iterator[Any]:
    distributed = _need("distributed", f"--scheduler {scheduler}")
    Client, LocalCluster = distributed.Client, distributed.LocalCluster

    if scheduler == "local":
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=":0", silence_logs=40)
        client = Client(cluster)
        client.wait_for_workers(n, timeout=120)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
    elif scheduler.startswith("tcp://"):
        try:
            client = Client(scheduler, timeout=10)
        except OSError as exc:
            raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
        try:
            yield client
        finally:
            client.close()
    else:
        raise InputError(f"unknown scheduler {scheduler!r}", "use serial, local or tcp://HOST:PORT")


def check_scheduler(scheduler: str) -> str:
    """``scheduler`` if it is ``serial``, ``local`` or ``tcp://HOST:PORT``, else an :class:`InputError`."""
    if scheduler in ("serial", "local"):
        return scheduler
    if scheduler.startswith("tcp://") and ":" in scheduler[len("tcp://"):]:
        return scheduler
    raise InputError(f"unknown scheduler {scheduler!r}", "use serial, local or tcp://HOST:PORT")


def run_tasks(tasks: list[dict[str, Any]], *, scheduler: str = "serial", workers: int | None = None,
              on_rows: Callable[[dict[str, Any], list[dict[str, Any]]], None] | None = None,
              client: Any = None) -> None:
    """Run ``tasks`` and call ``on_rows(task, rows)`` as each one finishes (in finishing order).

    ``client`` is an existing ``distributed.Client`` to use instead of ``scheduler``.
    """
    on_rows = on_rows or (lambda task, rows: None)
    if client is None and check_scheduler(scheduler) == "serial":
        for task in tasks:
            on_rows(task, run_task(task))
        return
    if client is not None:
        _on_dask(client, tasks, on_rows)
        return
    with _client(scheduler, workers) as c:
        _on_dask(c, tasks, on_rows)


def _on_dask(client: Any, tasks: list[dict[str, Any]], on_rows) -> None:
    """Submit every task (a model's missions preferably to one worker) and hand on rows as they come."""
    from distributed import as_completed

    home = _homes(client, tasks)
    by_key = {}
    futures = []
    for task in tasks:
        key = f"bimnav-mission-{task['task_id']}"
        by_key[key] = task
        where = home.get(_group(task))
        placement = {"workers": [where], "allow_other_workers": True} if where else {}
        futures.append(client.submit(run_task, task, key=key, pure=True, retries=1, **placement))
    for future, rows in as_completed(futures, with_results=True):
        on_rows(by_key[future.key], rows)
        future.release()


def _group(task: dict[str, Any]) -> str:
    return f"{task['model']}|{task.get('storey')}|{json.dumps(task['config'].get('robot'), sort_keys=True)}"


def _homes(client: Any, tasks: list[dict[str, Any]]) -> dict[str, str]:
    """A home worker per model group, the biggest groups first to the least loaded worker.

    Only a preference (``allow_other_workers``): an idle or surviving worker still takes any
    task. It keeps each model's floor on one worker instead of preparing it on every worker.
    """
    workers = sorted(client.scheduler_info().get("workers", {}))
    if len(workers) < 2:
        return {}
    sizes: dict[str, int] = {}
    for t in tasks:
        sizes[_group(t)] = sizes.get(_group(t), 0) + 1
    load = dict.fromkeys(workers, 0)
    home = {}
    for group, n in sorted(sizes.items(), key=lambda kv: (-kv[1], kv[0])):
        w = min(workers, key=lambda w: (load[w], w))
        home[group] = w
        load[w] += n
    return home


def run_batch(tasks: list[dict[str, Any]], out: str | Path, *, scheduler: str = "local", workers: int | None = None,
              resume: bool = True, progress: bool = True, client: Any = None) -> BatchSummary:
    """Run mission tasks (:func:`bimnav.batch.expand_jobs`) and write one row per mission and planner to ``out``.

    Parameters
    ----------
    tasks
        From :func:`bimnav.batch.expand_jobs`.
    out
        ``.parquet`` (default) or ``.jsonl``; rows already there (and in its journal) are kept and
        their tasks skipped when ``resume``.
    scheduler
        ``serial``, ``local`` or ``tcp://HOST:PORT`` (see the module docs).
    workers
        Worker processes of a ``local`` cluster.
    progress
        A tqdm bar on stderr.
    """
    import time

    from tqdm import tqdm

    out = Path(out)
    if not out.name.lower().endswith((".parquet", ".pq", ".jsonl", ".ndjson")):
        raise InputError(f"--out {out}: the name must end in .parquet or .jsonl")
    if out.exists() and out.is_dir():
        raise InputError(f"--out {out} is a folder", "give a file name ending in .parquet or .jsonl")
    if not out.parent.exists():
        raise InputError(f"the folder of --out {out} does not exist")
    if client is None:
        check_scheduler(scheduler)
    if not _is_jsonl(out):
        _need("pyarrow.parquet", "a Parquet output (.jsonl needs nothing)")  # before any mission runs
    journal = journal_path(out)
    if not resume:
        for p in {out, journal}:
            if p.exists():
                p.unlink()
    old_rows = read_rows(out)
    done = done_tasks(old_rows)
    todo = [t for t in tasks if t["task_id"] not in done]
    ids = [t["task_id"] for t in tasks]
    if len(set(ids)) != len(ids):
        raise InputError("two tasks share one task_id (the same job twice?)")
    summary = BatchSummary(tasks=len(tasks), skipped=len(tasks) - len(todo), ran=0, rows=0, failed_rows=0, out=out)
    bar = tqdm(total=len(tasks), initial=summary.skipped, file=sys.stderr, disable=not progress, unit="mission",
               dynamic_ncols=True, desc="missions")
    t0 = time.perf_counter()
    seen: set[str] = set(done)
    try:
        with journal.open("a", encoding="utf-8") as fh:
            if _ends_mid_line(journal):
                fh.write("\n")  # a killed run's half-written last line stays alone (and is skipped)
            def on_rows(task: dict[str, Any], rows: list[dict[str, Any]]) -> None:
                if task["task_id"] in seen:  # a retried task that had finished after all: keep one copy
                    return
                seen.add(task["task_id"])
                fh.write("".join(json.dumps(_clean(r), allow_nan=False) + "\n" for r in rows))
                fh.flush()
                summary.ran += 1
                summary.rows += len(rows)
                for r in rows:
                    summary.by_status[r["status"]] = summary.by_status.get(r["status"], 0) + 1
                summary.failed_rows += sum(r["status"] != "ok" for r in rows)
                bar.update(1)

            run_tasks(todo, scheduler=scheduler, workers=workers, on_rows=on_rows, client=client)
    except OSError as exc:
        raise OutputError(f"cannot write {journal}: {exc.strerror or exc}") from None
    finally:
        bar.close()
        summary.elapsed_s = time.perf_counter() - t0
        if not _is_jsonl(out) and journal.exists():
            write_parquet(out, read_rows(out))
            journal.unlink()
    return summary
