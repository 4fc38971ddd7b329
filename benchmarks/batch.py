"""Missions per second: serial ``evaluate`` against ``bimnav batch`` on 1 and 2 local Dask workers.

    python -m benchmarks.batch throughput --missions 5            # the ratio table
    python -m benchmarks.batch survive --missions 50 --out /tmp/b.parquet   # kill a worker, kill the batch, resume

``throughput`` (after warming this process's geometry caches and numba kernels) plans the same
seeded random missions (``--missions`` per shared model, the
planners of ``--planners``) in one run: serial in this process (what ``bimnav evaluate`` does:
prepare each model, plan its missions), ``run_batch`` serially (the same plus the batch's row
metrics), and ``run_batch`` on a LocalCluster of 1 and 2 worker processes (cluster start-up
timed apart), twice each: *cold* (each fresh worker imports bimnav, loads the models from the
warm on-disk geometry cache and prepares their floors) and *warm* (the workers' floor caches
hold them: the steady state of a long batch). Prints one JSON line per measurement and a table.

``survive`` runs ``bimnav batch`` as a subprocess over every shared model x ``--missions``
missions with 2 workers, SIGKILLs one worker process once a quarter of the missions are in,
SIGKILLs the whole batch once half are in, then runs it again (resume) and checks every
mission is in the output exactly once.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SHARED = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "ifc"
MODELS = ("AC20-FZK-Haus.ifc", "duplex.ifc", "SampleHouse4.ifc", "3rooms_Heater_AirTerminal_Table_with_SB.ifc")


def jobs_yaml(path: Path, missions: int, planners: list[str]) -> Path:
    import yaml

    jobs = [{"model": str(SHARED / m), "missions": missions, "seed": 0, "planners": planners} for m in MODELS]
    path.write_text(yaml.safe_dump({"jobs": jobs}), encoding="utf-8")
    return path


def throughput(missions: int, planners: list[str], workers: list[int]) -> list[dict]:
    from distributed import Client, LocalCluster

    from bimnav.batch import clear_cache, expand_jobs, read_jobs, run_batch
    from bimnav.mission import MissionConfig, prepare_floor
    from bimnav.mission.evaluate import evaluate

    out = []
    tmp = Path(tempfile.mkdtemp(prefix="bimnav-bench-batch-"))
    tasks = expand_jobs(read_jobs(jobs_yaml(tmp / "jobs.yaml", missions, planners)))
    config = MissionConfig(planners=tuple(planners), outputs={"figures": False})
    floors = [prepare_floor(SHARED / m, config) for m in MODELS]  # warm the geometry caches
    evaluate(floors[-1], missions=2, seed=99, config=config)  # and this process's numba kernels
    clear_cache()
    runs = []
    for _ in range(2):  # twice: the machine is shared, keep the faster (ratios stay conservative)
        t0 = time.perf_counter()
        n = 0
        for m in MODELS:
            ev = evaluate(prepare_floor(SHARED / m, config), missions=missions, seed=0, config=config)
            n += len(ev.missions) + len(ev.failures)
        runs.append(time.perf_counter() - t0)
    serial = min(runs)
    out.append({"mode": "serial evaluate", "workers": 0, "missions": n, "time_s": round(serial, 2),
                "missions_per_s": round(n / serial, 3), "runs_s": [round(r, 2) for r in runs]})
    print(json.dumps(out[-1]), flush=True)
    clear_cache()
    t0 = time.perf_counter()
    s = run_batch(tasks, tmp / "serial.parquet", scheduler="serial", resume=False, progress=False)
    run = time.perf_counter() - t0
    out.append({"mode": "batch serial", "workers": 0, "missions": s.ran, "time_s": round(run, 2),
                "missions_per_s": round(s.ran / run, 3), "vs_serial": round(serial / run, 3)})
    print(json.dumps(out[-1]), flush=True)
    for w in workers:
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=w, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=":0", silence_logs=40)
        client = Client(cluster)
        client.wait_for_workers(w)
        client.run(lambda: __import__("bimnav.batch"))  # imports, numba kernels load lazily per worker
        startup = time.perf_counter() - t0
        for phase in ("cold", "warm"):  # cold: workers load and prepare every model; warm: their caches hold them
            t1 = time.perf_counter()
            s = run_batch(tasks, tmp / f"w{w}-{phase}.parquet", client=client, resume=False, progress=False)
            run = time.perf_counter() - t1
            out.append({"mode": f"batch LocalCluster {phase}", "workers": w, "missions": s.ran,
                        "time_s": round(run, 2), "startup_s": round(startup, 2),
                        "missions_per_s": round(s.ran / run, 3), "vs_serial": round(serial / run, 3)})
            print(json.dumps(out[-1]), flush=True)
        client.close()
        cluster.close()
    print(f"\n{'mode':<27} {'workers':>7} {'missions':>8} {'time (s)':>9} {'missions/s':>10} {'vs serial':>9}")
    for r in out:
        print(f"{r['mode']:<27} {r['workers']:>7} {r['missions']:>8} {r['time_s']:>9.2f} {r['missions_per_s']:>10.3f} "
              f"{r.get('vs_serial', 1.0):>9.2f}")
    return out


def _rows(out: Path) -> int:
    from bimnav.batch import read_rows

    return len({r["task_id"] for r in read_rows(out)})


def _workers_of(pid: int) -> list[int]:
    import psutil

    return [c.pid for c in psutil.Process(pid).children(recursive=True)
            if "spawn_main" in " ".join(c.cmdline())]


def survive(missions: int, planners: list[str], out: Path, workers: int) -> dict:
    tmp = Path(tempfile.mkdtemp(prefix="bimnav-survive-"))
    jobs = jobs_yaml(tmp / "jobs.yaml", missions, planners)
    total = missions * len(MODELS)
    cmd = [sys.executable, "-m", "bimnav.cli", "batch", str(jobs), "--out", str(out), "--workers", str(workers),
           "--restart", "-q"]
    report: dict = {"missions": total, "workers": workers}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, start_new_session=True)
    killed_worker = batch_killed = False
    while proc.poll() is None:
        time.sleep(1.0)
        done = _rows(out) if (out.exists() or out.with_name(out.name + ".part.jsonl").exists()) else 0
        if not killed_worker and done >= total // 4:
            pids = _workers_of(proc.pid)
            if pids:
                os.kill(pids[0], signal.SIGKILL)
                killed_worker = True
                report["worker_killed_at"] = done
                print(f"killed worker {pids[0]} after {done} missions", flush=True)
        if killed_worker and not batch_killed and done >= total // 2:
            os.killpg(proc.pid, signal.SIGKILL)
            batch_killed = True
            report["batch_killed_at"] = done
            print(f"killed the whole batch after {done} missions", flush=True)
    proc.wait()
    first = time.perf_counter() - t0
    report["first_run_s"] = round(first, 1)
    report["after_first_run"] = _rows(out)
    t1 = time.perf_counter()
    resumed = subprocess.run([c for c in cmd if c != "--restart"], check=False, capture_output=True, text=True)
    report["resume_s"] = round(time.perf_counter() - t1, 1)
    report["resume_stderr"] = resumed.stderr.strip().splitlines()[-1:] if resumed.stderr else []
    import pandas as pd

    df = pd.read_parquet(out)
    per = df.groupby("task_id").size()
    report.update({"rows": len(df), "tasks_in_output": int(per.size), "each_once": bool(
        per.size == total and (df.groupby(["task_id", "planner"]).size() == 1).all()),
        "status": df["status"].value_counts().to_dict(),
        "missions_per_s_overall": round(total / (first + report["resume_s"]), 3)})
    print(json.dumps(report), flush=True)
    return report


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mode", choices=["throughput", "survive"])
    p.add_argument("--missions", type=int, default=5, help="missions per shared model")
    p.add_argument("--planners", default="mha", help="comma-separated planners besides naive A*")
    p.add_argument("--workers", default="1,2", help="throughput: worker counts; survive: the first one")
    p.add_argument("--out", default=None, help="survive: the Parquet output")
    args = p.parse_args(argv)
    planners = [x for x in args.planners.split(",") if x]
    workers = [int(x) for x in args.workers.split(",")]
    if args.mode == "throughput":
        throughput(args.missions, planners, workers)
    else:
        out = Path(args.out or tempfile.mkdtemp(prefix="bimnav-survive-out-"))
        out = out if out.suffix else out / "results.parquet"
        survive(args.missions, planners, out, max(workers))
    return 0


if __name__ == "__main__":
    sys.exit(main())
