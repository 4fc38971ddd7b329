"""The HTTP API: ``create_app(settings, config, tokens)`` gives the ASGI app (FastAPI).

Endpoints (all JSON unless a file is asked for; see docs/service.md and /openapi.json):

``GET /v1/health`` (no auth) · ``GET /v1/models`` · ``GET /v1/models/{name}/storeys`` ·
``POST /v1/plan`` (``?format=nav2`` for a nav_msgs/Path) · ``GET /v1/models/{name}/map`` and
``/danger_mask`` (``?format=yaml|pgm|png``) · ``POST /v1/models/{name}/changes`` (write scope).
"""

from __future__ import annotations

import io
import json
import logging
import math
from collections.abc import Callable, Sequence
from typing import Any, Literal

import anyio
import numpy as np
from fastapi import Depends, FastAPI, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.security import HTTPBearer
from starlette.exceptions import HTTPException as StarletteHTTPException

from .._version import __version__
from ..errors import (
    AssessorError,
    BimnavError,
    BusyError,
    ConflictError,
    InputError,
    NoPathError,
    NotFoundError,
    OutputError,
    ResourceLimitError,
    StoreyError,
)
from ..export import nav2
from ..mission import MissionConfig, planner_spec
from ..mission.config import OutputConfig
from ..report.explain import explain
from . import schemas
from .auth import AuthError, check
from .settings import ServiceSettings, Token
from .state import ModelStore, valid_name

log = logging.getLogger("bimnav.service")

STATUS: Sequence[tuple[type[BaseException], int]] = (
    (NotFoundError, 404), (StoreyError, 404), (ConflictError, 409), (ResourceLimitError, 413),
    (NoPathError, 422), (BusyError, 503), (AssessorError, 503), (OutputError, 500), (InputError, 400),
    (BimnavError, 400))
"""Library error -> HTTP status, first match wins."""

SAFETY_SETTINGS = ("keep_out", "max_detour")  # request fields that are SafetyConfig fields of the same name


def status_of(exc: BaseException) -> int:
    """The HTTP status of a library error.

    >>> status_of(NotFoundError("x")), status_of(ConflictError("x")), status_of(BusyError("x"))
    (404, 409, 503)
    """
    return next(code for cls, code in STATUS if isinstance(exc, cls))


def error_response(status: int, message: str, kind: str, headers: dict[str, str] | None = None) -> JSONResponse:
    return JSONResponse({"error": message, "type": kind, "status": status}, status_code=status, headers=headers)


class BodyLimit:
    """ASGI middleware: a 413 for bodies above ``limit`` bytes, declared or streamed."""

    def __init__(self, app: Any, limit: int) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: Any, receive: Callable, send: Callable) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = dict(scope.get("headers") or []).get(b"content-length")
        too_large = error_response(413, f"request body larger than {self.limit} bytes (the server's --max-body-bytes)",
                                   "ResourceLimitError")
        if declared is not None:
            try:
                size = int(declared)
            except ValueError:
                await error_response(400, "invalid Content-Length header", "InputError")(scope, receive, send)
                return
            if size > self.limit:
                await too_large(scope, receive, send)
                return
        # read the body here (at most limit + 1 chunk) and hand it on: the app never sees more
        body, more = bytearray(), True
        while more:
            message = await receive()
            if message["type"] != "http.request":
                break
            body += message.get("body", b"")
            more = message.get("more_body", False)
            if len(body) > self.limit:
                await too_large(scope, receive, send)
                return
        sent = False

        async def replay() -> Any:
            nonlocal sent
            if not sent:
                sent = True
                return {"type": "http.request", "body": bytes(body), "more_body": False}
            return await receive()

        await self.app(scope, replay, send)


def _one_line(exc: RequestValidationError) -> str:
    err = exc.errors()[0] if exc.errors() else {}
    if err.get("type") == "json_invalid":
        ctx = err.get("ctx") or {}
        return f"the request body is not valid JSON ({ctx.get('error', 'decode error')})"
    loc = ".".join(str(p) for p in err.get("loc", ()) if p != "body") or "body"
    msg = str(err.get("msg", "invalid value")).removeprefix("Value error, ")
    return f"invalid request: {loc}: {msg}"


def _request_sections(req: schemas.PlanRequest, settings: ServiceSettings, base: MissionConfig) -> dict[str, Any]:
    sections: dict[str, Any] = {}
    if req.robot_radius is not None:
        sections["robot"] = {"radius_m": req.robot_radius}
    if req.fields:
        sections["fields"] = dict(req.fields)
    search = dict(req.search or {})
    budget = search.get("time_budget_s")
    try:
        budget = settings.plan_time_budget_s if budget is None else min(float(budget), settings.plan_time_budget_s)
    except (TypeError, ValueError):
        raise InputError(f"invalid search setting 'time_budget_s': {budget!r} is not a number") from None
    search["time_budget_s"] = budget
    sections["search"] = search
    safety = {k: getattr(req, k) for k in SAFETY_SETTINGS if getattr(req, k) is not None}
    if safety:
        sections["safety"] = safety
    return sections


