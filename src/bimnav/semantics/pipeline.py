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
from bimnav.semantics.base import (
    AssessorWarning,
    Danger,
    Rating,
    assessor_names,
    create_assessor,
)
from bimnav.semantics.cache import AnswerCache, cache_key
from bimnav.semantics.manual import load_manual, match_manual
from bimnav.semantics.normalize import NORMALIZE_MODES, normalize_scales
from bimnav.semantics.prompt import PROMPT_VERSION
from bimnav.semantics.rules import match_family, rate_by_rules
from bimnav.semantics.uncertainty import RISKS, fuse, risk_value

HAND_SET_BACKENDS = ("manual",)
# every backend option; one meant for another backend is ignored, an unknown one is a typo
BACKEND_OPTIONS = frozenset({"base_url", "model", "api_key", "timeout_s", "retries", "backoff_s", "chunk_size",
                             "context_length", "seed", "temperature", "client", "model_path", "n_ctx", "n_threads",
                             "manual_file"})
MAX_SAMPLES = 50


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


Entry = tuple[Rating, str, str | None, bool]


def _problem_note(backend: Any, keys: Sequence[str], n: int = 3) -> str:
    problems = getattr(backend, "problems", None) or {}
    notes = [f"{_short(k, 40)}: {problems[k]}" for k in keys if k in problems][:n]
    return f" ({'; '.join(notes)})" if notes else ""


