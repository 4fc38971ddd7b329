"""Helpers shared by the danger-assessment tests."""

from __future__ import annotations

import os

import pytest

from bimnav.scene import Family


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def unavailable(reason: str) -> None:
    """Skip outside CI, fail in CI: the LLM tests must never pass by being skipped there."""
    if in_ci():
        pytest.fail(f"CI=true but {reason}")
    pytest.skip(reason)


def fam(key: str, ifc_class: str | None = None, count: int = 1, names=(), descriptions=(),
        properties=None, given_danger: float | None = None) -> Family:
    """A Family built directly (what Scene.families() would give)."""
    return Family(key=key, ifc_class=ifc_class, count=count, names=list(names), descriptions=list(descriptions),
                  properties=dict(properties or {}), storeys=[], object_ids=list(range(count)),
                  given_danger=given_danger)


class ScriptedEndpoint:
    """A real HTTP server on 127.0.0.1 speaking the OpenAI chat API with scripted answers.

    ``script`` items are answer texts (HTTP 200) or ``(status, message)`` errors, served in order
    (the last repeats). ``requests`` keeps every chat request body, for assertions.
    """

    def __init__(self, script, model="scripted-model"):
        import json
        import threading
        from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

        self.script = list(script)
        self.requests: list[dict] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args):  # quiet
                pass

            def _send(self, status, payload):
                body = json.dumps(payload).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def do_GET(self):
                self._send(200, {"object": "list", "data": [{"id": model, "object": "model"}]})

            def do_POST(self):
                n = int(self.headers.get("Content-Length", 0))
                outer.requests.append(json.loads(self.rfile.read(n)))
                item = outer.script.pop(0) if len(outer.script) > 1 else outer.script[0]
                if isinstance(item, tuple):
                    self._send(item[0], {"error": {"message": item[1], "type": "server_error"}})
                    return
                self._send(200, {"id": "x", "object": "chat.completion", "created": 0, "model": model,
                                 "choices": [{"index": 0, "finish_reason": "stop",
                                              "message": {"role": "assistant", "content": item}}],
                                 "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}})

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.base_url = f"http://127.0.0.1:{self.server.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.server.shutdown()
        self.server.server_close()


def closed_port_url() -> str:
    """A loopback URL nothing listens on (connection refused at once)."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"http://127.0.0.1:{port}/v1"


class RawEndpoint:
    """A real loopback HTTP server whose every answer is written by ``respond(handler, method, path, body)``.

    For servers that misbehave below the API: trickling bytes, bodies that are not JSON, wrong
    shapes. ``calls`` keeps ``(method, path)`` of every request; ``stop`` is set on exit so a
    handler that trickles forever can end.
    """

    def __init__(self, respond):
        import threading
        from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

        self.calls: list[tuple[str, str]] = []
        self.stop = threading.Event()
        outer = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args):
                pass

            def _handle(self, method):
                n = int(self.headers.get("Content-Length", 0) or 0)
                body = self.rfile.read(n) if n else b""
                outer.calls.append((method, self.path))
                try:
                    respond(self, method, self.path, body)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def do_GET(self):
                self._handle("GET")

            def do_POST(self):
                self._handle("POST")

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        self.base_url = f"http://127.0.0.1:{self.server.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def posts(self) -> int:
        return sum(1 for m, _ in self.calls if m == "POST")

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.server.shutdown()
        self.server.server_close()


def send_json(handler, status, payload, raw: bytes | None = None) -> None:
    """Answer ``payload`` as JSON (or ``raw`` bytes as they are) with a Content-Length."""
    import json

    body = raw if raw is not None else json.dumps(payload).encode()
    handler.send_response(status)
    handler.send_header("Content-Type", "application/json")
    handler.send_header("Content-Length", str(len(body)))
    handler.end_headers()
    handler.wfile.write(body)


def completion(content) -> dict:
    """A chat completion body whose answer text is ``content``."""
    return {"id": "x", "object": "chat.completion", "created": 0, "model": "m",
            "choices": [{"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": content}}]}
