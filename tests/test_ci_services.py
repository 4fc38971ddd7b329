"""The services `.ci/run` starts for the tests — the plan service and a Dask cluster — used as a
client would use them. Outside CI, without them, these tests skip with the reason; in CI they fail.

Start them by hand with ``eval "$(bash .ci/services.sh start)"`` (and ``bash .ci/services.sh stop``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

import bimnav
from bimnav.cli import main

CORRIDOR = Path(bimnav.__file__).parent / "examples" / "corridor.json"


def _needs(*names: str) -> dict[str, str]:
    missing = [n for n in names if not os.environ.get(n)]
    if missing:
        message = f"{', '.join(missing)} not set: start the services with .ci/services.sh"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return {n: os.environ[n] for n in names}


def test_the_running_plan_service_plans_changes_and_replans():
    import httpx

    env = _needs("BIMNAV_SERVICE_URL", "BIMNAV_SERVICE_TOKEN")
    url, auth = env["BIMNAV_SERVICE_URL"], {"Authorization": f"Bearer {env['BIMNAV_SERVICE_TOKEN']}"}
    with httpx.Client(base_url=url, timeout=120) as http:
        assert http.get("/v1/health").status_code == 200
        assert http.get("/v1/models").status_code == 401  # no token
        names = [m["name"] for m in http.get("/v1/models", headers=auth).json()["models"]]
        assert "corridor.json" in names
        body = {"model": "corridor.json", "start": [0.8, 1.25], "goal": [8.75, 8.3], "planner": "astar"}
        first = http.post("/v1/plan", json=body, headers=auth)
        assert first.status_code == 200, first.text
        before = first.json()
        api = bimnav.run_mission(CORRIDOR, bimnav.MissionConfig(planners=("astar",)), start=(0.8, 1.25),
                                 goal=(8.75, 8.3))
        assert before["metrics"]["path_length_m"] == pytest.approx(api.chosen.metrics["path_length_m"], abs=1e-6)
        # the CLI's --keep-out, as a mapping: {} drops the default margins, a stricter rule lengthens the path
        free = http.post("/v1/plan", json={**body, "keep_out": {}}, headers=auth).json()
        strict = http.post("/v1/plan", json={**body, "keep_out": {"0.8": 0.8}}, headers=auth).json()
        unkept = bimnav.run_mission(CORRIDOR, bimnav.MissionConfig(planners=("astar",), safety={"keep_out": {}}),
                                    start=(0.8, 1.25), goal=(8.75, 8.3))
        assert free["metrics"]["path_length_m"] == pytest.approx(unkept.chosen.metrics["path_length_m"], abs=1e-6)
        assert strict["metrics"]["path_length_m"] >= before["metrics"]["path_length_m"] - 1e-9
        # a pallet dropped on the naive path's middle
        x, y = before["path"][len(before["path"]) // 2]
        change = {"changes": [{"op": "add", "id": f"ci-pallet-{os.getpid()}", "family": "Pallet", "danger": 0.3,
                               "box": {"x": x, "y": y, "width": 0.6, "depth": 0.6}}]}
        r = http.post("/v1/models/corridor.json/changes", json=change, headers=auth)
        assert r.status_code == 200, r.text
        version = r.json()["scene_version"]
        after = http.post("/v1/plan", json=body, headers=auth).json()
        assert after["scene_version"] == version > before["scene_version"]
        assert min(abs(px - x) + abs(py - y) for px, py in after["path"]) > 0.3


def test_a_batch_on_the_running_dask_cluster_equals_a_serial_batch(tmp_path, capsys):
    import pandas as pd

    env = _needs("BIMNAV_DASK_SCHEDULER")
    jobs = tmp_path / "jobs.yaml"
    jobs.write_text(f"jobs:\n  - model: {CORRIDOR}\n    missions: 6\n    seed: 3\n    planners: [mha]\n")
    assert main(["batch", str(jobs), "--out", str(tmp_path / "cluster.parquet"), "--scheduler",
                 env["BIMNAV_DASK_SCHEDULER"], "-q"]) == 0
    assert main(["batch", str(jobs), "--out", str(tmp_path / "serial.parquet"), "--scheduler", "serial", "-q"]) == 0
    capsys.readouterr()
    cluster = pd.read_parquet(tmp_path / "cluster.parquet").sort_values(["mission", "planner"]).reset_index(drop=True)
    serial = pd.read_parquet(tmp_path / "serial.parquet").sort_values(["mission", "planner"]).reset_index(drop=True)
    assert len(cluster) == 12 and (cluster["status"] == "ok").all()
    for column in ("model", "mission", "planner", "status", "start_x", "start_y", "goal_x", "goal_y",
                   "path_length_m", "ado_m", "min_clearance_m", "exposure", "hazard_clearance_m"):
        assert column in cluster.columns
    assert cluster["path_length_m"].tolist() == pytest.approx(serial["path_length_m"].tolist())
    json.dumps(cluster.drop(columns=["time_s"]).to_dict("records"), default=str)
