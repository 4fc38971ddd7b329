"""``bimnav assess``: the danger table of a model's families; plus the assessor options other commands reuse."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import Any

from ..errors import InputError, StoreyError


def add_assessor_options(p: argparse.ArgumentParser) -> None:
    """Add the danger-assessment options (``--assessor``, ``--context``, ``--overrides``, ...) to ``p``."""
    g = p.add_argument_group("danger assessment")
    g.add_argument("--assessor", choices=["rules", "openai", "llamacpp", "manual"], default="rules",
                   help="who rates each family's danger: rules (offline default), openai (any "
                        "OpenAI-compatible endpoint), llamacpp (a local GGUF file), manual (a file)")
    ctx = g.add_mutually_exclusive_group()
    ctx.add_argument("--context", metavar="TEXT", help="site notes for the LLM assessors (e.g. 'grinder running in room 2')")
    ctx.add_argument("--context-file", metavar="F", help="read the site notes from a text file")
    g.add_argument("--overrides", metavar="F", help="YAML/JSON file of family -> danger applied on top of any assessor")
    g.add_argument("--manual-file", metavar="F", help="the danger file of --assessor manual (default: --overrides)")
    g.add_argument("--model", dest="llm_model", metavar="NAME",
                   help="LLM model name (default: $BIMNAV_LLM_MODEL, else the endpoint's first model)")
    g.add_argument("--base-url", metavar="URL", help="OpenAI-compatible endpoint (default: $OPENAI_BASE_URL, else api.openai.com)")
    g.add_argument("--api-key", metavar="KEY", help="API key (default: $OPENAI_API_KEY; local servers need none)")
    g.add_argument("--model-path", metavar="GGUF", help="GGUF model file for --assessor llamacpp")
    g.add_argument("--llm-timeout", type=float, default=120.0, metavar="S",
                   help="seconds to wait for one LLM answer (default 120)")
    g.add_argument("--normalize", choices=["none", "paper"], default="none",
                   help="none: each danger is its family's field scale (default); paper: scale all so they sum to <= 0.5")
    g.add_argument("--refresh", action="store_true", help="ask the LLM again even when its answer is cached")


def _context(args: argparse.Namespace) -> str | None:
    path = getattr(args, "context_file", None)
    if path:
        try:
            return Path(path).read_text(encoding="utf-8").strip() or None
        except OSError as exc:
            raise InputError(f"cannot read the context file {path}: {exc.strerror or exc}") from None
    return getattr(args, "context", None) or None


def assess_from_args(args: argparse.Namespace, families) -> list:
    """Run :func:`bimnav.semantics.assess` with the options of :func:`add_assessor_options`.

    Assessor warnings (fallbacks to the rules, hand-set values below a hazard floor) are printed
    to stderr as ``bimnav: warning: ...`` lines.
    """
    from ..semantics import AssessorWarning, assess

    assessor = getattr(args, "assessor", "rules")
    manual_file = getattr(args, "manual_file", None)
    if assessor == "manual" and not manual_file:
        manual_file = getattr(args, "overrides", None)
        if not manual_file:
            raise InputError("--assessor manual needs a danger file", "pass --manual-file F (or --overrides F)")
    options: dict[str, Any] = {
        "base_url": getattr(args, "base_url", None),
        "model": getattr(args, "llm_model", None),
        "api_key": getattr(args, "api_key", None),
        "model_path": getattr(args, "model_path", None),
        "manual_file": manual_file,
        "timeout_s": getattr(args, "llm_timeout", None),
    }
    normalize = getattr(args, "normalize", "none")
    overrides = getattr(args, "overrides", None)
    if assessor == "manual" and overrides == manual_file:
        overrides = None  # the same file as backend and as overrides would say "override" twice
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AssessorWarning)
        dangers = assess(families, assessor, context=_context(args), refresh=getattr(args, "refresh", False),
                         normalize=None if normalize == "none" else normalize, overrides=overrides, **options)
    for w in caught:
        if issubclass(w.category, AssessorWarning):
            print(f"bimnav: warning: {w.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return dangers


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("assess", help="rate the danger of every object family in a model, with reasons",
                       description="Print the danger coefficient and reason of every object family in MODEL.")
    p.add_argument("model", help="model file: .ifc, .json scene, .gltf/.glb/.obj")
    p.add_argument("--storey", help="only families with objects on this storey (by name)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON list of {family, ifc_class, count, danger, reason, source, ...}")
    add_assessor_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..io import load
    from ..semantics import danger_table

    scene = load(args.model)
    objects = None
    if args.storey is not None:
        if scene.storey(args.storey) is None:
            names = ", ".join(repr(s.name) for s in scene.storeys) or "none"
            raise StoreyError(f"no storey {args.storey!r} in {Path(args.model).name}", f"storeys: {names}")
        objects = scene.on_storey(args.storey)
    dangers = assess_from_args(args, scene.families(objects))
    if args.json:
        print(json.dumps([d.as_dict() for d in dangers], ensure_ascii=False, indent=1))
    else:
        print(danger_table(dangers))
    return 0