def create_app(settings: ServiceSettings, config: MissionConfig | None = None,
               tokens: Sequence[Token] | None = None) -> FastAPI:
    """The service as an ASGI app.

    Parameters
    ----------
    settings
        Models folder and limits.
    config
        The mission settings every request starts from (``--config``).
    tokens
        Bearer tokens; ``None`` turns authentication off (the CLI allows it only on loopback).
    """
    config = config or MissionConfig(outputs=OutputConfig(figures=False))
    store = ModelStore(settings, config)
    limiter = anyio.CapacityLimiter(settings.plan_threads)
    change_limiter = anyio.CapacityLimiter(2)  # changes are short: never queued behind the plans
    app = FastAPI(title="bimnav", version=__version__,
                  description="Safe robot paths on building models, with live scene changes. "
                              "Send 'Authorization: Bearer TOKEN'; changes need a write token.")
    app.state.store = store
    bearer = HTTPBearer(auto_error=False, description="a token from --tokens FILE or $BIMNAV_TOKEN")

    def scope(kind: str) -> Callable:
        def dependency(request: Request, _: Any = Depends(bearer)) -> None:
            check(request.headers.get("authorization"), tokens, kind)
        return dependency

    reader, writer = Depends(scope("read")), Depends(scope("write"))

    async def in_thread(fn: Callable[[], Any], timeout: float | None = None,
                        threads: anyio.CapacityLimiter | None = None) -> Any:
        try:
            with anyio.fail_after(timeout if timeout is not None else math.inf):
                return await anyio.to_thread.run_sync(fn, limiter=threads or limiter, abandon_on_cancel=True)
        except TimeoutError:
            raise BusyError(f"the request took longer than {settings.request_timeout_s:g} s",
                            "lower the planner's time budget or try again later") from None

    @app.exception_handler(BimnavError)
    async def _library(_: Request, exc: BimnavError) -> JSONResponse:
        return error_response(status_of(exc), str(exc), type(exc).__name__)

    @app.exception_handler(AuthError)
    async def _auth(_: Request, exc: AuthError) -> JSONResponse:
        headers = {"WWW-Authenticate": "Bearer"} if exc.status == 401 else None
        return error_response(exc.status, exc.message, "AuthError", headers)

    @app.exception_handler(RequestValidationError)
    async def _invalid(_: Request, exc: RequestValidationError) -> JSONResponse:
        return error_response(422, _one_line(exc), "ValidationError")

    @app.exception_handler(StarletteHTTPException)
    async def _http(_: Request, exc: StarletteHTTPException) -> JSONResponse:
        return error_response(exc.status_code, str(exc.detail), "HTTPError")

    @app.exception_handler(Exception)
    async def _bug(_: Request, exc: Exception) -> JSONResponse:
        log.exception("internal error", exc_info=exc)
        return error_response(500, "internal error (see the server log)", type(exc).__name__)

    errors: dict[int | str, dict[str, Any]] = {c: {"model": schemas.ErrorBody}
                                               for c in (400, 401, 403, 404, 409, 413, 422, 503)}

    @app.get("/v1/health", response_model=schemas.Health, tags=["service"])
    async def health() -> schemas.Health:
        return schemas.Health(status="ok", version=__version__, models_loaded=store.loaded())

    @app.get("/v1/models", response_model=schemas.ModelList, dependencies=[reader], responses=errors, tags=["models"])
    async def models() -> schemas.ModelList:
        return schemas.ModelList(models=[schemas.ModelInfo(name=p.name, format=p.suffix.lstrip(".").lower(),
                                                           size_bytes=p.stat().st_size,
                                                           loaded=store._entries.get(p.name) is not None
                                                           and store._entries[p.name].scene is not None)
                                         for p in store.names()])

    @app.get("/v1/models/{name}/storeys", response_model=schemas.StoreyList, dependencies=[reader],
             responses=errors, tags=["models"])
    async def storeys(name: str) -> schemas.StoreyList:
        def run() -> schemas.StoreyList:
            e = store.entry(name)
            scene = store.scene(e)
            from ..floorplan.storey import select_storey

            default = select_storey(scene, None)
            rows = []
            for s in scene.storeys:
                on = scene.on_storey(s.name)
                log_ = e.logs.get(s.name)
                rows.append(schemas.StoreyInfo(
                    name=s.name, elevation_m=s.elevation_m, default=default is not None and s.name == default.name,
                    spaces=sum(o.role == "space" for o in on), doors=sum(o.role == "door" for o in on),
                    elements=sum(o.role != "space" for o in on),
                    scene_version=len(log_) if log_ is not None else None))
            return schemas.StoreyList(model=name, storeys=rows)

        return await in_thread(run, settings.request_timeout_s)

    @app.post("/v1/plan", response_model=schemas.PlanResponse, dependencies=[reader], responses=errors,
              tags=["planning"])
    async def plan(req: schemas.PlanRequest, format: Literal["json", "nav2"] = "json") -> Any:
        if not valid_name(req.model):
            raise NotFoundError(f"no model {req.model!r}", "GET /v1/models lists the names (file names, no folders)")
        e = store.entry(req.model)
        sections = _request_sections(req, settings, config)
        planner = req.planner or config.planners[-1]
        planner_spec(planner)
        store.begin_plan(e)

        def run() -> dict[str, Any]:
            try:
                cfg = store.mission_config(e, req.storey, **sections)
                live = store.live(e, cfg)
                keys = [config.baseline] if req.baseline and config.baseline and config.baseline != planner else []
                plans = live.plan_all(req.start, req.goal, [*keys, planner], cfg)
                return _plan_answer(req, cfg, live, plans, planner)
            finally:
                store.end_plan(e)

        answer = await in_thread(run, settings.request_timeout_s)
        headers = {"X-Bimnav-Scene-Version": str(answer["scene_version"])}
        if format == "nav2":
            msg = nav2.path_message(np.asarray(answer["path"], dtype=np.float64))
            return JSONResponse(msg, headers=headers)
        return JSONResponse(answer, headers=headers)

    @app.post("/v1/models/{name}/changes", response_model=schemas.ChangeResponse, dependencies=[writer],
              responses=errors, tags=["changes"])
    async def changes(name: str, req: schemas.ChangeRequest) -> schemas.ChangeResponse:
        if len(req.changes) > settings.max_changes:
            raise ResourceLimitError(f"{len(req.changes)} changes in one request (the limit is {settings.max_changes})")
        e = store.entry(name)
        batch = [c.model_dump() for c in req.changes]

        def run() -> schemas.ChangeResponse:
            storey, version = store.apply(e, req.storey, batch, req.base_version)
            return schemas.ChangeResponse(model=name, storey=storey, scene_version=version)

        return await in_thread(run, settings.request_timeout_s, change_limiter)

    def floor_file(kind: Literal["map", "danger_mask"]) -> Callable:
        async def endpoint(name: str, storey: str | None = None,
                           format: Literal["yaml", "pgm", "png"] = Query("yaml")) -> Response:
            e = store.entry(name)

            def run() -> tuple[bytes | str, int]:
                live = store.live(e, store.mission_config(e, storey))
                state_version = live.version
                grid = live.grid
                if format == "yaml":
                    text = (nav2.map_yaml_text(f"{kind}.pgm", grid) if kind == "map"
                            else nav2.mask_yaml_text(f"{kind}.pgm", grid))
                    return text, state_version
                if kind == "map":
                    pixels = nav2.map_pixels(grid)
                else:
                    potential = live.repulsive("mha")[1]
                    pixels = nav2.scale_pixels(nav2.mask_values(potential, grid.walkable, live.config.fields.k_rep))
                if format == "pgm":
                    return nav2.pgm_bytes(pixels), state_version
                from PIL import Image

                buf = io.BytesIO()
                Image.fromarray(pixels).save(buf, format="PNG")
                return buf.getvalue(), state_version

            body, version = await in_thread(run, settings.request_timeout_s)
            media = {"yaml": "application/yaml", "pgm": "image/x-portable-graymap", "png": "image/png"}[format]
            return Response(body, media_type=media, headers={
                "X-Bimnav-Scene-Version": str(version),
                "Content-Disposition": f'inline; filename="{kind}.{format}"'})

        endpoint.__name__ = kind
        return endpoint

    for kind in ("map", "danger_mask"):
        app.get(f"/v1/models/{{name}}/{kind}", dependencies=[reader], responses=errors, tags=["models"],
                response_class=Response,
                summary=f"the storey's {'map' if kind == 'map' else 'danger mask'} for Nav2 (YAML, PGM or PNG)")(
            floor_file(kind))

    return BodyLimit(app, settings.max_body_bytes)  # type: ignore[return-value]


