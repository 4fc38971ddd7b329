"""Turn a model's answer text into validated ratings, whatever shape it comes in.

Accepted: the schema's ``{"assessments": [...]}``, a bare list of items, a ``{family: number}`` or
``{family: {danger, reason}}`` mapping, any of them inside markdown fences or prose, and, when no
JSON is found, the paper's free-text form (``Grinder: Danger Level: 0.9, Reasoning: ...``) read
with regular expressions. Every number is clamped to [0, 1]; names that match no family asked
for are ignored; non-numeric values are dropped so the caller fills them from the rules.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel, ValidationError, field_validator

from bimnav.errors import AssessorError
from bimnav.semantics.base import Rating
from bimnav.semantics.rules import fold_text

MAX_REASON_CHARS = 300
# reasons that say nothing: schema placeholders, echoes of the prompt
_EMPTY_REASONS = {"", "one sentence", "reason", "string", "none", "n a", "na", "null", "todo", "tbd", "unknown",
                  "no reason", "x", "danger", "dangerous", "safe", "ok", "yes", "no"}
_MAX_JSON_CANDIDATES = 200
_FENCE = re.compile(r"```[a-zA-Z0-9_-]*\s*\n?(.*?)```", re.DOTALL)
_NUMBER = re.compile(r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?\s*(%)?")
_FAMILY_KEYS = ("family", "name", "family_name", "object", "item", "element")
_DANGER_KEYS = ("danger", "danger_level", "danger_coefficient", "coefficient", "score", "rating",
                "value", "level", "danger_score")
_REASON_KEYS = ("reason", "reasoning", "explanation", "justification", "why", "rationale")
_DANGER_TEXT = re.compile(
    r"(?:danger(?:\s*(?:level|coefficient|score|rating|value))?|coefficient|score|rating)"
    r"\**\s*(?:\([^)]*\))?\s*[:=\-]?\s*\**\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)\s*%?)", re.IGNORECASE)
_REASON_TEXT = re.compile(r"(?:reason(?:ing)?|explanation|because|justification)\**\s*[:\-]\s*\**\s*(.+)", re.IGNORECASE)


@dataclass
class ParsedAnswer:
    """What an answer yielded: ratings by family key plus notes for the audit trail."""

    ratings: dict[str, Rating]
    method: str  # "json" or "regex"
    unknown: list[str] = field(default_factory=list)  # names in the answer matching no family
    invalid: list[str] = field(default_factory=list)  # families whose answer was unusable
    clamped: list[str] = field(default_factory=list)  # families whose value was outside [0, 1] (invalid too)
    problems: dict[str, str] = field(default_factory=dict)  # family -> what was wrong with its answer


def reason_problem(reason: str, family: str = "", names: Sequence[str] = ()) -> str | None:
    """What is wrong with ``reason`` as a justification, or None when it is usable.

    Empty, placeholder (``"<one sentence>"``, ``"string"``), a bare number, no word of three
    letters, the family name repeated back, or only the name of one of the other families asked
    about (``names``; what small models answer) are all meaningless.

    >>> reason_problem("Rotating disc can cut.", "Grinder") is None
    True
    >>> reason_problem("", "Grinder"), reason_problem("<one sentence>"), reason_problem("Grinder", "Grinder")
    ('empty reason', 'meaningless reason', 'the reason only repeats the name')
    """
    text = " ".join(str(reason).split())
    folded = fold_text(text)
    if not folded:
        return "empty reason"
    if folded in _EMPTY_REASONS or not re.search(r"[^\W\d_]{3,}", text):
        return "meaningless reason"
    if family and folded == fold_text(family):
        return "the reason only repeats the name"
    stem = folded.removesuffix("s")
    if any(stem in (n, n.removesuffix("s")) for n in (fold_text(x) for x in names)):
        return "the reason only names a family"
    return None


def to_danger(value: Any) -> tuple[float, bool] | None:
    """``value`` as a danger in [0, 1] and whether it had to be clamped; None when not numeric.

    >>> to_danger("0.7"), to_danger(1.4), to_danger("70%"), to_danger("high")
    ((0.7, False), (1.0, True), (0.7, False), None)
    """
    if isinstance(value, bool) or value is None:
        return None
    if isinstance(value, (int, float)):
        try:
            x = float(value)
        except OverflowError:
            x = math.copysign(math.inf, value)
    elif isinstance(value, str):
        m = _NUMBER.search(value)
        if not m:
            return None
        try:
            x = float(m.group(0).rstrip("% \t\n"))
        except (ValueError, OverflowError):
            return None
        if m.group(1):
            x /= 100.0
    else:
        return None
    if math.isnan(x):
        return None
    clamped = min(1.0, max(0.0, x))
    return clamped, clamped != x


class _Item(BaseModel):
    """One assessment as the model gave it (before family matching)."""

    family: str
    danger: Any = None
    reason: str = ""

    @field_validator("reason", mode="before")
    @classmethod
    def _reason_text(cls, v: Any) -> str:
        return "" if v is None else str(v)

    @field_validator("family", mode="before")
    @classmethod
    def _family_text(cls, v: Any) -> str:
        if not isinstance(v, (str, int, float)) or isinstance(v, bool):
            raise ValueError("family must be a string")
        return str(v)


def _norm_key(k: Any) -> str:
    return re.sub(r"[\s\-]+", "_", str(k).strip().lower())


def _pick(d: dict[str, Any], keys: Iterable[str]) -> Any:
    for k in keys:
        if k in d:
            return d[k]
    return None


def _item_from_dict(d: dict[Any, Any], family: Any = None) -> _Item | None:
    nd = {_norm_key(k): v for k, v in d.items()}
    fam = family if family is not None else _pick(nd, _FAMILY_KEYS)
    try:
        return _Item(family=fam, danger=_pick(nd, _DANGER_KEYS), reason=_pick(nd, _REASON_KEYS))
    except ValidationError:
        return None


def _items_from_json(value: Any) -> list[_Item]:
    """Assessment items in any of the accepted JSON shapes (empty when none)."""
    if isinstance(value, list):
        return [it for v in value if isinstance(v, dict) and (it := _item_from_dict(v)) is not None]
    if not isinstance(value, dict):
        return []
    nd = {_norm_key(k): v for k, v in value.items()}
    for key in ("assessments", "families", "dangers", "results", "items", "objects", "ratings"):
        if isinstance(nd.get(key), list):
            return _items_from_json(nd[key])
    if _pick(nd, _FAMILY_KEYS) is not None and _pick(nd, _DANGER_KEYS) is not None:
        item = _item_from_dict(value)
        if item is not None and to_danger(item.danger) is not None:
            return [item]
    items = []  # a mapping family -> number | {danger, reason}
    for k, v in value.items():
        if isinstance(v, dict):
            item = _item_from_dict(v, family=k)
        else:
            try:
                item = _Item(family=k, danger=v)
            except ValidationError:
                item = None
        if item is not None:
            items.append(item)
    return items


def _json_values(text: str) -> Iterable[Any]:
    """JSON values found in ``text``: fenced blocks first, then every ``{``/``[`` start, in order."""
    decoder = json.JSONDecoder()
    chunks = [m.group(1) for m in _FENCE.finditer(text)] + [text]
    tried = 0
    for chunk in chunks:
        for m in re.finditer(r"[\[{]", chunk):
            tried += 1
            if tried > _MAX_JSON_CANDIDATES:
                return
            try:
                value, _ = decoder.raw_decode(chunk, m.start())
            except (ValueError, RecursionError):
                continue
            yield value


def _family_matcher(family_keys: Sequence[str],
                    aliases: dict[str, str] | None = None) -> tuple[dict[str, str], dict[str, str]]:
    exact = {k: k for k in family_keys}
    for alias, k in (aliases or {}).items():
        exact.setdefault(alias, k)
    folded: dict[str, str] = {}
    for k in family_keys:
        folded.setdefault(fold_text(k), k)
    return exact, folded


def _clean_reason(reason: str) -> str:
    reason = " ".join(reason.replace("*", " ").split())
    return reason[:MAX_REASON_CHARS]


def _collect(items: Iterable[_Item], family_keys: Sequence[str], raw: str, method: str,
             aliases: dict[str, str] | None = None) -> ParsedAnswer:
    exact, folded = _family_matcher(family_keys, aliases)
    out = ParsedAnswer(ratings={}, method=method)
    for it in items:
        key = exact.get(it.family) or folded.get(fold_text(it.family))
        if key is None:
            out.unknown.append(it.family[:200])
            continue
        if key in out.ratings or key in out.problems:  # the first answer for a family counts
            continue
        value = to_danger(it.danger)
        problem = None
        if value is None:
            problem = f"danger {_short_value(it.danger)} is not a number"
        elif value[1]:
            out.clamped.append(key)
            problem = f"danger {_short_value(it.danger)} is outside 0..1"
        else:
            problem = reason_problem(it.reason, key, family_keys)
        if problem is not None:
            out.invalid.append(key)
            out.problems[key] = problem
            continue
        assert value is not None  # a value that is not a number always sets a problem
        out.ratings[key] = Rating(danger=value[0], reason=_clean_reason(it.reason), raw=raw, evidence="llm")
    return out


def _short_value(v: Any) -> str:
    s = repr(v) if isinstance(v, str) else str(v)
    return s if len(s) <= 20 else s[:19] + "…"


def _items_from_text(text: str, family_keys: Sequence[str]) -> list[_Item]:
    """The paper's free-text form: a line naming a family, then 'Danger Level: x' / 'Reasoning: ...'."""
    folded = sorted(((fold_text(k), k) for k in family_keys if fold_text(k)), key=lambda p: -len(p[0]))
    found: dict[str, dict[str, Any]] = {}
    current: str | None = None
    for line in text.splitlines()[:5000]:
        fl = f" {fold_text(line)} "
        for fk, key in folded:
            if f" {fk} " in fl:
                current = key
                break
        if current is None:
            continue
        entry = found.setdefault(current, {"family": current})
        d = _DANGER_TEXT.search(line)
        if d is None and current and ":" in line:
            # "Grinder: 0.9 - cutting tool"
            after = line.split(":", 1)[1]
            d2 = re.match(r"\s*\**\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)\s*%?)", after)
            if d2 and "danger" not in entry:
                entry["danger"] = d2.group(1)
        elif d is not None and "danger" not in entry:
            entry["danger"] = d.group(1)
        r = _REASON_TEXT.search(line)
        if r is not None and "reason" not in entry:
            entry["reason"] = r.group(1)
    items = []
    for entry in found.values():
        if "danger" in entry:
            try:
                items.append(_Item(**entry))
            except ValidationError:
                continue
    return items


def read_answer(text: str, family_keys: Sequence[str], aliases: dict[str, str] | None = None) -> ParsedAnswer:
    """Like :func:`parse_answer`, but an answer with nothing usable gives an empty result, not an error."""
    if not isinstance(text, str):
        return ParsedAnswer(ratings={}, method="none")
    best: ParsedAnswer | None = None
    for value in _json_values(text):
        items = _items_from_json(value)
        if not items:
            continue
        parsed = _collect(items, family_keys, text, "json", aliases)
        if best is None or len(parsed.ratings) + len(parsed.problems) > len(best.ratings) + len(best.problems):
            best = parsed
        if len(best.ratings) + len(best.problems) == len(set(family_keys)):
            break
    if best is None or not best.ratings:
        regex = _collect(_items_from_text(text, family_keys), family_keys, text, "regex", aliases)
        if regex.ratings or best is None:
            best = regex
    return best if best is not None else ParsedAnswer(ratings={}, method="none")


def parse_answer(text: str, family_keys: Sequence[str], aliases: dict[str, str] | None = None) -> ParsedAnswer:
    """Validated ratings for ``family_keys`` from a model's answer ``text``.

    Parameters
    ----------
    text
        The answer as the model returned it (JSON, JSON in prose or fences, or free text).
    family_keys
        The family keys that were asked for; answers for other names are ignored.
    aliases
        Other names an answer may use for a family (``{"1": "Chair"}``: the prompt ids).

    Raises
    ------
    AssessorError
        When the answer holds no usable rating for any family asked for (the only error raised).

    Examples
    --------
    >>> p = parse_answer('Sure! ```json\\n{"1": {"danger": 0.5, "reason": "It can tip over."}, '
    ...                  '"2": {"danger": 5, "reason": "Cuts."}}\\n```', ["Chair", "Grinder"], {"1": "Chair", "2": "Grinder"})
    >>> p.ratings["Chair"].danger, p.problems
    (0.5, {'Grinder': 'danger 5 is outside 0..1'})
    """
    best = read_answer(text, family_keys, aliases)
    if not best.ratings:
        detail = ""
        if best.unknown:
            detail = f" (it named only unknown families: {', '.join(best.unknown[:3])})"
        elif best.invalid:
            detail = f" ({best.invalid[0]}: {best.problems.get(best.invalid[0], 'invalid')})"
        raise AssessorError(f"The model's answer held no usable danger rating{detail}.",
                            hint="the families were rated by the rules instead")
    return best
