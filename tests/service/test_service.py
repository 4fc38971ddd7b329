"""The real service on a loopback port, driven with httpx: auth, names, limits, errors, live changes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import httpx
import numpy as np
import pytest
from livemap_scenes import two_rooms, write

from bimnav import MissionConfig
from bimnav.examples import example_path
from bimnav.service import ServerThread, ServiceSettings, Token

WRITE = "w-" + "0123456789abcdef" * 2
READ = "r-" + "fedcba9876543210" * 2
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    folder = tmp_path_factory.mktemp("models")
    shutil.copy(example_path("corridor.json"), folder / "corridor.json")
    write(two_rooms(7, n=0), folder, "rooms")
    write(two_rooms(8, n=0), folder, "rooms2")
    (folder.parent / "secret.json").write_text(json.dumps(two_rooms(9, n=0)), encoding="utf-8")
    return folder


@pytest.fixture(scope="module")
def server(models):
    settings = ServiceSettings(models_dir=models, max_body_bytes=8192, max_plans_per_model=2)
    with ServerThread(settings, tokens=[Token(WRITE.encode(), "write"), Token(READ.encode(), "read")]) as url:
        yield url


def client(url, token=WRITE):
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    return httpx.Client(base_url=url, headers=headers, timeout=60)


def error_of(r, status):
    assert r.status_code == status, r.text
    body = r.json()
    assert body["status"] == status and isinstance(body["error"], str) and "\n" not in body["error"]
    return body["error"]


PLAN = {"model": "rooms.json", "start": [1.0, 1.0], "goal": [11.0, 1.0], "planner": "cost"}


def test_health_needs_no_token_and_the_rest_does(server):
    assert client(server, None).get("/v1/health").json()["status"] == "ok"
    assert "missing bearer token" in error_of(client(server, None).get("/v1/models"), 401)
    assert client(server, None).get("/v1/models").headers["www-authenticate"] == "Bearer"
    assert "invalid bearer token" in error_of(client(server, "not-the-token-at-all").get("/v1/models"), 401)
    assert "invalid bearer token" in error_of(client(server, WRITE[:-1]).get("/v1/models"), 401)
    r = httpx.get(server + "/v1/models", headers={"Authorization": f"Basic {WRITE}"})
    assert "malformed Authorization" in error_of(r, 401)
    names = [m["name"] for m in client(server, READ).get("/v1/models").json()["models"]]
    assert names == ["corridor.json", "rooms.json", "rooms2.json"]


def test_read_token_plans_but_cannot_change(server):
    assert client(server, READ).post("/v1/plan", json=PLAN).status_code == 200
    r = client(server, READ).post("/v1/models/rooms2.json/changes",
                                  json={"changes": [{"op": "door", "id": "D-south", "state": "closed"}]})
    assert "may only read" in error_of(r, 403)


@pytest.mark.parametrize("name", ["../secret.json", "..%2Fsecret.json", "%2e%2e%2fsecret.json", "/etc/passwd",
                                  "..", ".", "rooms.json/../../secret.json", "C:\\secret.json", "rooms.JSON.bak"])
def test_no_model_name_reaches_outside_the_folder(server, name):
    c = client(server)
    r = c.post("/v1/plan", json={**PLAN, "model": name})
    assert r.status_code == 404 and "no model" in r.json()["error"]
    r = c.get(f"/v1/models/{name}/storeys")
    assert r.status_code == 404 and r.json()["status"] == 404
    r = c.get(f"/v1/models/{name}/map", params={"format": "pgm"})
    assert r.status_code == 404


def test_oversized_bodies_are_413_declared_or_streamed(server):
    big = {**PLAN, "search": {"w1": 1.5, "pad": "x" * 20_000}}
    assert "larger than 8192 bytes" in error_of(client(server).post("/v1/plan", json=big), 413)

    def chunks():
        for _ in range(20):
            yield b" " * 1024

    r = client(server).post("/v1/plan", content=chunks(), headers={"content-type": "application/json"})
    error_of(r, 413)


def test_malformed_and_invalid_bodies_are_422(server):
    c = client(server)
    assert "not valid JSON" in error_of(c.post("/v1/plan", content=b'{"model": ', headers={"content-type": "application/json"}), 422)
    assert "start" in error_of(c.post("/v1/plan", json={**PLAN, "start": [1.0]}), 422)
    assert "extra" in error_of(c.post("/v1/plan", json={**PLAN, "robot_radius_m": 0.3}), 422).lower()
    assert "greater than or equal" in error_of(c.post("/v1/plan", json={**PLAN, "robot_radius": -1}), 422)
    # keep_out takes the CLI's rules, {danger threshold: metres}; a bare number or a bad threshold is refused
    error_of(c.post("/v1/plan", json={**PLAN, "keep_out": 0.5}), 422)
    assert "outside [0, 1]" in error_of(c.post("/v1/plan", json={**PLAN, "keep_out": {"1.5": 1.0}}), 400)
    r = c.post("/v1/models/rooms.json/changes", json={"changes": [{"op": "teleport", "id": "x"}]})
    error_of(r, 422)


def test_library_errors_map_to_status_codes(server):
    c = client(server)
    assert "is inside 'Basic Wall:Partition'" in error_of(c.post("/v1/plan", json={**PLAN, "start": [6.0, 0.5]}), 400)
    assert "off the map" in error_of(c.post("/v1/plan", json={**PLAN, "goal": [99.0, 1.0]}), 400)
    assert "unknown planner" in error_of(c.post("/v1/plan", json={**PLAN, "planner": "dijkstra"}), 400)
    assert "storey" in error_of(c.post("/v1/plan", json={**PLAN, "storey": "Level 9"}), 404).lower()
    r = c.post("/v1/models/rooms.json/changes", json={"changes": [{"op": "move", "id": "ghost", "dx": 1, "dy": 0}]})
    assert "no object 'ghost'" in error_of(r, 404)
    r = c.post("/v1/models/rooms.json/changes", json={"base_version": 99, "changes": [{"op": "danger", "family": "Basic Wall:Partition", "danger": 0.3}]})
    assert "not 99" in error_of(r, 409)


def _through(path, x0, x1, y0, y1):
    p = np.asarray(path)
    return bool(((p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)).any())


def test_a_blocking_change_reroutes_and_the_version_is_reported(server):
    c = client(server)
    before = c.post("/v1/plan", json=PLAN).json()
    version = before["scene_version"]
    assert _through(before["path"], 5.5, 6.5, 1.8, 2.7)  # through the south door
    r = c.post("/v1/models/rooms.json/changes", json={"changes": [
        {"op": "add", "id": "pallet-1", "family": "Pallet", "danger": 0.3,
         "box": {"x": 5.3, "y": 2.25, "width": 0.8, "depth": 1.4}}]})
    assert r.status_code == 200 and r.json()["scene_version"] == version + 1
    after = c.post("/v1/plan", json=PLAN)
    assert after.headers["x-bimnav-scene-version"] == str(version + 1)
    after = after.json()
    assert after["scene_version"] == version + 1 and after["metrics"]["scene_version"] == version + 1
    assert not _through(after["path"], 4.9, 5.7, 1.55, 2.95)  # never inside the pallet
    assert after["metrics"]["path_length_m"] > before["metrics"]["path_length_m"] + 1.0
    assert {"path_length_m", "ado_m", "min_clearance_m", "expansions", "time_s", "bound", "cost", "cells"} <= set(after["metrics"])
    assert "Pallet" in after["explanation"] or after["closest_approach"]
    nav = c.post("/v1/plan", params={"format": "nav2"}, json=PLAN).json()
    assert nav["header"]["frame_id"] == "map" and len(nav["poses"]) == len(after["path"])
    assert nav["poses"][0]["pose"]["position"]["x"] == pytest.approx(after["path"][0][0])


def test_closing_a_door_changes_the_route(server):
    c = client(server)
    plan = {**PLAN, "model": "rooms2.json", "planner": "mha"}
    before = c.post("/v1/plan", json=plan).json()
    assert _through(before["path"], 5.5, 6.5, 1.8, 2.7)
    r = c.post("/v1/models/rooms2.json/changes", json={"changes": [{"op": "door", "id": "D-south", "state": "closed"}]})
    assert r.status_code == 200
    after = c.post("/v1/plan", json=plan).json()
    assert after["scene_version"] == r.json()["scene_version"]
    assert not _through(after["path"], 5.5, 6.5, 1.8, 2.7)
    assert _through(after["path"], 5.5, 6.5, 3.3, 4.2)  # the north door
    mask = c.get("/v1/models/rooms2.json/danger_mask", params={"format": "pgm"})
    assert mask.status_code == 200 and mask.content.startswith(b"P5\n")
    assert mask.headers["x-bimnav-scene-version"] == str(after["scene_version"])
    assert c.get("/v1/models/rooms2.json/map").text.startswith("image: map.pgm\n")
    assert c.get("/v1/models/rooms2.json/map", params={"format": "png"}).content[:4] == b"\x89PNG"


def test_concurrent_plans_are_200_or_503_and_health_stays_up(server):
    answers, health = [], []

    def one():
        answers.append(client(server, READ).post("/v1/plan", json={**PLAN, "model": "corridor.json",
                                                                  "start": [0.8, 1.25], "goal": [8.75, 8.3]}))

    threads = [threading.Thread(target=one) for _ in range(8)]
    for t in threads:
        t.start()
    health.append(client(server, None).get("/v1/health").status_code)
    for t in threads:
        t.join()
    assert health == [200]
    codes = sorted(r.status_code for r in answers)
    assert set(codes) <= {200, 503} and 200 in codes
    for r in answers:
        if r.status_code == 503:
            assert "busy" in r.json()["error"]
    assert len({json.dumps(r.json()["path"]) for r in answers if r.status_code == 200}) == 1


def test_openapi_lists_every_endpoint(server):
    doc = client(server, None).get("/openapi.json").json()
    assert {"/v1/health", "/v1/models", "/v1/models/{name}/storeys", "/v1/plan", "/v1/models/{name}/changes",
            "/v1/models/{name}/map", "/v1/models/{name}/danger_mask"} <= set(doc["paths"])
    assert "PlanRequest" in doc["components"]["schemas"]


def _serve(*args, env=None):
    return subprocess.run([sys.executable, "-m", "bimnav.cli", "serve", *args], capture_output=True, text=True, check=False,
                          timeout=60, env={**os.environ, "PYTHONPATH": str(ROOT / "src"), **(env or {})})


@pytest.mark.slow
def test_the_server_refuses_to_start_without_tokens(models, tmp_path):
    env = {"BIMNAV_TOKEN": ""}
    r = _serve("--models-dir", str(models), env=env)
    assert r.returncode == 2 and "refuses to start without authentication" in r.stderr
    r = _serve("--models-dir", str(models), "--no-auth", "--host", "0.0.0.0", env=env)
    assert r.returncode == 2 and "only on a loopback address" in r.stderr
    bad = tmp_path / "tokens"
    bad.write_text("short write\n", encoding="utf-8")
    r = _serve("--models-dir", str(models), "--tokens", str(bad), env=env)
    assert r.returncode == 2 and "at least 16" in r.stderr and "Traceback" not in r.stderr
    bad.write_text(f"{WRITE} admin\n", encoding="utf-8")
    r = _serve("--models-dir", str(models), "--tokens", str(bad), env=env)
    assert r.returncode == 2 and "expected 'TOKEN read' or 'TOKEN write'" in r.stderr


def test_the_ros2_example_client_talks_to_the_service(server, monkeypatch):
    import importlib.util

    spec = importlib.util.spec_from_file_location("ros2_client", ROOT / "examples" / "ros2_client.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    with mod.client(server, WRITE) as http:
        msg, version = mod.plan_path(http, "corridor.json", (0.8, 1.25), (8.75, 8.3))
        assert msg["header"]["frame_id"] == "map" and len(msg["poses"]) > 10
        new = mod.report_change(http, "corridor.json", {"op": "danger", "family": "Grinder", "danger": 1.0})
        assert new == version + 1
        assert mod.plan_path(http, "corridor.json", (0.8, 1.25), (8.75, 8.3))[1] == new
        with pytest.raises(ValueError, match="400: start"):
            mod.plan_path(http, "corridor.json", (0.8, 5.0), (8.75, 8.3))


@pytest.mark.slow
def test_busy_model_is_503_and_health_answers_meanwhile(models):
    import time

    settings = ServiceSettings(models_dir=models, max_plans_per_model=1, request_timeout_s=30)
    fine = MissionConfig(floor={"resolution_m": 0.01}, outputs={"figures": False})  # 1200 x 600 cells: a slow first plan
    running = ServerThread(settings, fine, tokens=[Token(WRITE.encode(), "write")])
    with running as url:
        store = running.server.config.app.app.state.store  # the app inside its body-limit wrapper
        first: list = []
        t = threading.Thread(target=lambda: first.append(client(url).post("/v1/plan", json={**PLAN, "model": "rooms2.json"})))
        t.start()
        for _ in range(500):
            e = store._entries.get("rooms2.json")
            if e is not None and e.running == 1:
                break
            time.sleep(0.01)
        busy = client(url).post("/v1/plan", json={**PLAN, "model": "rooms2.json"})
        t0 = time.perf_counter()
        assert client(url, None).get("/v1/health").status_code == 200
        health_s = time.perf_counter() - t0
        t.join()
        assert "is busy: 1 plans running (the limit is 1)" in error_of(busy, 503)
        assert health_s < 2.0
        assert first[0].status_code == 200, first[0].text
