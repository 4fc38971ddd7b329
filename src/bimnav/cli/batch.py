"""``bimnav batch``: many missions over many models, on Dask, streamed to Parquet (docs/batch.md)."""

from __future__ import annotations

import argparse
import sys

from ..batch import expand_jobs, read_jobs, run_batch
from ..batch.engine import check_scheduler
from .common import SETTINGS, add_config_option, mission_config


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("batch", help="run the missions of a JOBS.yaml on Dask and stream one row per "
                                     "mission and planner to Parquet",
                       description="Run every mission of every job in JOBS.yaml (models, random or given "
                                   "missions, planners, settings) on a Dask cluster; rows go to --out as "
                                   "missions finish; a second run skips what is already there.")
    p.add_argument("jobs", metavar="JOBS.yaml", help="the jobs file (see docs/batch.md)")
    p.add_argument("--out", required=True, help="results file: .parquet (default format) or .jsonl")
    add_scheduler_options(p, default="local")
    p.add_argument("--restart", action="store_true", help="discard rows already in --out instead of resuming")
    add_config_option(p)
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def add_scheduler_options(p: argparse.ArgumentParser, default: str) -> None:
    g = p.add_argument_group("where missions run")
    g.add_argument("--scheduler", default=default, type=_scheduler,
                   help=f"serial (this process), local (a LocalCluster of processes) or tcp://HOST:PORT "
                        f"(an existing Dask scheduler) (default {default})")
    g.add_argument("--workers", type=_workers, default=None,
                   help="worker processes of --scheduler local (default: the CPU count)")


def _scheduler(text: str) -> str:
    try:
        return check_scheduler(text)
    except Exception as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= 256:
        raise argparse.ArgumentTypeError(f"--workers must be a whole number from 1 to 256, got {text!r}")
    return n


def setting_names() -> dict[str, tuple[str | None, str]]:
    """The CLI's setting names (every command's), as a job's ``settings:`` takes them."""
    from . import build_parser

    if len(SETTINGS) < 10:
        build_parser()
    names = dict(SETTINGS)
    return names


def run(args: argparse.Namespace) -> int:
    base = mission_config(args)
    tasks = expand_jobs(read_jobs(args.jobs), setting_names(), base)
    summary = run_batch(tasks, args.out, scheduler=args.scheduler, workers=args.workers,
                        resume=not args.restart, progress=not args.quiet)
    statuses = ", ".join(f"{n} {s}" for s, n in sorted(summary.by_status.items())) or "none"
    print(f"{summary.tasks} missions: {summary.skipped} already in {summary.out}, {summary.ran} run "
          f"({summary.missions_per_s:.2f}/s) -> {summary.rows} rows ({statuses})", file=sys.stderr)
    print(summary.out)
    return 0
