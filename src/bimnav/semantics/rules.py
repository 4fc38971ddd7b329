"""The offline, deterministic assessor: it reads the whole name, finds its head noun and combines it
with what the model says (IFC class, PredefinedType, ObjectType, classification, Pset flags).

The categories are in ``rules.yaml``, the words in ``lexicon/<lang>.yaml`` (en, de, fr, es, it),
both beside this module; docs/danger.md describes the rules. In short:

1. :func:`bimnav.semantics.names.tokenize` splits a name into clauses, segments and folded words
   (only the first clause of a name counts); each word is normalised (plurals, German compounds
   split against the lexicon, misspellings within a small edit distance) and the words are matched
   against the lexicon, longest phrase first.
2. The **head** of the first noun phrase (it ends at "with/for/by/near/parked/..." or their
   equivalents) decides the category: the last noun in English and German, the first in French,
   Spanish and Italian (the language with more matched words decides). A sign/marker word, a
   "recessed" or a "<hazard>-free"/"no <hazard>" makes the name a marker.
3. Modifiers can raise the head, never lower it: hazard adjectives ("hot", "ride-on"), carried
   hazards ("gas cabinet", "trolley with gas cylinders"), hazards named in descriptions. A hazard
   floor comes only from the head (or from the family's IFC classes / PredefinedType, which are the
   model's own statement of what the object is).
4. Precedence: the name's specific head > ObjectType / PredefinedType > classification
   (title, then code) > the IFC class row > the default 0.5.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any

import yaml

from bimnav.scene import Family
from bimnav.semantics.base import AssessorWarning, Rating
from bimnav.semantics.names import MAX_NAME_CHARS, Token, fold_word, tokenize

LANGS = ("en", "de", "fr", "es", "it")
MAX_TEXTS = 8
"""Element names, descriptions and property values read per family (with the key): a family of
10 000 chairs costs as much as one of 8."""
MAX_PHRASE = 5
FUZZY_MIN_LEN = 5
MARKER_CATEGORIES = frozenset({"marker", "recessed"})
_NAME_LIKE_KEY = re.compile(r"name|type|description|category|family|reference|label", re.I)
_CLASSIFICATION_CODE = re.compile(r"\b((?:Pr|Ss|EF|En|SL|Co|Ac|Ee|Zz)_\d\d(?:_\d\d)*|\d\d-\d\d(?: \d\d)*)\b")
_TIME_WINDOW = re.compile(r"\d{1,2}(?::\d\d)?\s*(?:-|–|—|to|bis)\s*\d{1,2}(?::\d\d)?(?:\s*h)?")


# ---------------------------------------------------------------------------- the tables
@dataclass(frozen=True)
class Category:
    """One row of the taxonomy (rules.yaml)."""

    id: str
    group: str
    danger: float
    reason: str
    floor: float | None
    carry: bool
    ifc_classes: frozenset[str]


@dataclass(frozen=True, slots=True)
class Entry:
    """One lexicon phrase: what kind of word it is and, for nouns, its category."""

    term: str
    kind: str  # noun, generic, adj, with, break, negafter, negbefore, conj, known
    category: str | None = None
    langs: frozenset[str] = frozenset()
    raise_to: float = 0.0
    expands: str | None = None
    upper_only: bool = False


@dataclass(frozen=True)
class Taxonomy:
    """The loaded rules: categories, lexicon and the derived lookup tables."""

    categories: tuple[Category, ...]
    default_danger: float
    default_reason: str
    discount: float
    widths: dict[str, float]
    codes: tuple[tuple[str, str], ...]
    psets: dict[str, float]
    context: dict[str, Any]
    phrases: dict[tuple[str, ...], Entry]
    words: frozenset[str]
    content: frozenset[str]
    tails: dict[str, Entry]
    prefixes: dict[str, Entry]
    fuzzy: dict[str, tuple[str, ...]]
    head_first: frozenset[str]
    _by_id: dict[str, Category] = field(default_factory=dict, repr=False)

    def by_id(self, category_id: str) -> Category:
        return self._by_id[category_id]


def fold_text(text: str) -> str:
    """Lower-case words of ``text``: umlauts folded, accents dropped, CamelCase and separators split.

    >>> fold_text("M_Chair-Breuer")
    'm chair breuer'
    >>> fold_text("Heizkörper/FireExtinguisher")
    'heizkoerper fire extinguisher'
    """
    text = fold_word(text)
    text = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", text)
    text = re.sub(r"[^A-Za-z0-9]+", " ", text)
    return " ".join(text.lower().split())


def _phrase_words(term: str) -> tuple[str, ...]:
    return tuple(t.word for t in tokenize(term) if t.word != "&")


def _load(rules_text: str, lexicons: dict[str, str]) -> Taxonomy:
    data = yaml.safe_load(rules_text)
    cats = tuple(Category(id=cid, group=str(row["group"]), danger=float(row["danger"]), reason=str(row["reason"]),
                          floor=float(row["floor"]) if row.get("floor") is not None else None,
                          carry=bool(row.get("carry", False)), ifc_classes=frozenset(row.get("ifc_classes", [])))
                 for cid, row in data["categories"].items())
    by_id = {c.id: c for c in cats}
    phrases: dict[tuple[str, ...], Entry] = {}
    tails: dict[str, Entry] = {}
    prefixes: dict[str, Entry] = {}
    head_first: set[str] = set()

    def add(words: tuple[str, ...], entry: Entry) -> None:
        if not words:
            return
        old = phrases.get(words)
        if old is None:
            phrases[words] = entry
        elif old.kind == entry.kind and old.category == entry.category:  # same word in two languages
            phrases[words] = Entry(old.term, old.kind, old.category, old.langs | entry.langs, old.raise_to,
                                   old.expands, old.upper_only)

    for lang in LANGS:
        lex = yaml.safe_load(lexicons[lang])
        if lex.get("head") == "first":
            head_first.add(lang)
        langs = frozenset({lang})
        upper = {str(u) for u in lex.get("upper_only", [])}
        for abbr, (cid, expansion) in (lex.get("abbreviations") or {}).items():  # before the terms: they win
            add((str(abbr),), Entry(str(abbr).upper(), "noun", str(cid), langs, expands=str(expansion),
                                    upper_only=str(abbr) in upper))
        for cid, terms in lex.get("terms", {}).items():
            if cid not in by_id:
                raise ValueError(f"lexicon/{lang}.yaml: unknown category {cid!r}")
            for raw in terms:
                if isinstance(raw, bool):
                    raise TypeError(f"lexicon/{lang}.yaml: {cid} holds a YAML boolean; quote words like 'on', 'no'")
                term = str(raw)
                words = _phrase_words(term.strip("*"))
                entry = Entry(" ".join(words), "noun", cid, langs)
                if term.startswith("*"):
                    if len(words) == 1:
                        tails.setdefault(words[0], entry)
                    continue
                if term.endswith("*"):
                    if len(words) == 1:
                        prefixes.setdefault(words[0], entry)
                    continue
                add(words, entry)
                if lang == "de" and len(words) == 1 and len(words[0]) >= 4:
                    tails.setdefault(words[0], entry)
        for adj, value in (lex.get("adjectives") or {}).items():
            add(_phrase_words(str(adj)), Entry(str(adj), "adj", None, langs, raise_to=float(value)))
        for key, kind in (("with_words", "with"), ("breakers", "break"), ("neg_after", "negafter"),
                          ("neg_before", "negbefore"), ("conj", "conj"), ("generic", "generic"), ("known", "known")):
            for w in lex.get(key) or []:
                if isinstance(w, bool):
                    raise TypeError(f"lexicon/{lang}.yaml: {key} holds a YAML boolean; quote words like 'on', 'no'")
                words = _phrase_words(str(w)) if len(str(w)) > 1 else (str(w),)
                add(words, Entry(" ".join(words), kind, None, langs))
    add(("&",), Entry("&", "conj"))
    all_words = frozenset(w for p in phrases for w in p)
    content = frozenset(w for p, e in phrases.items() if e.kind in ("noun", "adj", "generic") for w in p)
    fuzzy: dict[str, list[str]] = {}
    for p, e in phrases.items():
        if len(p) == 1 and e.kind == "noun" and len(p[0]) >= FUZZY_MIN_LEN and p[0].isalpha():
            fuzzy.setdefault(p[0][0], []).append(p[0])
    ctx = data.get("context", {})
    return Taxonomy(categories=cats, default_danger=float(data["default"]["danger"]),
                    default_reason=str(data["default"]["reason"]), discount=float(data.get("modifier_discount", 0.1)),
                    widths={k: float(v) for k, v in data["uncertainty"].items()},
                    codes=tuple(sorted(((str(k), str(v)) for k, v in data.get("codes", {}).items()),
                                       key=lambda kv: -len(kv[0]))),
                    psets={k: float(v) for k, v in data.get("psets", {}).items()}, context=ctx,
                    phrases=phrases, words=all_words, content=content, tails=tails, prefixes=prefixes,
                    fuzzy={k: tuple(sorted(v)) for k, v in fuzzy.items()}, head_first=frozenset(head_first),
                    _by_id=by_id)


@lru_cache(maxsize=1)
def taxonomy() -> Taxonomy:
    """The packaged rules (``bimnav/semantics/rules.yaml`` and ``lexicon/*.yaml``), loaded once."""
    root = resources.files("bimnav.semantics")
    lex = {lang: root.joinpath("lexicon", f"{lang}.yaml").read_text("utf-8") for lang in LANGS}
    return _load(root.joinpath("rules.yaml").read_text("utf-8"), lex)


@lru_cache(maxsize=512)
def ifc_ancestors(ifc_class: str) -> tuple[str, ...]:
    """``ifc_class`` and its supertypes, most specific first, per the IFC4 (else IFC2X3) schema.

    >>> ifc_ancestors("IfcWallStandardCase")[:2]
    ('IfcWallStandardCase', 'IfcWall')
    """
    try:
        import ifcopenshell.ifcopenshell_wrapper as wrapper
    except ImportError:  # pragma: no cover - ifcopenshell is a hard dependency
        return (ifc_class,)
    for schema_name in ("IFC4", "IFC2X3", "IFC4X3"):
        try:
            decl = wrapper.schema_by_name(schema_name).declaration_by_name(ifc_class)
        except Exception:  # unknown in this schema
            continue
        chain: list[str] = [decl.name()]
        # only entities have supertypes (a type such as IfcLabel is its own chain)
        ancestor = decl.supertype() if isinstance(decl, wrapper.entity) else None
        while ancestor is not None:
            chain.append(ancestor.name())
            ancestor = ancestor.supertype()
        return tuple(chain)
    return (ifc_class,)


# ---------------------------------------------------------------------------- words
_IRREGULAR = {"men": "man", "women": "woman", "people": "person", "children": "child", "shelves": "shelf",
              "knives": "knife", "feet": "foot", "geese": "goose", "mice": "mouse", "leaves": "leaf",
              "halves": "half", "dice": "die", "staffs": "staff"}


def _plural_candidates(w: str) -> Iterable[str]:
    if w in _IRREGULAR:
        yield _IRREGULAR[w]
    if len(w) > 4 and w.endswith("ies"):
        yield w[:-3] + "y"
    if len(w) > 3 and w.endswith("es"):
        yield w[:-2]
    if len(w) > 3 and w[-1] in "sn":
        yield w[:-1]
    if len(w) > 4 and w.endswith("en"):
        yield w[:-2]
    if len(w) > 3 and w[-1] == "e":
        yield w[:-1]
    if len(w) > 4 and w[-1] == "i":  # Italian carrelli -> carrello, estintori -> estintore
        yield w[:-1] + "o"
        yield w[:-1] + "e"
    if len(w) > 4 and w[-1] == "e":  # sedie -> sedia
        yield w[:-1] + "a"


@lru_cache(maxsize=8192)
def _normalise(word: str) -> tuple[str, str, Entry | None]:
    """``(word, how, compound_entry)``: how is exact, plural, compound, fuzzy or "" (unknown)."""
    tax = taxonomy()
    if word in tax.words:
        return word, "exact", None
    if not word.isalpha():
        return word, "", None
    for cand in _plural_candidates(word):  # only into content words ("none" is not a plural of "non")
        if cand in tax.content:
            return cand, "plural", None
    if len(word) >= 7:  # a German compound: the longest known tail, else a known prefix
        for i in range(3, len(word) - 2):
            tail = word[i:]
            entry = tax.tails.get(tail)
            if entry is not None and (len(tail) >= 4 or tail in tax.tails):
                return word, "compound", entry
        for i in range(len(word) - 3, 3, -1):
            entry = tax.prefixes.get(word[:i])
            if entry is not None:
                return word, "compound", entry
    if len(word) >= FUZZY_MIN_LEN:
        from rapidfuzz import process
        from rapidfuzz.distance import OSA

        pool = tax.fuzzy.get(word[0], ())
        limit = 1 if len(word) < 10 else 2
        for cand, _dist, _ in process.extract(word, pool, scorer=OSA.distance, score_cutoff=limit, limit=5):
            if abs(len(cand) - len(word)) <= 1:  # a typo, not a different, shorter word ("gradient" is no "gradin")
                return cand, "fuzzy", None
    return word, "", None


@dataclass(slots=True)
class Unit:
    """A matched lexicon phrase in a name."""

    entry: Entry
    seg: int
    how: str  # exact, plural, compound, fuzzy
    written: str
    neg: bool = False
    seg_end: int = -1  # the segment of its last token (a phrase may bridge a hyphen: "Ride-on")

    @property
    def kind(self) -> str:
        return self.entry.kind


def _units(tokens: Sequence[Token]) -> list[Unit]:
    """Lexicon units of ``tokens`` (one clause), longest phrase first, in one left-to-right pass."""
    tax = taxonomy()
    norm = [_normalise(t.word) for t in tokens]
    out: list[Unit] = []
    i, n = 0, len(tokens)
    while i < n:
        _word, how, compound = norm[i]
        if compound is not None:
            out.append(Unit(compound, tokens[i].seg, "compound", tokens[i].word))
            i += 1
            continue
        matched = False
        if how:
            for length in range(min(MAX_PHRASE, n - i), 0, -1):
                key = tuple(x[0] for x in norm[i:i + length])
                entry = tax.phrases.get(key)
                if entry is None:
                    continue
                if entry.upper_only and length == 1 and not tokens[i].upper:
                    continue
                hows = {x[1] for x in norm[i:i + length]}
                out.append(Unit(entry, tokens[i].seg, "fuzzy" if "fuzzy" in hows else "exact",
                                " ".join(t.word for t in tokens[i:i + length]), seg_end=tokens[i + length - 1].seg))
                i += length
                matched = True
                break
        if not matched:
            i += 1
    return out


# ---------------------------------------------------------------------------- reading one name
@dataclass
class Head:
    """The head of one conjunct and how much its modifiers raise it."""

    unit: Unit | None
    category: Category
    value: float
    raised_by: list[str]
    negated: list[str]


@dataclass
class Reading:
    """What one text (a name, a type, a description) says: its heads (one per conjunct) and more."""

    heads: list[Head]
    hazards: list[tuple[Category, Unit, bool]]  # hazards anywhere: (category, unit, is the head or a with-part)

    @property
    def best(self) -> Head | None:
        return max(self.heads, key=lambda h: h.value) if self.heads else None


def _lang_head_first(units: Sequence[Unit]) -> bool:
    """French/Spanish/Italian head-first order when more of the units are words only those languages
    have than words English or German have too ("robot", "table" count as English)."""
    tax = taxonomy()
    first = sum(1 for u in units if u.entry.langs and u.entry.langs <= tax.head_first)
    last = sum(1 for u in units if u.entry.langs and not u.entry.langs <= tax.head_first)
    return first > last


def _is_noun(u: Unit) -> bool:
    return u.kind == "noun"


def _conjunct_head(conj: list[Unit], withs: list[Unit], markers: list[Unit]) -> Head | None:
    tax = taxonomy()
    nouns = [u for u in conj if _is_noun(u)]
    negated = [u.written for u in nouns if u.neg]
    live = [u for u in nouns if not u.neg]
    marker = next((u for u in live + markers if u.entry.category in MARKER_CATEGORIES), None)
    if marker is not None:
        cat = tax.by_id(marker.entry.category or "marker")
        return Head(marker, cat, cat.danger, [], negated)
    if not live:
        if negated:  # "No Forklifts", "forklift-free": a sign about a hazard, not the hazard
            cat = tax.by_id("marker")
            return Head(None, cat, cat.danger, [], negated)
        if not withs or not any(_is_noun(u) for u in withs):
            return None
        # "Bank of lockers", "Set of chairs": nothing before 'of/with' says what it is
        live, withs = [u for u in withs if _is_noun(u)], []
    head = live[0] if _lang_head_first(conj) else live[-1]
    cat = tax.by_id(head.entry.category or "marker")
    value = cat.danger
    raised: list[str] = []
    idx = conj.index(head) if head in conj else -1
    for j, u in enumerate(conj):
        if u is head or u.neg:
            continue
        between = conj[min(j, idx) + 1:max(j, idx)] if idx >= 0 else []
        blocked = any(_is_noun(b) and b.entry.category == "place" for b in between)
        if blocked:
            continue
        if u.kind == "adj" and u.entry.raise_to > value:
            value, raised = u.entry.raise_to, [*raised, f"'{u.written}'"]
        elif _is_noun(u) and u.entry.category:
            mc = tax.by_id(u.entry.category)
            if mc.carry and mc.danger - tax.discount > value:
                value, raised = round(mc.danger - tax.discount, 4), [*raised, f"'{u.written}' ({mc.id})"]
    for u in withs:
        if _is_noun(u) and u.entry.category and not u.neg:
            mc = tax.by_id(u.entry.category)
            if mc.carry and mc.danger > value:
                value, raised = mc.danger, [*raised, f"'{u.written}' ({mc.id})"]
    return Head(head, cat, value, raised, negated)


def _merge_soft(by_seg: dict[int, list[Unit]], soft: set[int], bridged: set[int]) -> dict[int, list[Unit]]:
    """Soft segments (after a hyphen between words) joined to the one before when either names nothing,
    the soft one starts with a word that belongs to the one before ("-free") or a phrase bridges them."""
    out: dict[int, list[Unit]] = {}
    prev: int | None = None
    for seg in sorted(by_seg):
        units = by_seg[seg]
        if prev is not None and (seg in bridged or seg in soft and (
                not any(_is_noun(u) for u in out[prev]) or not any(_is_noun(u) for u in units)
                or units[0].kind == "negafter")):
            out[prev].extend(units)
            continue
        out[seg] = list(units)
        prev = seg
    return out


def read_text(text: str, *, first_clause: bool = True) -> Reading:
    """How the rules read one name: the head of each conjunct of its first specific segment.

    >>> r = read_text("Forklift-free zone sign")
    >>> r.best.category.id, r.best.negated
    ('marker', ['forklift'])
    >>> read_text("MEWP parked by wall").best.category.id
    'vehicle'
    """
    tokens = tokenize(text)
    if first_clause:
        tokens = [t for t in tokens if t.clause == 0]
    units = _units(tokens)
    tax = taxonomy()
    soft_segs = {t.seg for t in tokens if t.soft}
    bridged = {s for u in units if u.seg_end > u.seg for s in range(u.seg + 1, u.seg_end + 1)}
    by_seg: dict[int, list[Unit]] = {}
    for u in units:
        by_seg.setdefault(u.seg, []).append(u)
    for seg in bridged:
        by_seg.setdefault(seg, [])
    by_seg = _merge_soft(by_seg, soft_segs, bridged)
    parsed: list[tuple[list[list[Unit]], list[Unit]]] = []
    markers: list[Unit] = []
    hazards: list[tuple[Category, Unit, bool]] = []
    for seg_units in by_seg.values():
        mode, pending_neg = "np", False
        conjs: list[list[Unit]] = [[]]
        withs: list[Unit] = []
        for u in seg_units:
            k = u.kind
            if k == "with":
                if mode == "np" and conjs[-1]:  # "W-Wide Flange": a 'with' before any noun is no joint
                    mode = "with"
            elif k == "break":
                mode = "ignore"
            elif k == "conj":
                if mode == "np" and conjs[-1]:
                    conjs.append([])
            elif k == "negbefore":
                pending_neg = True
            elif k == "negafter":
                target = conjs[-1] if mode == "np" else withs
                for prev in reversed(target):
                    if _is_noun(prev):
                        prev.neg = True
                        break
            elif k in ("known",):
                continue
            else:
                if pending_neg and _is_noun(u):
                    u.neg, pending_neg = True, False
                if mode == "np":
                    conjs[-1].append(u)
                elif mode == "with":
                    withs.append(u)
        for conj in conjs:
            markers.extend(u for u in conj if _is_noun(u) and not u.neg and u.entry.category in MARKER_CATEGORIES)
        parsed.append(([c for c in conjs if c], withs))
        for u in [*(x for c in conjs for x in c), *withs]:
            if _is_noun(u) and u.entry.category and not u.neg:
                c = tax.by_id(u.entry.category)
                if c.group == "hazard":
                    hazards.append((c, u, False))
    heads: list[Head] = []
    secondary: list[Head] = []
    for conjs, withs in parsed:
        seg_heads = [h for h in (_conjunct_head(c, withs, markers) for c in conjs) if h is not None]
        if seg_heads and not heads:
            heads = seg_heads
        else:
            secondary.extend(seg_heads)
    if not heads and markers:
        cat = tax.by_id(markers[0].entry.category or "marker")
        heads = [Head(markers[0], cat, cat.danger, [], [])]
    if heads and heads[0].category.id not in MARKER_CATEGORIES:
        for h in secondary:  # later segments ("Mechanical Equipment:Boiler" is read before) raise only
            if h.unit is not None and h.category.group == "hazard":
                v = round(h.category.danger - tax.discount, 4)
                for main in heads:
                    if v > main.value:
                        main.value, main.raised_by = v, [*main.raised_by, f"'{h.unit.written}' ({h.category.id})"]
    head_units = {id(h.unit) for h in heads}
    hazards = [(c, u, id(u) in head_units) for c, u, _ in hazards]
    return Reading(heads, hazards)


# ---------------------------------------------------------------------------- a family
@dataclass(frozen=True)
class RuleMatch:
    """The rules' verdict on one family.

    ``category`` is the deciding category (None: unknown), ``term`` what decided it (a lexicon
    phrase, an IFC class, a PredefinedType or a classification), ``floor``/``floor_category`` the
    hazard floor, ``evidence`` exact/fuzzy/class/unknown and ``low``/``high`` the interval.
    """

    category: Category | None
    term: str | None
    floor: float | None
    floor_category: str | None
    by_class: bool = False
    danger: float = 0.5
    reason: str = ""
    evidence: str = "unknown"
    low: float = 0.2
    high: float = 0.8
    head: str | None = None


def _texts(values: Iterable[Any], limit: int = MAX_TEXTS) -> list[str]:
    out: list[str] = []
    for v in values:
        if isinstance(v, str) and v.strip() and v not in out:
            out.append(v[:MAX_NAME_CHARS])
            if len(out) >= limit:
                break
    return out


def _class_row(classes: Sequence[str]) -> tuple[Category, str] | None:
    """The most specific class row of the first class that has one."""
    tax = taxonomy()
    for cls in classes:
        for anc in ifc_ancestors(cls):
            for c in tax.categories:
                if anc in c.ifc_classes:
                    return c, cls
    return None


def _class_floor(classes: Sequence[str]) -> tuple[float, str, str] | None:
    """The strictest hazard floor among the family's IFC classes: ``(floor, category, class)``."""
    best = None
    for cls in classes:
        row = _class_row([cls])
        if row and row[0].floor is not None and (best is None or row[0].floor > best[0]):
            best = (row[0].floor, row[0].id, cls)
    return best


def _code_category(code: str) -> Category | None:
    tax = taxonomy()
    for prefix, cid in tax.codes:
        if code.startswith(prefix):
            return tax.by_id(cid)
    return None


def _describe(head: Head, source: str) -> str:
    u = head.unit
    if u is None:
        what = f"{source} names only {', '.join(repr(n) for n in head.negated)}, negated"
    else:
        what = f"{source} '{u.written}'" if source != "name" else f"matched '{u.entry.term}'"
        if u.entry.expands:
            what += f" = {u.entry.expands}"
        if u.how == "fuzzy":
            what += f", read from '{u.written}'"
        elif u.how == "compound":
            what += f", in the compound '{u.written}'"
        if head.negated:
            what += f"; '{', '.join(head.negated)}' is negated, not the object"
    return what


def _interval(value: float, evidence: str) -> tuple[float, float]:
    w = taxonomy().widths.get(evidence, 0.3)
    return max(0.0, round(value - w, 4)), min(1.0, round(value + w, 4))


def _pset_rules(family: Family, category: Category | None, value: float) -> tuple[float, str | None]:
    tax = taxonomy()
    note = None
    for k, v in family.properties.items():
        prop = str(k).rsplit(".", 1)[-1]
        if prop == "IsBuiltIn" and v is True and category is not None and \
                category.id in ("seating", "table", "furniture", "trolley") and value > tax.psets["built_in_caps"]:
            value, note = tax.psets["built_in_caps"], f"{k} = true: built in, does not move"
        elif prop in ("RatedVoltage", "NominalVoltage") and isinstance(v, (int, float)) and not isinstance(v, bool) \
                and v >= tax.psets["high_voltage_v"] and value < tax.by_id("electrical").danger:
            value, note = tax.by_id("electrical").danger, f"{k} = {v:g} V: high voltage"
    return value, note


_MEMO: dict[int, tuple[Family, tuple[Any, ...], RuleMatch]] = {}
_MEMO_MAX = 4096


def _fingerprint(f: Family) -> tuple[Any, ...]:
    return (f.key, f.ifc_class, len(f.names), len(f.descriptions), len(f.properties), len(f.classes),
            len(f.object_types), len(f.predefined_types), len(f.classification))


def match_family(family: Family) -> RuleMatch:
    """The rules' verdict on ``family``, remembered for the same (unchanged) record: ``assess`` asks
    twice, once for the rating and once for the floor."""
    hit = _MEMO.get(id(family))
    if hit is not None and hit[0] is family and hit[1] == _fingerprint(family):
        return hit[2]
    m = _match_family(family)
    if len(_MEMO) >= _MEMO_MAX:
        _MEMO.clear()
    _MEMO[id(family)] = (family, _fingerprint(family), m)
    return m


def _match_family(family: Family) -> RuleMatch:
    """The rules' category, value, hazard floor, evidence and interval for one family.

    >>> from bimnav.scene import Family
    >>> m = match_family(Family("Ride-on Floor Polisher", None, 1, [], [], {}, [], []))
    >>> m.category.id, m.danger, m.floor
    ('machinery', 0.9, 0.8)
    """
    tax = taxonomy()
    classes = list(family.classes) or ([family.ifc_class] if family.ifc_class else [])
    head: Head | None = None
    source = "name"
    evidence = "exact"
    for text in _texts([family.key, *family.names]):
        r = read_text(text)
        if r.best is not None:
            head = r.best
            break
    if head is None:
        for label, texts in (("ObjectType", family.object_types),
                             ("PredefinedType", [p.replace("_", " ") for p in family.predefined_types])):
            for text in _texts(texts):
                r = read_text(text)
                if r.best is not None:
                    head, source, evidence = r.best, label, "class"
                    break
            if head is not None:
                break
    code_cat: tuple[Category, str] | None = None
    if head is None:
        for ref in _texts(family.classification):
            body = ref.split(":", 1)[1] if ":" in ref and not _CLASSIFICATION_CODE.match(ref) else ref
            m = _CLASSIFICATION_CODE.search(body)
            title = _CLASSIFICATION_CODE.sub(" ", body)
            r = read_text(title)
            if r.best is not None:
                head, source, evidence = r.best, "classification", "class"
                break
            if m and code_cat is None:
                cat = _code_category(m.group(1))
                if cat is not None:
                    code_cat = (cat, m.group(1))
    by_class = False
    floor: tuple[float, str] | None = None
    raised: list[str] = []
    if head is not None:
        category, value = head.category, head.value
        term = head.unit.entry.term if head.unit else (head.negated[0] if head.negated else None)
        what = _describe(head, source)
        if head.unit is not None and head.unit.how == "fuzzy":
            evidence = "fuzzy"
        if head.unit is not None and category.floor is not None and not head.unit.neg:
            floor = (category.floor, category.id)
        raised = list(head.raised_by)
    elif code_cat is not None:
        category, value, term, evidence, by_class = code_cat[0], code_cat[0].danger, code_cat[1], "class", True
        what = f"classification {code_cat[1]}"
    else:
        row = _class_row(classes)
        if row is not None:
            category, value, term, evidence, by_class = row[0], row[0].danger, row[1], "class", True
            what = f"IFC class {row[1]}"
        else:
            category, value, term, evidence, what = None, tax.default_danger, None, "unknown", ""
    # what is said about the family raises it (never refiles, never sets a floor)
    about = _texts([*family.descriptions, *(v for k, v in family.properties.items()
                                             if isinstance(v, str) and _NAME_LIKE_KEY.search(str(k)))])
    for text in about:
        r = read_text(text, first_clause=False)
        for c, u, _ in r.hazards:
            if c.danger > value and (c.carry or any(h.unit is u for h in r.heads)):
                value, raised = c.danger, [*raised, f"described as '{u.written}' ({c.id})"]
    value, note = _pset_rules(family, category, value)
    if note:
        raised.append(note)
    cf = _class_floor(classes)
    if cf is not None and (floor is None or cf[0] > floor[0]):
        floor = (cf[0], cf[1])
        if value < cf[0]:
            value, raised = cf[0], [*raised, f"IFC class {cf[2]} ('{cf[1]}' floor {cf[0]:g})"]
    if head is not None and source != "name":
        pass
    elif head is not None:  # the model's own PredefinedType/ObjectType may add a floor to a name
        for text in _texts([*family.object_types, *(p.replace("_", " ") for p in family.predefined_types)]):
            b = read_text(text).best
            if b is not None and b.unit is not None and b.category.floor is not None and \
                    (floor is None or b.category.floor > floor[0]):
                floor = (b.category.floor, b.category.id)
                if value < b.category.floor:
                    value, raised = b.category.floor, [*raised, f"type '{text}' ({b.category.id})"]
    if category is None:
        reason = tax.default_reason
    else:
        reason = f"{category.reason.rstrip('.')} (rule '{category.id}', {what})"
        if raised:
            reason += f"; raised to {value:g} by {', '.join(raised)}"
        reason += "."
    low, high = _interval(value, evidence)
    return RuleMatch(category, term, floor[0] if floor else None, floor[1] if floor else None, by_class,
                     round(value, 4), reason, evidence, low, high,
                     head.unit.entry.term if head is not None and head.unit is not None else None)


def hazard_floor(family: Family) -> tuple[float, str] | None:
    """The lowest danger any backend may give ``family`` and the category that sets it, or None.

    Only the head of the name (or the family's IFC class / PredefinedType) sets a floor:

    >>> from bimnav.scene import Family
    >>> hazard_floor(Family("Angle grinder", None, 1, [], [], {}, [], []))
    (0.8, 'power_tool')
    >>> hazard_floor(Family("Forklift-free zone sign", None, 1, [], [], {}, [], [])) is None
    True
    """
    m = match_family(family)
    if m.floor is None or m.floor_category is None:  # a floor always comes with its category
        return None
    return m.floor, m.floor_category


def family_text(family: Family) -> str:
    """The folded text the lexicon reads: key, names, descriptions, name-like properties."""
    parts = [family.key, *family.names, *family.descriptions]
    parts += [v for k, v in family.properties.items() if isinstance(v, str) and _NAME_LIKE_KEY.search(str(k))]
    return fold_text(" ".join(_texts(parts, 4 * MAX_TEXTS)))


# ---------------------------------------------------------------------------- context
@dataclass(frozen=True)
class ContextRule:
    """One clause of ``--context``: the things it names and what to do with them."""

    clause: str
    action: str  # raise or set
    amount: float
    subjects: tuple[tuple[str, str | None], ...]  # (term, category)
    window: str | None


def _state_pattern(words: Sequence[str]) -> re.Pattern[str]:
    alts = sorted((re.escape(" ".join(_phrase_words(w))) for w in words), key=len, reverse=True)
    return re.compile(rf"\b(?:{'|'.join(alts)})\b")


@lru_cache(maxsize=1)
def _context_patterns() -> tuple[re.Pattern[str], re.Pattern[str], re.Pattern[str]]:
    ctx = taxonomy().context
    return (_state_pattern(ctx["ignore"]["words"]), _state_pattern(ctx["set"]["words"]),
            _state_pattern(ctx["raise"]["words"]))


def parse_context(context: str | None) -> list[ContextRule]:
    """The rules in ``context`` ("grinder in use; forklift zone active 8-12; area closed").

    A clause (split at ``; , .`` and new lines) names things and a state: a *raise* state ("in use",
    "active", "running", ...) adds 0.1, a *set* state ("closed", "no entry", "off limits", ...)
    sets 1.0; states that would lower ("not in use", "switched off", "idle") are never applied.
    Time windows ("8-12") are cited in the reason, not evaluated.

    >>> [(r.action, r.subjects[0][0]) for r in parse_context("Grinder in use; area closed")]
    [('raise', 'grinder'), ('set', 'area')]
    """
    if not context:
        return []
    ignore, set_, raise_ = _context_patterns()
    ctx = taxonomy().context
    rules: list[ContextRule] = []
    for raw in re.split(r"[;,\n]|\.(?!\d)", context[: 20 * MAX_NAME_CHARS]):
        clause = " ".join(raw.split())
        if not clause:
            continue
        window_m = _TIME_WINDOW.search(clause)
        text = " ".join(t.word for t in tokenize(clause, 4 * MAX_NAME_CHARS) if t.word != "&")
        if ignore.search(text):
            continue
        if set_.search(text):
            action, amount, state = "set", float(ctx["set"]["value"]), set_
        elif raise_.search(text):
            action, amount, state = "raise", float(ctx["raise"]["amount"]), raise_
        else:
            continue
        subject_text = state.sub(" ", text)
        subjects = tuple((u.entry.term, u.entry.category) for u in _units(tokenize(subject_text))
                         if _is_noun(u) and u.entry.category)
        if subjects:
            rules.append(ContextRule(clause, action, amount, subjects, window_m.group(0) if window_m else None))
    return rules


def apply_context(match: RuleMatch, rules: Sequence[ContextRule]) -> RuleMatch:
    """``match`` raised or set by the context rules that name its head (same word or category)."""
    value, notes = match.danger, []
    cat = match.category.id if match.category else None
    for rule in rules:
        hit = any(term == match.head or (c is not None and c == cat) for term, c in rule.subjects)
        if not hit:
            continue
        new = rule.amount if rule.action == "set" else min(1.0, value + rule.amount)
        if new > value:
            when = f" (window {rule.window}, not evaluated)" if rule.window else ""
            notes.append(f"context '{rule.clause}'{when}: {'set' if rule.action == 'set' else 'raised'} to {new:g}")
            value = new
    if not notes:
        return match
    shift = value - match.danger
    reason = f"{match.reason.rstrip('.')}; {'; '.join(notes)}."
    return RuleMatch(match.category, match.term, match.floor, match.floor_category, match.by_class, round(value, 4),
                     reason, match.evidence, min(1.0, round(match.low + shift, 4)), min(1.0, round(match.high + shift, 4)),
                     match.head)


def rate_by_rules(family: Family, context: str | None = None) -> Rating:
    """The rules' rating of one family (never a silent zero: unknown families get the default)."""
    m = match_family(family)
    if context:
        m = apply_context(m, parse_context(context))
    return Rating(danger=m.danger, reason=m.reason, low=m.low, high=m.high, evidence=m.evidence)


class RulesAssessor:
    """The offline default backend; deterministic, no model, not cached (it is instant)."""

    name = "rules"
    source = "rules"
    model: str | None = None
    cacheable = False

    def __init__(self, **_: Any) -> None:
        """The rules take no options (those meant for other backends are ignored)."""

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]:
        rules = parse_context(context)
        out: dict[str, Rating] = {}
        used: set[str] = set()
        for f in families:
            m = match_family(f)
            if rules:
                after = apply_context(m, rules)
                if after is not m:
                    used.update(r.clause for r in rules if r.clause in after.reason)
                m = after
            out[f.key] = Rating(danger=m.danger, reason=m.reason, low=m.low, high=m.high, evidence=m.evidence)
        unused = [r.clause for r in rules if r.clause not in used]
        if unused and families:
            warnings.warn(f"context {', '.join(repr(c) for c in unused)} named no family the rules could raise",
                          AssessorWarning, stacklevel=2)
        return out
