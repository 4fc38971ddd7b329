"""bimnav batch: JOBS.yaml, Parquet/JSONL rows, failures as rows, resume, a real LocalCluster with a killed worker."""

import json
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from bimnav.batch import (
    COLUMNS,
    evaluate_on,
    expand_jobs,
    read_jobs,
    read_rows,
    run_batch,
    worker_stats,
)
from bimnav.batch.engine import journal_path
from bimnav.cli import main
from bimnav.cli.batch import setting_names
from bimnav.errors import InputError
from bimnav.examples import example_path
from bimnav.mission import MissionConfig, prepare_floor
from bimnav.mission.evaluate import evaluate

CORRIDOR = str(example_path("corridor.json"))
SUITE = str(example_path("suite_scenario1.ifc"))
OFFICE = str(example_path("office_lifts_ramp.ifc"))
ISSUE_COLUMNS = ["model", "storey", "mission", "planner", "status", "error", "start_x", "start_y", "goal_x", "goal_y",
                 "path_length_m", "ado_m", "min_clearance_m", "exposure", "hazard_clearance_m", "time_s"]
COMPARED = ["task_id", "model", "storey", "mission", "planner", "status", "start_x", "start_y", "goal_x", "goal_y",
            "path_length_m", "ado_m", "min_clearance_m", "exposure", "hazard_clearance_m", "expansions"]


def write_jobs(path: Path, jobs: list) -> Path:
    path.write_text(yaml.safe_dump({"jobs": jobs}), encoding="utf-8")
    return path


def small_jobs(tmp_path: Path, extra: list | None = None) -> Path:
    return write_jobs(tmp_path / "jobs.yaml", [
        {"model": CORRIDOR, "missions": 3, "seed": 2, "planners": ["mha", "cost"]},
        {"model": CORRIDOR, "missions": [{"start": [0.5, 1.0], "goal": [8.5, 8.0]},
                                         {"start": [-40.0, 1.0], "goal": [8.5, 8.0]}],
         "settings": {"robot_radius": 0.25, "heuristic": "geodesic"}},
        *(extra or []),
    ])


def table(rows) -> pd.DataFrame:
    df = pd.DataFrame(rows)[COMPARED]
    return df.sort_values(["task_id", "planner"]).reset_index(drop=True)


def test_serial_batch_rows_columns_failures_and_resume(tmp_path, capsys):
    jobs = small_jobs(tmp_path)
    out = tmp_path / "results.parquet"
    assert main(["batch", str(jobs), "--out", str(out), "--scheduler", "serial", "-q"]) == 0
    df = pd.read_parquet(out)
    assert list(df.columns) == list(COLUMNS) and set(ISSUE_COLUMNS) <= set(df.columns)
    assert len(df) == 3 * 3 + 2 * 2  # (astar + mha + cost) x 3, (astar + mha) x 2
    assert not journal_path(out).exists()
    bad = df[df["start_x"] == -40.0]
    assert set(bad["status"]) == {"failed"} and bad["error"].str.contains("off the map").all()
    ok = df[df["status"] == "ok"]
    assert (ok["path_length_m"] > 0).all() and (ok["exposure"] >= 0).all() and ok["error"].isna().all()
    assert (df.groupby(["task_id", "planner"]).size() == 1).all()
    # the safe planners keep more distance from the dangers than naive A*, measured alike
    per = ok.pivot_table(index="task_id", columns="planner", values="exposure")
    assert (per["mha"].dropna() <= per["astar"].dropna() + 1e-9).mean() >= 0.5
    capsys.readouterr()
    assert main(["batch", str(jobs), "--out", str(out), "--scheduler", "serial", "-q"]) == 0
    assert "5 already in" in capsys.readouterr().err
    assert len(pd.read_parquet(out)) == len(df)


def test_resume_runs_only_what_is_missing(tmp_path):
    tasks = expand_jobs(read_jobs(small_jobs(tmp_path)), setting_names())
    out = tmp_path / "r.jsonl"
    first = run_batch(tasks[:2], out, scheduler="serial", progress=False)
    assert first.ran == 2
    with out.open("a") as fh:
        fh.write('{"task_id": "half-written')  # a run killed mid-line
    second = run_batch(tasks, out, scheduler="serial", progress=False)
    assert (second.skipped, second.ran) == (2, len(tasks) - 2)
    rows = read_rows(out)
    assert sorted({r["task_id"] for r in rows}) == sorted(t["task_id"] for t in tasks)
    whole = run_batch(tasks, tmp_path / "whole.jsonl", scheduler="serial", progress=False, resume=False)
    assert whole.ran == len(tasks)
    pd.testing.assert_frame_equal(table(rows), table(read_rows(tmp_path / "whole.jsonl")))


