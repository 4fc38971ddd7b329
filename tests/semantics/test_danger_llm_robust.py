"""The openai backend against real loopback servers that misbehave (issues 12 and 15): trickling
bytes, bodies that are not JSON, wrong shapes, garbage model lists, short contexts, context
errors, server error text, malformed URLs. Every case ends in the rules with one warning, or in
one clear AssessorError — never a traceback, never a request sent twice while the server works."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import warnings

import pytest
from danger_helpers import RawEndpoint, ScriptedEndpoint, completion, fam, send_json

from bimnav.errors import AssessorError
from bimnav.semantics import AssessorWarning, assess
from bimnav.semantics.openai_backend import DEFAULT_CONTEXT, OpenAIAssessor

FAMS = [fam("Chair", "IfcFurniture"), fam("Grinder"), fam("Basic Wall", "IfcWall")]


def run(url, families=FAMS, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = assess(families, "openai", base_url=url, **{"model": "m", "retries": 0, **kw})
    return {d.family: d for d in out}, [str(w.message) for w in caught if issubclass(w.category, AssessorWarning)]


def good_answer(n, danger=0.6):
    return json.dumps({str(i + 1): {"danger": danger, "reason": "It can move and block the way."} for i in range(n)})


def n_asked(body: bytes) -> int:
    req = json.loads(body)
    rf = req.get("response_format") or {}
    schema = rf.get("json_schema", {}).get("schema") or rf.get("schema")
    return len(schema["required"])


# ------------------------------------------------------------------ one deadline per request
@pytest.mark.parametrize("where", ["body", "headers", "everything"])
def test_trickling_server_cannot_hold_the_deadline_and_is_not_asked_twice(where):
    def trickle(h, method, path, body):
        if method == "GET" and where != "everything":
            send_json(h, 200, {"data": [{"id": "m"}]})
            return
        if where in ("body", "everything"):
            h.send_response(200)
            h.send_header("Content-Type", "application/json")
            h.send_header("Content-Length", "100000")
            h.end_headers()
            h.wfile.flush()
            text = b"x"
        else:
            text = b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\n"
        for i in range(120):  # one byte a second, for two minutes
            if h.server_stop.is_set():
                return
            h.wfile.write(text[i % len(text):i % len(text) + 1])
            h.wfile.flush()
            time.sleep(1.0)

    with RawEndpoint(trickle) as ep:
        ep.server.RequestHandlerClass.server_stop = ep.stop
        t0 = time.monotonic()
        d, warns = run(ep.base_url, timeout_s=3, retries=2, backoff_s=0.01)
        elapsed = time.monotonic() - t0
    assert elapsed < 6.0, elapsed  # 3 s deadline (+ the /props probe's own short deadline, refused here)
    # a timed-out request is never sent again, nor are other chunks (nor any, when /props trickled)
    assert ep.posts() == (0 if where == "everything" else 1)
    assert all(x.source.startswith("rules (fallback: The LLM endpoint") and "timed out (3 s" in x.source
               for x in d.values())
    assert len([w for w in warns if "timed out" in w]) == 1


def test_timeout_must_be_a_finite_positive_number():
    for bad in (float("nan"), float("inf"), 0, -1):
        with pytest.raises(AssessorError, match="timeout_s must be a finite number"):
            OpenAIAssessor(base_url="http://127.0.0.1:9/v1", model="m", timeout_s=bad)


# ------------------------------------------------------------------ malformed responses
@pytest.mark.parametrize("case, message", [
    ("not-json", "sent a body that is not JSON"),
    ("choices-string", "malformed chat completion ('choices' is str"),
    ("choices-empty", "malformed chat completion ('choices' is list"),
    ("content-number", "malformed chat completion (content is int"),
    ("html", "sent a body that is not JSON"),
])
def test_malformed_chat_completions_fall_back_with_one_warning(case, message):
    def respond(h, method, path, body):
        if case == "not-json":
            send_json(h, 200, None, raw=b'{"choices": [{"message": ')
        elif case == "choices-string":
            send_json(h, 200, {"choices": "the answer is 0.5"})
        elif case == "choices-empty":
            send_json(h, 200, {"choices": []})
        elif case == "content-number":
            send_json(h, 200, {"choices": [{"message": {"content": 7}}]})
        else:
            send_json(h, 200, None, raw=b"<html><body>Welcome to nginx</body></html>")

    with RawEndpoint(respond) as ep:
        d, warns = run(ep.base_url)
    assert [x.danger for x in d.values()] == [0.5, 0.9, 0.2]
    assert all(message in x.source or message[:30] in x.source for x in d.values()), d["Chair"].source
    assert len(warns) == 1 and message in warns[0]


@pytest.mark.parametrize("models", [{"data": "garbage"}, {"data": [{"id": 5}, "x"]}, [1, 2], {"object": "list"}])
def test_garbage_model_list_falls_back(models):
    with RawEndpoint(lambda h, m, p, b: send_json(h, 200, models)) as ep:
        d, warns = run(ep.base_url, model=None)
    assert all("lists no models" in x.source for x in d.values())
    assert len(warns) == 1


@pytest.mark.parametrize("url", ["http://[::1", "http://", "ftp://127.0.0.1/v1", "127.0.0.1:8080"])
def test_malformed_base_url_falls_back_with_one_warning(url):
    d, warns = run(url)
    assert [x.danger for x in d.values()] == [0.5, 0.9, 0.2]
    assert len(warns) == 1 and "is malformed" in warns[0]
    assert all("is malformed" in x.source for x in d.values())


def test_cli_malformed_url_and_nan_timeout_give_one_line(tmp_path):
    from bimnav.examples import example_path

    model = str(example_path("corridor.json"))
    env_run = [sys.executable, "-m", "bimnav.cli", "assess", model, "--assessor", "openai"]
    r = subprocess.run(env_run + ["--base-url", "http://[::1", "--model", "m"], capture_output=True, text=True, check=False,
                       timeout=120)
    assert r.returncode == 0 and "Traceback" not in r.stderr
    assert next(ln for ln in r.stderr.splitlines() if ln.startswith("bimnav: warning:")).count("malformed") == 1
    r = subprocess.run(env_run + ["--base-url", "http://127.0.0.1:9/v1", "--llm-timeout", "nan"],
                       capture_output=True, text=True, check=False, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "timeout" in r.stderr.lower()


# ------------------------------------------------------------------ server error text
def test_server_error_text_is_quoted_in_one_line():
    msg = "llama_decode failed:\nKV cache is full\n(slot 0)"
    with ScriptedEndpoint([(500, msg)]) as ep, pytest.raises(AssessorError) as info:
        assess(FAMS, "openai", base_url=ep.base_url, model="m", retries=0, fallback=False)
    text = info.value.message
    assert "HTTP 500: llama_decode failed: KV cache is full (slot 0)" in text and "\n" not in text
    assert "see the server log" not in str(info.value)


# ------------------------------------------------------------------ context sizing
def test_context_from_props_sizes_the_chunks():
    fams = [fam(f"Office chair model {i}", "IfcFurniture", names=[f"Chair {i}"]) for i in range(20)]
    asked = []

    def respond(h, method, path, body):
        if path == "/props":
            send_json(h, 200, {"default_generation_settings": {"n_ctx": 1024}, "total_slots": 1})
        elif path.endswith("/models"):
            send_json(h, 200, {"data": [{"id": "m"}]})
        else:
            n = n_asked(body)
            asked.append(n)
            send_json(h, 200, completion(good_answer(n)))

    with RawEndpoint(respond) as ep:
        a = OpenAIAssessor(base_url=ep.base_url, model="m", retries=0)
        assert a.context_length == 1024
        d, warns = run(ep.base_url, fams)
    assert sum(asked) == 20 and max(asked) <= 4 and len(asked) >= 5, asked
    assert all(x.source == "openai:m" for x in d.values()) and not warns


def test_context_from_models_metadata_and_option_and_default():
    def respond(h, method, path, body):
        if path.endswith("/models"):
            send_json(h, 200, {"data": [{"id": "m", "max_model_len": 32768}]})
        else:
            send_json(h, 404, {"detail": "Not Found"})

    with RawEndpoint(respond) as ep:
        assert OpenAIAssessor(base_url=ep.base_url, model="m").context_length == 32768
        assert OpenAIAssessor(base_url=ep.base_url, model="m", context_length=900).context_length == 900
    with RawEndpoint(lambda h, m, p, b: send_json(h, 404, {"detail": "Not Found"})) as ep:
        # llama-cpp-python's server tells neither: its default context is assumed
        assert OpenAIAssessor(base_url=ep.base_url, model="m").context_length == DEFAULT_CONTEXT == 2048


def test_context_exceeded_splits_the_chunk_and_says_why_for_one_that_never_fits():
    fams = [fam(f"Sofa {i}") for i in range(6)] + [fam("Huge", descriptions=["d" * 150] * 5)]
    asked = []

    def respond(h, method, path, body):
        if method == "GET":
            send_json(h, 200, {"data": [{"id": "m"}]})
            return
        n = n_asked(body)
        asked.append(n)
        if n > 2 or b"ddddd" in body:
            send_json(h, 400, {"error": {"message": f"Requested tokens ({900 * n}) exceed context window of 2048",
                                         "type": "invalid_request_error"}})
        else:
            send_json(h, 200, completion(good_answer(n)))

    with RawEndpoint(respond) as ep:
        d, warns = run(ep.base_url, fams, chunk_size=7, context_length=100_000)
    assert asked[0] == 7 and len(asked) > 3  # split in halves until the chunks fit
    assert all(d[f"Sofa {i}"].source == "openai:m" for i in range(6))
    assert d["Huge"].source.startswith("rules (fallback")
    (w,) = warns
    assert "too long for the server's context (Requested tokens" in w


def test_chunk_size_option_and_mission_config_pass_through():
    from bimnav.mission import MissionConfig, assess_families

    asked = []

    def respond(h, method, path, body):
        if method == "GET":
            send_json(h, 404, {"detail": "Not Found"})
            return
        n = n_asked(body)
        asked.append(n)
        send_json(h, 200, completion(good_answer(n)))

    fams = [fam(f"Sofa {i}") for i in range(5)]
    with RawEndpoint(respond) as ep:
        cfg = MissionConfig(danger={"assessor": "openai", "base_url": ep.base_url, "llm_model": "m",
                                    "llm_chunk_size": 2, "llm_context": 50_000, "llm_timeout_s": 10})
        dangers, warned = assess_families(fams, cfg)
    assert asked == [2, 2, 1] and not warned and all(d.source == "openai:m" for d in dangers)