def _plan_answer(req: schemas.PlanRequest, cfg: MissionConfig, live: Any, plans: list, planner: str) -> dict[str, Any]:
    chosen = plans[-1]
    base = plans[0] if len(plans) > 1 else None

    def numbers(p: Any) -> dict[str, Any]:
        s = p.summary()
        return {k: v for k, v in s.items() if k not in ("closest_approach", "params")}

    chosen_s, base_s = chosen.summary(), base.summary() if base is not None else None
    mission = {"start": list(req.start), "goal": list(req.goal), "robot_radius_m": cfg.robot.radius_m,
               "storey": live.grid.storey, "model": req.model}
    return {
        "model": req.model, "storey": live.grid.storey, "planner": chosen.planner, "label": chosen.label,
        "frame_id": "map", "path": np.round(chosen.waypoints, 4).tolist(),
        "metrics": numbers(chosen), "baseline": numbers(base) if base is not None else None,
        "closest_approach": chosen.closest,
        "explanation": explain(chosen_s, base_s, live.danger_rows, mission),
        "scene_version": int(chosen.metrics["scene_version"]),
    }


def openapi_document(app: Any) -> dict[str, Any]:
    """The OpenAPI document of an app from :func:`create_app` (through its body-limit wrapper)."""
    inner = app.app if isinstance(app, BodyLimit) else app
    return json.loads(json.dumps(inner.openapi()))
