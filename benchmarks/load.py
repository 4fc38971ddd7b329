"""A bounded load test of ``bimnav serve`` on loopback: concurrent clients mixing plans and changes.

    python -m benchmarks.load                       # 32 clients, 2000 requests, corridor.json
    python -m benchmarks.load --clients 8 --requests 400

The server runs in its own process (``python -m bimnav.cli serve``, a write token in
``$BIMNAV_TOKEN``) on a free loopback port, serving the bundled ``corridor.json``. Each
client sends, at random, a plan (90 %: one of three missions, MHA* or cost-aware A*) or a
change (10 %: a crate put in one of two places in the corridor, as one remove + add batch). Reported: throughput,
p50/p95/p99 latency per kind, errors (any status but 200), inconsistent answers (two plans of
the same mission and scene version with different paths, or a path through the crate where
that version put it) and the server's resident memory after warm-up and at the end, and the latency of
``/v1/health`` polled during the run.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

from bimnav.examples import example_path

TOKEN = "load-test-token-" + "0123456789abcdef"
MISSIONS = [((0.8, 1.25), (8.75, 8.3)), ((0.6, 0.6), (9.5, 7.5)), ((2.5, 2.0), (8.0, 8.6))]
CRATE = [{"x": 5.0, "y": 0.7, "width": 0.8, "depth": 0.8}, {"x": 5.0, "y": 1.8, "width": 0.8, "depth": 0.8}]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _rss_mib(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return float("nan")


def _inside(path: list[list[float]], box: dict) -> bool:
    hx, hy = box["width"] / 2, box["depth"] / 2
    return any(abs(x - box["x"]) < hx and abs(y - box["y"]) < hy for x, y in path)


def _pct(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, round(q / 100 * (len(values) - 1)))]


async def _run(url: str, clients: int, requests: int, seed: int, pid: int, warmup: int) -> dict:
    rng = random.Random(seed)
    headers = {"Authorization": f"Bearer {TOKEN}"}
    latencies: dict[str, list[float]] = {"plan": [], "change": []}
    errors: list[str] = []
    seen: dict[tuple, str] = {}
    crate_at: dict[int, int] = {}  # scene version -> crate position index
    inconsistent = []
    counter = {"sent": 0, "done": 0}
    rss = {}
    async with httpx.AsyncClient(base_url=url, headers=headers, timeout=120,
                                 limits=httpx.Limits(max_connections=clients)) as client:
        r = await client.post("/v1/models/corridor.json/changes", json={"changes": [
            {"op": "add", "id": "crate", "family": "Crate", "danger": 0.6, "box": CRATE[0]}]})
        r.raise_for_status()
        crate_at[r.json()["scene_version"]] = 0
        health_during: list[float] = []
        running = [True]

        async def pinger() -> None:  # the event loop must answer while plans run in the threads
            async with httpx.AsyncClient(base_url=url, timeout=30) as own:
                while running[0]:
                    t = time.perf_counter()
                    (await own.get("/v1/health")).raise_for_status()
                    health_during.append(time.perf_counter() - t)
                    await asyncio.sleep(0.25)

        async def one() -> None:
            kind = "change" if rng.random() < 0.10 else "plan"
            t = time.perf_counter()
            if kind == "change":  # remove + add in one atomic batch: the answer's version says where the crate is
                where = rng.randrange(len(CRATE))
                r = await client.post("/v1/models/corridor.json/changes", json={"changes": [
                    {"op": "remove", "id": "crate"},
                    {"op": "add", "id": "crate", "family": "Crate", "danger": 0.6, "box": CRATE[where]}]})
                if r.status_code == 200:
                    crate_at[r.json()["scene_version"]] = where
            else:
                m = rng.randrange(len(MISSIONS))
                planner = rng.choice(["mha", "cost"])
                start, goal = MISSIONS[m]
                r = await client.post("/v1/plan", json={"model": "corridor.json", "start": start, "goal": goal,
                                                        "planner": planner, "baseline": False})
                if r.status_code == 200:
                    body = r.json()
                    key = (m, planner, body["scene_version"])
                    path = json.dumps(body["path"])
                    if seen.setdefault(key, path) != path:
                        inconsistent.append(f"{key}: two different paths")
                    v = body["scene_version"]
                    if v in crate_at and _inside(body["path"], CRATE[crate_at[v]]):
                        inconsistent.append(f"{key}: path through the crate")
            latencies[kind].append(time.perf_counter() - t)
            if r.status_code != 200:
                errors.append(f"{kind} {r.status_code} {r.text[:120]}")
            counter["done"] += 1
            if counter["done"] == warmup:
                rss["after_warmup_mib"] = _rss_mib(pid)
            if counter["done"] % max(1, requests // 4) == 0:
                rss.setdefault("rss_mib_by_request", {})[counter["done"]] = round(_rss_mib(pid), 1)

        async def worker() -> None:
            while counter["sent"] < requests:
                counter["sent"] += 1
                try:
                    await one()
                except httpx.TransportError as exc:  # counted, never hidden
                    errors.append(f"transport {type(exc).__name__}: {exc}")
                    counter["done"] += 1

        t0 = time.perf_counter()
        ping = asyncio.create_task(pinger())
        await asyncio.gather(*(worker() for _ in range(clients)))
        wall = time.perf_counter() - t0
        running[0] = False
        await ping
        rss["end_mib"] = _rss_mib(pid)
        health = []
        for _ in range(5):
            t = time.perf_counter()
            (await client.get("/v1/health")).raise_for_status()
            health.append(time.perf_counter() - t)
    total = sum(len(v) for v in latencies.values()) + sum(e.startswith("transport") for e in errors)
    out = {"clients": clients, "requests": total, "wall_s": round(wall, 2), "throughput_rps": round(total / wall, 1),
           "errors": len(errors), "error_samples": errors[:5], "inconsistent": len(inconsistent),
           "inconsistent_samples": inconsistent[:5], "scene_versions": max(crate_at), **rss}
    for kind, v in latencies.items():
        out[kind] = {"n": len(v), "p50_ms": round(1e3 * _pct(v, 50), 1), "p95_ms": round(1e3 * _pct(v, 95), 1),
                     "p99_ms": round(1e3 * _pct(v, 99), 1), "mean_ms": round(1e3 * statistics.fmean(v), 1) if v else None}
    out["health_after_ms"] = round(1e3 * statistics.median(health), 1)
    out["health_during"] = {"n": len(health_during), "p50_ms": round(1e3 * _pct(health_during, 50), 1),
                            "max_ms": round(1e3 * max(health_during), 1) if health_during else None}
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.load", description=__doc__.splitlines()[0])
    p.add_argument("--clients", type=int, default=32)
    p.add_argument("--requests", type=int, default=2000)
    p.add_argument("--warmup", type=int, default=200, help="requests before the first memory reading")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--plan-threads", type=int, default=2, help="the server's --plan-threads (default 2: this is a 2-core box)")
    args = p.parse_args(argv)
    folder = Path(tempfile.mkdtemp(prefix="bimnav-load-"))
    shutil.copy(example_path("corridor.json"), folder / "corridor.json")
    port = _free_port()
    env = {**os.environ, "BIMNAV_TOKEN": TOKEN}
    src = Path(__file__).resolve().parents[1] / "src"
    env["PYTHONPATH"] = f"{src}{os.pathsep}{env.get('PYTHONPATH', '')}"
    cmd = [sys.executable, "-m", "bimnav.cli", "serve", "--models-dir", str(folder), "--port", str(port),
           "--log-level", "warning", "--plan-threads", str(args.plan_threads),
           "--max-plans-per-model", str(max(args.clients, 4))]
    log = open(folder / "server.log", "w+")
    server = subprocess.Popen(cmd, env=env, stderr=log, stdout=log, text=True)
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(300):
            try:
                if httpx.get(url + "/v1/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.1)
        else:
            raise SystemExit("the server did not start")
        result = asyncio.run(_run(url, args.clients, args.requests, args.seed, server.pid, args.warmup))
    except BaseException:
        log.seek(0)
        print("server log (tail):\n" + log.read()[-3000:], file=sys.stderr)
        raise
    finally:
        server.terminate()
        server.wait(timeout=10)
        log.seek(0)
        lines = log.read().splitlines()
        log.close()
        if lines:
            print(f"server log: {len(lines)} lines, last: {lines[-1][:200]}", file=sys.stderr)
        shutil.rmtree(folder, ignore_errors=True)
    print(json.dumps(result, indent=2))
    return 0 if result["errors"] == 0 and result["inconsistent"] == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