def _backend_ratings(backend: Any, families: Sequence[Family], context: str | None, *, use_cache: bool,
                     refresh: bool, fallback: bool, samples: int = 0
                     ) -> tuple[dict[str, Entry], dict[str, list[float]]]:
    """``({key: (rating, source, model, cached)}, {key: sample values})`` for ``families`` from
    ``backend``, the rules filling gaps. With ``samples`` > 0 (and a backend that samples) each
    family is asked ``samples`` times (temperature > 0, one seed per sample, each cached on its own);
    the rating kept is the sample nearest the median, the values go to the uncertainty fusion."""
    out: dict[str, Entry] = {}
    sampled: dict[str, list[float]] = {}
    if not families:
        return out, sampled
    if samples > 0 and not getattr(backend, "samples_supported", False):
        warnings.warn(f"--samples {samples} is ignored: the {backend.name} assessor gives one answer (the interval "
                      "comes from the rules)", AssessorWarning, stacklevel=3)
    if backend.name == "rules":
        got_rules = backend.rate(families, context)  # the rules read the context too
        return {f.key: (got_rules[f.key], "rules", None, False) for f in families}, sampled
    draws: list[int | None] = list(range(samples)) if samples > 0 and getattr(backend, "samples_supported", False) \
        else [None]
    got: dict[str, list[tuple[Rating, bool]]] = {f.key: [] for f in families}
    source, model = backend.name, None
    cache = AnswerCache() if (use_cache and backend.cacheable) else None
    try:
        source, model = backend.source, backend.model  # may ask the endpoint for its model
        cache_model = getattr(backend, "cache_id", model)
        endpoint = getattr(backend, "endpoint", None)
        for draw in draws:
            keys: dict[str, str] = {}
            done: set[str] = set()
            if cache is not None:
                for f in families:
                    keys[f.key] = cache_key(backend.name, cache_model, PROMPT_VERSION, context, f.as_prompt_record(),
                                            endpoint=endpoint, sample=draw)
                    hit = None if refresh else cache.get(keys[f.key])
                    if hit is not None:
                        got[f.key].append((hit, True))
                        done.add(f.key)
            pending = [f for f in families if f.key not in done]
            if not pending:
                continue
            answer = backend.rate(pending, context, sample=draw) if draw is not None else backend.rate(pending, context)
            for f in pending:
                if f.key in answer:
                    got[f.key].append((answer[f.key], False))
                    if cache is not None:
                        cache.put(keys[f.key], answer[f.key])
    except AssessorError as exc:
        if not fallback:
            raise
        if not any(got.values()):
            warnings.warn(f"{backend.name} assessor failed, the rules stand in: {exc}", AssessorWarning, stacklevel=3)
        else:
            warnings.warn(f"{backend.name} assessor failed part-way, the rules stand in for the families it did "
                          f"not rate: {exc}", AssessorWarning, stacklevel=3)
        why = _short(exc.message)
        for f in families:
            if not got[f.key]:
                out[f.key] = (rate_by_rules(f, context), f"rules (fallback: {why})", None, False)
    finally:
        if cache is not None:
            cache.warn_dropped()
    for f in families:
        answers = got[f.key]
        if answers:
            if draws == [None]:
                rating, cached = answers[0]
            else:
                values = [r.danger for r, _ in answers]
                sampled[f.key] = values
                median = sorted(values)[len(values) // 2]
                rating = min((r for r, _ in answers), key=lambda r: abs(r.danger - median))
                cached = all(c for _, c in answers)
            out[f.key] = (rating, source, model, cached)
    missing = [f for f in families if f.key not in out]
    if missing:
        if backend.name not in HAND_SET_BACKENDS:
            warnings.warn(f"{source} gave no usable rating for {len(missing)} of {len(families)} families; "
                          f"the rules rated them{_problem_note(backend, [f.key for f in missing])}",
                          AssessorWarning, stacklevel=3)
        why = "not in the manual file" if backend.name in HAND_SET_BACKENDS else f"missing from the {source} answer"
        for f in missing:
            r = rate_by_rules(f, context)
            out[f.key] = (Rating(r.danger, f"{r.reason} ({why}.)", low=r.low, high=r.high, evidence=r.evidence),
                          f"rules (fallback: {why})", None, False)
    return out, sampled


def _rules_evidence(f: Family) -> str:
    """How the rules found a value that carries no evidence of its own: exact, class or unknown."""
    m = match_family(f)
    if getattr(m, "by_class", False):
        return "class"
    return "exact" if getattr(m, "category", None) is not None else "unknown"


def _with_uncertainty(d: Danger, f: Family, rating: Rating, values: list[float] | None, risk: str,
                      floor: float | None) -> None:
    """Set ``d``'s interval (and, under ``risk``, its coefficient) from the rules prior and LLM samples.

    Rules rows keep the rules' own interval; sampled LLM rows get the Beta posterior's; a single
    deterministic LLM answer (no samples) has none and is used as given.
    """
    if values:
        prior = rate_by_rules(f)
        post = fuse(prior.danger, prior.low, prior.high, prior.evidence, values)
        low, high = post.interval
        d.evidence, d.samples, d.agreement = "fused", post.samples, post.agreement
        d.reason, d.floor_applied = rating.reason or "No reason given.", False  # the floor is judged on the fused value
        value = risk_value(post, risk)
    elif d.source.startswith("rules"):
        evidence = rating.evidence or _rules_evidence(f)
        post = fuse(rating.danger, rating.low, rating.high, evidence)
        if rating.low is not None and rating.high is not None:
            low, high = rating.low, rating.high
        else:
            low, high = post.interval
        d.evidence = d.evidence or evidence
        value = rating.danger if risk == "mean" else risk_value(post, risk)
    else:
        return
    value = min(1.0, max(0.0, float(value)))
    if floor is not None and value < floor:
        if not d.floor_applied:
            d.reason = f"{d.reason.rstrip('.')} (raised from {value:.2f} to the hazard floor {floor:g})."
        value, d.floor_applied = floor, True
    if risk != "mean" and abs(value - d.danger) > 5e-4:
        d.reason = f"{d.reason.rstrip('.')} (risk {risk}: {value:.2f})."
    d.danger = d.rating = round(value, 6)
    d.low, d.high = round(min(low, value), 6), round(max(high, value), 6)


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
           cache: bool = True, fallback: bool = True, samples: int = 0, risk: str = "mean",
           **options: Any) -> list[Danger]:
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
    samples
        Ask an LLM backend this many times per family (temperature > 0, one seed per sample) and
        fuse the answers with the rules as a Beta prior (:mod:`bimnav.semantics.uncertainty`):
        ``Danger.low``/``high`` is the 90 % credible interval, ``agreement`` how much the samples
        agree. 0 (default): one deterministic answer (temperature 0), used as given.
    risk
        Which coefficient the field uses: ``"mean"`` (posterior mean; the rules' value with the
        rules alone), ``"q90"`` (upper 90 % quantile) or ``"cvar0.9"`` (mean of the upper 10 %).
    **options
        Backend options: ``base_url``, ``model``, ``api_key``, ``timeout_s``, ``chunk_size``,
        ``context_length`` (openai); ``model_path``, ``n_ctx``, ``n_threads``, ``chunk_size``
        (llamacpp); ``manual_file`` (manual).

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
    if risk not in RISKS:
        raise InputError(f"Unknown risk {risk!r}.", hint=f"use one of: {', '.join(RISKS)}")
    if isinstance(samples, bool) or not isinstance(samples, int) or not 0 <= samples <= MAX_SAMPLES:
        raise InputError(f"samples must be a whole number from 0 to {MAX_SAMPLES}, got {samples!r}.")
    unknown = sorted(set(options) - BACKEND_OPTIONS)
    if unknown:
        raise InputError(f"Unknown assessor option {unknown[0]!r}.", hint=f"use: {', '.join(sorted(BACKEND_OPTIONS))}")
    families = list(families)
    _check_families(families)
    override = match_manual(load_manual(overrides), families, overrides) if overrides else {}
    backend = create_assessor(assessor, **{k: v for k, v in options.items() if v is not None})

    to_rate = [f for f in families if f.key not in override and f.given_danger is None]
    rated, sampled = _backend_ratings(backend, to_rate, context, use_cache=cache, refresh=refresh, fallback=fallback,
                                      samples=samples)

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
        if not hand_set:
            _with_uncertainty(dangers[-1], f, r, sampled.get(f.key), risk, match.floor)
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
    """A plain-text table like the paper's formatted GPT output: ``family (xN): danger [low-high]  reason [source]``.

    Accepts :class:`Danger` records or their ``as_dict()`` form. ``[low-high]`` is the 90 %
    credible interval, when the record has one; sampled rows name their samples and agreement.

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
        if r.get("low") is not None and r.get("high") is not None:
            value += f" [{float(r['low']):.2f}-{float(r['high']):.2f}]"
        rating = r.get("rating")
        if rating is not None and abs(float(rating) - float(r["danger"])) > 1e-9:
            value += f" (rated {float(rating):.2f})"
        notes = [_printable(r.get("source", ""))]
        if r.get("cached"):
            notes.append("cached")
        if r.get("floor_applied"):
            notes.append("floor")
        if r.get("samples"):
            agree = r.get("agreement")
            notes.append(f"{r['samples']} sample{'s' if r['samples'] != 1 else ''}"
                         + (f", agreement {float(agree):.2f}" if agree is not None else ""))
        lines.append(f"  {label.ljust(width)}  {value}  {_printable(r.get('reason', ''), 200)}  [{', '.join(notes)}]")
    return "\n".join(lines)
