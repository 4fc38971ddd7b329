"""bimnav as a planning service: an HTTP API (FastAPI + uvicorn) over live floors (:class:`bimnav.LiveMap`).

``bimnav serve --models-dir DIR --tokens FILE`` runs it; :func:`create_app` gives the ASGI app;
see docs/service.md.
"""

from .app import create_app, openapi_document, status_of
from .run import ServerThread, check_startup, serve
from .settings import ServiceSettings, Token, is_loopback, read_tokens

__all__ = ["ServerThread", "ServiceSettings", "Token", "check_startup", "create_app", "is_loopback",
           "openapi_document", "read_tokens", "serve", "status_of"]
