"""Batches of missions over many models, serially or on Dask, streamed to Parquet (docs/batch.md).

>>> from bimnav.examples import example_path
>>> tasks = expand_jobs([{"model": str(example_path("corridor.json")), "missions": 2, "seed": 1}])
>>> [t["mission"] for t in tasks], tasks[0]["task_id"] != tasks[1]["task_id"]
([0, 1], True)
"""

from .engine import (
           COLUMNS,
           BatchSummary,
           check_scheduler,
           read_rows,
           run_batch,
           run_tasks,
           write_parquet,
)
from .evaluate import evaluate_on
from .jobs import expand_jobs, job_config, read_jobs
from .worker import cached_floor, clear_cache, run_task, worker_stats

__all__ = ["COLUMNS", "BatchSummary", "cached_floor", "check_scheduler", "clear_cache", "evaluate_on",
           "expand_jobs", "job_config", "read_jobs", "read_rows", "run_batch", "run_task", "run_tasks",
           "worker_stats", "write_parquet"]