def test_heavy_work_once_per_model_per_worker(tmp_path):
    from bimnav.batch import clear_cache

    clear_cache()
    before = worker_stats()
    tasks = expand_jobs([{"model": CORRIDOR, "missions": 4, "seed": 0}])
    run_batch(tasks, tmp_path / "c.parquet", scheduler="serial", progress=False)
    after = worker_stats()
    assert after["prepared"] - before["prepared"] == 1
    assert after["reused"] - before["reused"] >= 3


@pytest.mark.parametrize("jobs, needle", [
    ({"jobs": []}, "non-empty list of jobs"),
    ({"jobs": [{"model": "nope.ifc"}]}, "does not exist"),
    ({"jobs": [{"model": CORRIDOR, "colour": "red"}]}, "unknown key 'colour'"),
    ({"jobs": [{"model": CORRIDOR, "missions": 0}]}, "missions must be between 1"),
    ({"jobs": [{"model": CORRIDOR, "missions": [{"start": [1, 2]}]}]}, "must be {start: [x, y], goal: [x, y]}"),
    ({"jobs": [{"model": CORRIDOR, "settings": {"robot_colour": 1}}]}, "unknown setting 'robot_colour'"),
    ({"jobs": [{"model": CORRIDOR, "settings": {"robot_radius": -1}}]}, "robot radius"),
    ({"jobs": [{"model": CORRIDOR, "planners": ["dijkstra"]}]}, "unknown planner 'dijkstra'"),
])
def test_bad_jobs_are_one_line(tmp_path, capsys, jobs, needle):
    path = tmp_path / "jobs.yaml"
    path.write_text(yaml.safe_dump(jobs))
    assert main(["batch", str(path), "--out", str(tmp_path / "o.parquet"), "--scheduler", "serial", "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "Traceback" not in err[0], err


def test_bad_scheduler_and_out(tmp_path, capsys):
    jobs = small_jobs(tmp_path)
    assert main(["batch", str(jobs), "--out", str(tmp_path / "o.parquet"), "--scheduler", "yarn"]) == 2
    assert "unknown scheduler 'yarn'" in capsys.readouterr().err
    assert main(["batch", str(jobs), "--out", str(tmp_path / "missing" / "o.parquet"), "--scheduler", "serial"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["batch", str(jobs), "--out", str(tmp_path / "o.csv"), "--scheduler", "serial"]) == 2
    assert "must end in .parquet or .jsonl" in capsys.readouterr().err
    (tmp_path / "dir.parquet").mkdir()
    assert main(["batch", str(jobs), "--out", str(tmp_path / "dir.parquet"), "--scheduler", "serial"]) == 2
    assert "is a folder" in capsys.readouterr().err
    with pytest.raises(InputError):
        read_jobs(tmp_path / "none.yaml")


def test_evaluate_on_serial_equals_evaluate():
    cfg = MissionConfig(planners=("mha",))
    ev_serial = evaluate(prepare_floor(CORRIDOR, cfg), missions=3, seed=4, config=cfg)
    ev_batch, storey = evaluate_on(CORRIDOR, cfg, missions=3, seed=4, scheduler="serial")
    assert storey == "Level 1"

    def strip(ev):
        doc = json.loads(json.dumps(ev.as_dict()))
        for row in doc["mission_results"]:
            row.pop("time_s")
            for r in row["results"].values():
                r.pop("time_s")
        for s in doc["planners"].values():
            s.pop("time_s")
        doc["baseline"].pop("time_s")
        return doc

    assert strip(ev_serial) == strip(ev_batch)


# --- a real LocalCluster ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    lc = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=":0",
                      silence_logs=40)
    client = Client(lc)
    yield client
    client.close()
    lc.close()


@pytest.mark.slow
def test_cluster_batch_survives_a_killed_worker_and_equals_serial(tmp_path, cluster, shared_ifc):
    jobs = write_jobs(tmp_path / "jobs.yaml", [
        {"model": SUITE, "missions": 3, "seed": 0, "planners": ["mha"]},
        {"model": OFFICE, "storey": "Upper Floor", "missions": 3, "seed": 1, "planners": ["cost"]},
        {"model": CORRIDOR, "missions": [{"start": [0.5, 1.0], "goal": [8.5, 8.0]},
                                         {"start": [0.5, 1.0], "goal": [99.0, 8.0]}]},
        {"model": str(shared_ifc["3rooms"]), "missions": 3, "seed": 0},
        {"model": str(shared_ifc["samplehouse"]), "missions": 3, "seed": 0, "settings": {"resolution": 0.1}},
    ])
    tasks = expand_jobs(read_jobs(jobs), setting_names())
    out = tmp_path / "cluster.parquet"
    result = {}
    runner = threading.Thread(target=lambda: result.setdefault("s", run_batch(tasks, out, client=cluster,
                                                                              progress=False)))
    runner.start()
    journal = journal_path(out)
    deadline = time.time() + 300
    while time.time() < deadline and not (journal.exists() and len(read_rows(out)) >= 2):
        time.sleep(0.2)
    done_at_kill = len({r["task_id"] for r in read_rows(out)})
    pids = cluster.run(os.getpid)
    os.kill(next(iter(pids.values())), signal.SIGKILL)
    runner.join(600)
    assert not runner.is_alive()
    summary = result["s"]
    assert done_at_kill < len(tasks), "the worker was killed after the batch had finished"
    assert summary.ran == len(tasks)
    df = pd.read_parquet(out)
    assert sorted(df["task_id"].unique()) == sorted(t["task_id"] for t in tasks)
    assert (df.groupby(["task_id", "planner"]).size() == 1).all()
    assert set(ISSUE_COLUMNS) <= set(df.columns)
    assert set(df.loc[df["goal_x"] == 99.0, "status"]) == {"failed"}
    assert (df["status"] == "ok").sum() >= len(df) - 2 - 2  # only the off-map mission fails (x2 planners)
    serial = run_batch(tasks, tmp_path / "serial.parquet", scheduler="serial", progress=False)
    assert serial.ran == len(tasks)
    a, b = table(df), table(pd.read_parquet(tmp_path / "serial.parquet"))
    pd.testing.assert_frame_equal(a, b)
    again = run_batch(tasks, out, client=cluster, progress=False)
    assert (again.skipped, again.ran) == (len(tasks), 0)
    address = cluster.scheduler.address  # the same cluster, reached as --scheduler tcp://HOST:PORT
    assert address.startswith("tcp://127.0.0.1:")
    by_tcp = run_batch(tasks[:3], tmp_path / "tcp.jsonl", scheduler=address, progress=False)
    assert by_tcp.ran == 3
    pd.testing.assert_frame_equal(table(read_rows(tmp_path / "tcp.jsonl")),
                                  table(b[b["task_id"].isin([t["task_id"] for t in tasks[:3]])]).reset_index(drop=True),
                                  check_dtype=False)


@pytest.mark.slow
def test_unreachable_scheduler_is_one_line(tmp_path, capsys):
    jobs = small_jobs(tmp_path)
    assert main(["batch", str(jobs), "--out", str(tmp_path / "o.parquet"), "--scheduler", "tcp://127.0.0.1:9", "-q"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot reach the Dask scheduler" in err[0], err


@pytest.mark.slow
def test_cluster_evaluate_equals_serial(cluster):
    cfg = MissionConfig(planners=("mha_smoothed", "cost"))
    ev_cluster, _ = evaluate_on(SUITE, cfg, missions=4, seed=3, client=cluster)
    ev_serial = evaluate(prepare_floor(SUITE, cfg), missions=4, seed=3, config=cfg)
    got = [(m["start"], m["goal"], {k: v["path_length_m"] for k, v in m["results"].items()})
           for m in ev_cluster.missions]
    want = [(m["start"], m["goal"], {k: v["path_length_m"] for k, v in m["results"].items()})
            for m in ev_serial.missions]
    assert got == want and len(got) == 4
    assert np.isfinite([ev_cluster.planners["cost"]["length_ratio"]["median"]]).all()


def test_evaluate_cli_keeps_its_output_with_a_scheduler_option(capsys):
    assert main(["evaluate", CORRIDOR, "--missions", "2", "--planners", "mha", "--json", "-q"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {"missions", "failures", "planners", "baseline", "mission_results", "model", "storey"} <= set(doc)
    assert main(["evaluate", CORRIDOR, "--missions", "2", "--planners", "mha", "--json", "-q",
                 "--scheduler", "serial"]) == 0
    assert json.loads(capsys.readouterr().out)["missions"] == doc["missions"]


@pytest.mark.slow
def test_evaluate_cli_on_a_one_worker_local_cluster_equals_serial(capsys):
    args = ["evaluate", CORRIDOR, "--missions", "3", "--seed", "5", "--planners", "cost", "--json", "-q"]
    assert main(args) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main(args + ["--scheduler", "local", "--workers", "1"]) == 0
    local = json.loads(capsys.readouterr().out)
    # the serial run also lists the danger table it assessed (the cluster assesses on its workers)
    assert set(local) == set(serial) - {"families"} and local["storey"] == serial["storey"]
    lengths = [[r["path_length_m"] for r in m["results"].values()] for m in local["mission_results"]]
    assert lengths == [[r["path_length_m"] for r in m["results"].values()] for m in serial["mission_results"]]
