"""``bimnav serve``: the planning service (HTTP API) over the models of one folder. See docs/service.md."""

from __future__ import annotations

import argparse
import sys

from .common import add_config_option


def register(sub: argparse._SubParsersAction) -> None:
    from ..service.settings import ServiceSettings

    d = ServiceSettings.model_fields
    p = sub.add_parser("serve", help="run the planning service (HTTP API with tokens and live scene changes)",
                       description="Serve the models in --models-dir over HTTP: GET /v1/health, /v1/models, "
                                   "POST /v1/plan, POST /v1/models/NAME/changes, ... (see /openapi.json and "
                                   "docs/service.md). Tokens come from --tokens FILE ('TOKEN read|write' per line) "
                                   "or $BIMNAV_TOKEN (one write token), never from the command line. Put TLS in a "
                                   "reverse proxy in front of it.")
    add_config_option(p)
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8080, help="TCP port (default 8080; 0 picks a free one)")
    p.add_argument("--models-dir", default=".", help="folder of model files served by name (default: here)")
    p.add_argument("--tokens", metavar="FILE", help="bearer tokens, one 'TOKEN read' or 'TOKEN write' per line")
    p.add_argument("--no-auth", action="store_true", help="serve without tokens (loopback addresses only)")
    g = p.add_argument_group("limits")
    for name in ("max_body_bytes", "max_cells", "plan_time_budget_s", "request_timeout_s", "max_plans_per_model",
                 "plan_threads", "max_changes", "max_live_maps"):
        info = d[name]
        g.add_argument("--" + name.replace("_", "-"), dest=name, type=type(info.default), default=info.default,
                       help=f"{info.description} (default {info.default})")
    p.add_argument("--log-level", default="info", choices=["critical", "error", "warning", "info", "debug"])
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..mission import MissionConfig
    from ..service import ServiceSettings, check_startup, read_tokens, serve

    config = MissionConfig.from_file(args.config) if args.config else MissionConfig()
    config = config.with_(outputs={"figures": False})
    limits = {k: getattr(args, k) for k in ("max_body_bytes", "max_cells", "plan_time_budget_s", "request_timeout_s",
                                            "max_plans_per_model", "plan_threads", "max_changes", "max_live_maps")}
    settings = ServiceSettings(models_dir=args.models_dir, **limits)
    tokens = check_startup(args.host, read_tokens(args.tokens), args.no_auth)
    from ..service.state import ModelStore

    names = [p.name for p in ModelStore(settings, config).names()]
    print(f"bimnav serve: {len(names)} models in {settings.models_dir} on http://{args.host}:{args.port} "
          f"({'no auth, loopback only' if tokens is None else f'{len(tokens)} tokens'})", file=sys.stderr, flush=True)
    serve(settings, config, tokens, host=args.host, port=args.port, log_level=args.log_level)
    return 0
