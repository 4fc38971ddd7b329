"""Run the service with uvicorn: on a host and port, or on a socket already bound (tests, port 0)."""

from __future__ import annotations

import socket
import threading
from collections.abc import Sequence

from ..errors import InputError
from ..mission import MissionConfig
from .app import create_app
from .settings import ServiceSettings, Token, is_loopback


def check_startup(host: str, tokens: Sequence[Token], no_auth: bool) -> Sequence[Token] | None:
    """The tokens to enforce, or None for ``--no-auth``; refuses an open server off loopback.

    >>> check_startup("127.0.0.1", [], True) is None
    True
    >>> check_startup("0.0.0.0", [], True)
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: --no-auth is allowed only on a loopback address, not 0.0.0.0 (give tokens with --tokens FILE or $BIMNAV_TOKEN)
    """
    if no_auth:
        if not is_loopback(host):
            raise InputError(f"--no-auth is allowed only on a loopback address, not {host}",
                             "give tokens with --tokens FILE or $BIMNAV_TOKEN")
        return None
    if not tokens:
        raise InputError("no token configured: the service refuses to start without authentication",
                         "give --tokens FILE (lines 'TOKEN read|write') or $BIMNAV_TOKEN, or --no-auth on loopback")
    return list(tokens)


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket (``port`` 0: a free port; read it from ``getsockname()``)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise InputError(f"cannot listen on {host}:{port}: {exc.strerror or exc}", "choose another --port or --host") from None
    sock.listen(256)
    sock.set_inheritable(True)
    return sock


def make_server(settings: ServiceSettings, config: MissionConfig | None, tokens: Sequence[Token] | None,
                log_level: str = "warning"):
    """A ``uvicorn.Server`` for the app (not started)."""
    import uvicorn

    app = create_app(settings, config, tokens)
    cfg = uvicorn.Config(app, log_level=log_level, access_log=False, timeout_keep_alive=30,
                         limit_concurrency=1000, lifespan="off")
    return uvicorn.Server(cfg)


def serve(settings: ServiceSettings, config: MissionConfig | None, tokens: Sequence[Token] | None, *,
          host: str = "127.0.0.1", port: int = 8080, log_level: str = "info",
          ready: threading.Event | None = None) -> None:
    """Serve until interrupted (blocking)."""
    sock = bind(host, port)
    server = make_server(settings, config, tokens, log_level)
    if ready is not None:
        ready.set()
    server.run(sockets=[sock])


class ServerThread:
    """The service on a free loopback port in a background thread (tests, benchmarks, notebooks).

    ``with ServerThread(ServiceSettings(models_dir=folder)) as url:`` gives the base URL,
    e.g. ``http://127.0.0.1:41234``; leaving the block stops the server.
    """

    def __init__(self, settings: ServiceSettings, config: MissionConfig | None = None,
                 tokens: Sequence[Token] | None = None, host: str = "127.0.0.1") -> None:
        self.sock = bind(host, 0)
        self.server = make_server(settings, config, tokens)
        self.server.config.install_signal_handlers = False  # uvicorn < 0.29
        self.url = f"http://{host}:{self.sock.getsockname()[1]}"
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        import asyncio

        asyncio.run(self.server.serve(sockets=[self.sock]))

    def __enter__(self) -> str:
        import time

        self.thread.start()
        for _ in range(500):
            if self.server.started:
                return self.url
            time.sleep(0.01)
        raise RuntimeError("the service did not start")

    def __exit__(self, *exc: object) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)
        self.sock.close()
