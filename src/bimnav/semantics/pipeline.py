"""``assess``: run a backend over families and make its answer safe to use; ``danger_table``: show it.

Order of precedence for a family's value (first that applies):

1. a manual ``overrides`` file entry,
2. a danger given in the model file itself (``Family.given_danger``),
3. the backend's answer (cached answers included), raised to the family's hazard floor,
4. the rules, when the backend failed or left the family out (the source says why).

Hand-set values (1, 2 and the ``manual`` backend) are the user's decision and are kept even below
a hazard floor, with a warning; machine answers (rules, LLMs) can never go below it.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from bimnav.errors import AssessorError, InputError
from bimnav.scene import Family
from bimnav.semantics.base import AssessorWarning, Danger, Rating, assessor_names, create_assessor
from bimnav.semantics.cache import AnswerCache, cache_key
from bimnav.semantics.manual import load_manual, match_manual
from bimnav.semantics.normalize import NORMALIZE_MODES, normalize_scales
from bimnav.semantics.prompt import PROMPT_VERSION
from bimnav.semantics.rules import match_family, rate_by_rules

HAND_SET_BACKENDS = ("manual",)
# every backend option; one meant for another backend is ignored, an unknown one is a typo
BACKEND_OPTIONS = frozenset({"base_url", "model", "api_key", "timeout_s", "retries", "backoff_s", "chunk_size",
                             "seed", "client", "model_path", "n_ctx", "n_threads", "manual_file"})


def _check_families(families: Sequence[Family]) -> None:
    seen: set[str] = set()
    for f in families:
        if not isinstance(f, Family):
            raise InputError(f"assess() takes bimnav.scene.Family records, got {type(f).__name__}.",
                             hint="use Scene.families()")
        if f.key in seen:
            raise InputError(f"Family {f.key!r} appears twice.", hint="family keys must be unique")
        seen.add(f.key)
        g = f.given_danger
        if g is not None and (isinstance(g, bool) or not isinstance(g, (int, float))
                              or math.isnan(float(g)) or not 0.0 <= float(g) <= 1.0):
            raise InputError(f"The model file gives family {f.key!r} the danger {g!r}, outside [0, 1].",
                             hint="fix the value in the model file or override it with --overrides")


def _short(text: str, n: int = 120) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "…"


def _backend_ratings(backend: Any, families: Sequence[Family], context: str | None, *, use_cache: bool,
                     refresh: bool, fallback: bool) -> dict[str, tuple[Rating, str, str | None, bool]]:
    """``{key: (rating, source, model, cached)}`` for ``families`` from ``backend``, rules filling gaps."""
    out: dict[str, tuple[Rating, str, str | None, bool]] = {}
    if not families:
        return out
    if backend.name == "rules":
        got = backend.rate(families, context)  # the rules read the context too
        return {f.key: (got[f.key], "rules", None, False) for f in families}
    try:
        source, model = backend.source, backend.model  # may ask the endpoint for its model
        cache = AnswerCache() if (use_cache and backend.cacheable) else None
        keys: dict[str, str] = {}
        if cache is not None:
            cache_model = getattr(backend, "cache_id", model)
            for f in families:
                keys[f.key] = cache_key(backend.name, cache_model, PROMPT_VERSION, context, f.as_prompt_record())
                hit = None if refresh else cache.get(keys[f.key])
                if hit is not None:
                    out[f.key] = (hit, source, model, True)
        pending = [f for f in families if f.key not in out]
        got = backend.rate(pending, context) if pending else {}
        for f in pending:
            if f.key in got:
                out[f.key] = (got[f.key], source, model, False)
                if cache is not None:
                    cache.put(keys[f.key], got[f.key])
        missing = [f for f in pending if f.key not in got]
        if missing:
            if backend.name not in HAND_SET_BACKENDS:
                warnings.warn(f"{source} gave no usable rating for {len(missing)} of {len(pending)} families; "
                              f"the rules rated them", AssessorWarning, stacklevel=3)
            why = "not in the manual file" if backend.name in HAND_SET_BACKENDS else f"missing from the {source} answer"
            for f in missing:
                r = rate_by_rules(f)
                out[f.key] = (Rating(r.danger, f"{r.reason} ({why}.)"), f"rules (fallback: {why})", None, False)
    except AssessorError as exc:
        if not fallback:
            raise
        warnings.warn(f"{backend.name} assessor failed, the rules stand in: {exc}", AssessorWarning, stacklevel=3)
        why = _short(exc.message)
        for f in families:
            if f.key not in out:
                r = rate_by_rules(f)
                out[f.key] = (r, f"rules (fallback: {why})", None, False)
    return out


def _interval(rating: Rating, danger: float) -> tuple[float | None, float | None, str | None]:
    """``(low, high, evidence)`` of ``rating`` around the final ``danger``: shifted by as much as a hazard
    floor raised the value, clamped so that low <= danger <= high (None when the backend gave none)."""
    if rating.low is None or rating.high is None:
        return None, None, rating.evidence
    shift = max(0.0, danger - rating.danger)
    low = min(max(0.0, min(1.0, rating.low + shift)), danger)
    high = max(min(1.0, rating.high + shift), danger)
    return low, high, rating.evidence


def assess(families: Sequence[Family], assessor: str = "rules", *, context: str | None = None,
           refresh: bool = False, normalize: str | None = None, overrides: str | Path | None = None,
           cache: bool = True, fallback: bool = True, **options: Any) -> list[Danger]:
    """Danger coefficients in [0, 1], with reasons, for ``families``.

    Parameters
    ----------
    families
        From :meth:`bimnav.scene.Scene.families`.
    assessor
        ``"rules"`` (offline default), ``"openai"``, ``"llamacpp"`` or ``"manual"``.
    context
        Operator notes about the site, passed to LLM backends (as quoted data) and cache-keyed.
    refresh
        Ask the backend again even when an answer is cached (the new answer is cached).
    normalize
        None/"none": each rating is its family's field scale; "paper": all are scaled by one factor
        so they sum to at most 0.5 (``Danger.rating`` keeps the unscaled value).
    overrides
        A manual danger file applied on top of any backend.
    cache
        Use the on-disk answer cache (``$BIMNAV_CACHE_DIR/assess``) at all.
    fallback
        When a backend fails at run time, warn and use the rules (default) instead of raising.
    **options
        Backend options: ``base_url``, ``model``, ``api_key``, ``timeout_s``, ``chunk_size`` (openai);
        ``model_path``, ``n_ctx``, ``n_threads`` (llamacpp); ``manual_file`` (manual).

    Raises
    ------
    AssessorError
        Unknown assessor or a backend that cannot be configured (missing key, model file, package).
    InputError
        Bad families, overrides or manual file, or an unknown normalisation.

    Examples
    --------
    >>> from bimnav.scene import Family
    >>> fams = [Family(k, None, 1, [], [], {}, [], []) for k in ("Grinder", "Chair", "Basic Wall")]
    >>> [(d.family, d.danger) for d in assess(fams)]
    [('Grinder', 0.9), ('Chair', 0.5), ('Basic Wall', 0.2)]
    """
    if assessor not in assessor_names():
        raise AssessorError(f"Unknown assessor {assessor!r}.", hint=f"use one of: {', '.join(assessor_names())}")
    if normalize not in (None, *NORMALIZE_MODES):
        raise InputError(f"Unknown normalisation {normalize!r}.", hint="use 'none' or 'paper'")
    unknown = sorted(set(options) - BACKEND_OPTIONS)
    if unknown:
        raise InputError(f"Unknown assessor option {unknown[0]!r}.", hint=f"use: {', '.join(sorted(BACKEND_OPTIONS))}")
    families = list(families)
    _check_families(families)
    override = match_manual(load_manual(overrides), families, overrides) if overrides else {}
    backend = create_assessor(assessor, **{k: v for k, v in options.items() if v is not None})

    to_rate = [f for f in families if f.key not in override and f.given_danger is None]
    rated = _backend_ratings(backend, to_rate, context, use_cache=cache, refresh=refresh, fallback=fallback)

    dangers: list[Danger] = []
    for f in families:
        match = match_family(f)
        floor_applied = False
        if f.key in override:
            r, source, model, cached, hand_set = override[f.key], "manual (override)", None, False, True
        elif f.given_danger is not None:
            r = Rating(float(f.given_danger), "Danger coefficient given in the model file.")
            source, model, cached, hand_set = "model file", None, False, True
        else:
            r, source, model, cached = rated[f.key]
            hand_set = source in HAND_SET_BACKENDS
        danger, reason = r.danger, r.reason or "No reason given."
        if match.floor is not None and danger < match.floor:
            if hand_set:
                warnings.warn(f"family {f.key!r} is set to {danger:g} by hand, below the "
                              f"'{match.floor_category}' hazard floor {match.floor:g}", AssessorWarning, stacklevel=2)
                reason = f"{reason.rstrip('.')} (set by hand below the '{match.floor_category}' floor {match.floor:g})."
            else:
                reason = (f"{reason.rstrip('.')} (raised from {danger:g} to the '{match.floor_category}' "
                          f"hazard floor {match.floor:g}).")
                danger, floor_applied = match.floor, True
        low, high, evidence = _interval(r, danger)
        dangers.append(Danger(family=f.key, ifc_class=f.ifc_class, count=f.count, danger=danger, reason=reason,
                              source=source, model=model, cached=cached, raw=r.raw, floor_applied=floor_applied,
                              rating=danger, low=low, high=high, evidence=evidence,
                              keep_out_m=r.keep_out_m))
    scales = normalize_scales([d.danger for d in dangers], normalize)
    for d, s in zip(dangers, scales):
        d.danger = float(s)
    return dangers


def _printable(text: Any, width: int | None = None) -> str:
    """``text`` with control characters replaced (family names are untrusted), optionally cut."""
    s = "".join(ch if ch.isprintable() else "?" for ch in str(text))
    if width is not None and len(s) > width:
        s = s[: width - 1] + "…"
    return s


def danger_table(dangers: Sequence[Danger | Mapping[str, Any]]) -> str:
    """A plain-text table like the paper's formatted GPT output: ``family (xN): danger  reason [source]``.

    Accepts :class:`Danger` records or their ``as_dict()`` form.

    >>> print(danger_table([Danger(family="Grinder", count=2, danger=0.9, reason="Cuts.", source="rules")]))
    Object evaluation and danger coefficients
      Grinder (x2)  0.90  Cuts.  [rules]
    """
    rows = [d.as_dict() if isinstance(d, Danger) else dict(d) for d in dangers]
    if not rows:
        return "Object evaluation and danger coefficients\n  (no families)"
    labels = [f"{_printable(r['family'], 48)} (x{r.get('count', 0)})" for r in rows]
    width = max(len(s) for s in labels)
    lines = ["Object evaluation and danger coefficients"]
    for label, r in zip(labels, rows):
        value = f"{float(r['danger']):.2f}"
        rating = r.get("rating")
        if rating is not None and abs(float(rating) - float(r["danger"])) > 1e-9:
            value += f" (rated {float(rating):.2f})"
        notes = [_printable(r.get("source", ""))]
        if r.get("cached"):
            notes.append("cached")
        if r.get("floor_applied"):
            notes.append("floor")
        lines.append(f"  {label.ljust(width)}  {value}  {_printable(r.get('reason', ''), 200)}  [{', '.join(notes)}]")
    return "\n".join(lines)
