"""``bimnav assess``: the danger table of a model's families; plus the assessor options other commands reuse."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..errors import InputError, StoreyError
from ..semantics import assessor_names
from .common import DEFAULTS, add_config_option, mission_config, setting


def add_assessor_options(p: argparse.ArgumentParser) -> None:
    """Add the danger-assessment options (``--assessor``, ``--context``, ``--overrides``, ...) to ``p``."""
    d = DEFAULTS.danger
    g = p.add_argument_group("danger assessment")
    setting(g, "--assessor", choices=assessor_names(), section="danger", name="assessor",
            help="who rates each family's danger: rules (offline default), openai (any OpenAI-compatible "
                 "endpoint), llamacpp (a local GGUF file), manual (a file)")
    ctx = g.add_mutually_exclusive_group()
    setting(ctx, "--context", metavar="TEXT", section="danger", name="context",
            help="site notes for the assessors (e.g. 'grinder running in room 2')")
    setting(ctx, "--context-file", metavar="F", section="danger", name="context_file",
            help="read the site notes from a text file")
    setting(g, "--overrides", metavar="F", section="danger", name="overrides",
            help="YAML/JSON file of family -> danger applied on top of any assessor")
    setting(g, "--manual-file", metavar="F", section="danger", name="manual_file",
            help="the danger file of --assessor manual (default: --overrides)")
    setting(g, "--llm-model", "--model", dest="llm_model", metavar="NAME", section="danger", name="llm_model",
            help="LLM model name (default: $BIMNAV_LLM_MODEL, else the endpoint's first model)")
    setting(g, "--base-url", metavar="URL", section="danger", name="base_url",
            help="OpenAI-compatible endpoint (default: $OPENAI_BASE_URL, else api.openai.com)")
    setting(g, "--api-key", metavar="KEY", section="danger", name="api_key",
            help="API key (default: $OPENAI_API_KEY; local servers need none)")
    setting(g, "--model-path", metavar="GGUF", section="danger", name="model_path",
            help="GGUF model file for --assessor llamacpp")
    setting(g, "--llm-timeout", type=float, metavar="S", section="danger", name="llm_timeout_s",
            help=f"deadline in seconds of one LLM request as a whole, connect to last byte (default {d.llm_timeout_s:g})")
    setting(g, "--llm-context", type=int, metavar="TOKENS", section="danger", name="llm_context",
            help="the LLM server's context length (default: asked from the server's /props or /v1/models, "
                 "else 2048)")
    setting(g, "--llm-chunk-size", type=int, metavar="N", section="danger", name="llm_chunk_size",
            help="most families per LLM request (default 25, fewer when the context is short)")
    setting(g, "--samples", type=int, metavar="N", section="danger", name="samples",
            help="ask the LLM N times per family (temperature > 0, seeded) and fuse the answers with the "
                 "rules into a mean and a 90%% credible interval (default 0: one answer, as given)")
    setting(g, "--risk", choices=["mean", "q90", "cvar0.9"], section="danger", name="risk",
            help="coefficient the field uses: posterior mean (default), upper 90%% quantile, or CVaR at 0.9")
    setting(g, "--normalize", choices=["none", "paper"], section="danger", name="normalize",
            help="none: each danger is its family's field scale (default); paper: scale all so they sum to <= 0.5")
    setting(g, "--refresh", action="store_const", const=True, section="danger", name="refresh",
            help="ask the LLM again even when its answer is cached")


def print_warnings(lines: list[str]) -> None:
    """Assessor warnings as ``bimnav: warning: ...`` lines on stderr."""
    for line in lines:
        print(f"bimnav: warning: {line}", file=sys.stderr)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("assess", help="rate the danger of every object family in a model, with reasons",
                       description="Print the danger coefficient and reason of every object family in MODEL.")
    p.add_argument("model", nargs="?", help="model file: .ifc, .json scene, .gltf/.glb/.obj (not with --benchmark)")
    p.add_argument("--benchmark", nargs="?", const="", metavar="FILE",
                   help="rate the names of a danger benchmark CSV (name, tier, ...; default "
                        "tests/data/danger_names.csv) with the rules and print per-tier medians, pairwise "
                        "ordering accuracy, tier confusion and the time per 200 families")
    p.add_argument("--storey", help="only families with objects on this storey (by name)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON list of {family, ifc_class, count, danger, reason, source, ...}")
    add_config_option(p)
    add_assessor_options(p)
    p.set_defaults(func=run)


def run_benchmark(args: argparse.Namespace) -> int:
    """``bimnav assess --benchmark [FILE]``: the rules on a named benchmark."""
    from ..semantics.benchmark import format_score, load_benchmark, score

    s = score(load_benchmark(args.benchmark or None))
    if args.json:
        print(json.dumps(s, ensure_ascii=False, indent=1))
    else:
        print(format_score(s))
    return 0


def run(args: argparse.Namespace) -> int:
    if args.benchmark is not None:
        if args.model is not None:
            raise InputError("give either MODEL or --benchmark, not both")
        return run_benchmark(args)
    if args.model is None:
        raise InputError("bimnav assess needs a MODEL file (or --benchmark [FILE])")
    from ..mission import assess_families
    from ..mission.run import load_model
    from ..semantics import danger_table

    config = mission_config(args)
    scene = load_model(args.model, config)
    objects = None
    if args.storey is not None:
        if scene.storey(args.storey) is None:
            names = ", ".join(repr(s.name) for s in scene.storeys) or "none"
            raise StoreyError(f"no storey {args.storey!r} in {Path(args.model).name}", f"storeys: {names}")
        objects = scene.on_storey(args.storey)
    dangers, warned = assess_families(scene.families(objects), config)
    print_warnings(warned)
    if args.json:
        print(json.dumps([d.as_dict() for d in dangers], ensure_ascii=False, indent=1))
    else:
        print(danger_table(dangers))
    return 0
