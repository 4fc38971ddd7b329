"""The offline, deterministic assessor: an IFC-class taxonomy plus an English/German keyword lexicon.

The table lives in ``rules.yaml`` beside this module (documented there and in docs/danger.md).
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import yaml

from bimnav.scene import Family
from bimnav.semantics.base import Rating

_UMLAUTS = str.maketrans({"ä": "ae", "ö": "oe", "ü": "ue", "ß": "ss", "Ä": "Ae", "Ö": "Oe", "Ü": "Ue"})
# property keys whose string values describe what the object is (not e.g. a fire rating)
_NAME_LIKE_KEY = re.compile(r"name|type|description|category|family|reference|label", re.I)


@dataclass(frozen=True)
class Category:
    """One row of the taxonomy."""

    id: str
    group: str
    danger: float
    reason: str
    floor: float | None
    patterns: tuple[tuple[str, re.Pattern[str]], ...]
    exclude: tuple[str, ...]
    ifc_classes: frozenset[str]


@dataclass(frozen=True)
class RuleMatch:
    """The category a family falls into and what matched (``term`` is a keyword or an IFC class)."""

    category: Category | None
    term: str | None
    floor: float | None
    floor_category: str | None
    by_class: bool = False

    @property
    def danger(self) -> float:
        return self.category.danger if self.category else taxonomy().default_danger

    @property
    def reason(self) -> str:
        if self.category is None:
            return taxonomy().default_reason
        what = f"IFC class {self.term}" if self.by_class else f"matched '{self.term}'"
        return f"{self.category.reason.rstrip('.')} (rule '{self.category.id}', {what})."


@dataclass(frozen=True)
class Taxonomy:
    """The loaded rules table."""

    categories: tuple[Category, ...]
    default_danger: float
    default_reason: str

    def by_id(self, category_id: str) -> Category:
        return next(c for c in self.categories if c.id == category_id)


def fold_text(text: str) -> str:
    """Lower-case words of ``text``: umlauts folded, accents dropped, CamelCase and separators split.

    >>> fold_text("M_Chair-Breuer")
    'm chair breuer'
    >>> fold_text("Heizkörper/FireExtinguisher")
    'heizkoerper fire extinguisher'
    """
    text = text.translate(_UMLAUTS)
    text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    text = re.sub(r"(?<=[a-z])(?=[A-Z])", " ", text)
    text = re.sub(r"[^A-Za-z0-9]+", " ", text)
    return " ".join(text.lower().split())


def _keyword_pattern(keyword: str) -> re.Pattern[str]:
    """A whole-word regex for one lexicon term; ``*`` is any run of letters, plain words allow a plural."""
    words = fold_text(keyword.replace("*", " STAR ")).split()
    parts = []
    for w in words:
        parts.append(r"[a-z0-9]*" if w == "star" else re.escape(w))
    body = ""
    for i, p in enumerate(parts):
        wildcard = p == r"[a-z0-9]*"
        prev_wildcard = i > 0 and parts[i - 1] == r"[a-z0-9]*"
        body += ("" if (i == 0 or wildcard or prev_wildcard) else r"\s+") + p
    plural = "" if keyword.endswith("*") else r"(?:s|es)?"
    return re.compile(rf"\b{body}{plural}\b")


def _load_taxonomy(text: str) -> Taxonomy:
    data = yaml.safe_load(text)
    cats = []
    for row in data["categories"]:
        keywords = [str(k) for k in row.get("keywords", [])]
        cats.append(Category(
            id=row["id"],
            group=row["group"],
            danger=float(row["danger"]),
            reason=str(row["reason"]),
            floor=float(row["floor"]) if row.get("floor") is not None else None,
            patterns=tuple((k, _keyword_pattern(k)) for k in keywords),
            exclude=tuple(fold_text(e) for e in row.get("exclude", [])),
            ifc_classes=frozenset(row.get("ifc_classes", [])),
        ))
    return Taxonomy(tuple(cats), float(data["default"]["danger"]), str(data["default"]["reason"]))


@lru_cache(maxsize=1)
def taxonomy() -> Taxonomy:
    """The packaged rules table (``bimnav/semantics/rules.yaml``)."""
    return _load_taxonomy(resources.files("bimnav.semantics").joinpath("rules.yaml").read_text("utf-8"))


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
        chain = []
        while decl is not None:
            chain.append(decl.name())
            decl = decl.supertype()
        return tuple(chain)
    return (ifc_class,)


def family_text(family: Family) -> str:
    """The folded text the lexicon is matched against: key, names, descriptions, name-like properties."""
    return fold_text(" ".join([_primary_text(family), _secondary_text(family)]))


def _primary_text(family: Family) -> str:
    """What the family *is called*: its key and its objects' names."""
    return fold_text(" ".join([family.key, *family.names]))


def _secondary_text(family: Family) -> str:
    """What is said *about* it: descriptions and name-like property values.

    These often mention other things (a wall described as "between Lab 102 and Storage 104"), so
    they may raise a family to a hazard but never file it under furniture or structure.
    """
    parts: list[str] = list(family.descriptions)
    for k, v in family.properties.items():
        if isinstance(v, str) and _NAME_LIKE_KEY.search(str(k)):
            parts.append(v)
    return fold_text(" ".join(parts))


def _keyword_hit(category: Category, text: str) -> str | None:
    for phrase in category.exclude:
        text = re.sub(rf"\b{re.escape(phrase)}\b", " ", text)
    for term, pattern in category.patterns:
        if pattern.search(text):
            return term
    return None


def _class_category(ifc_class: str | None, tax: Taxonomy) -> Category | None:
    if not ifc_class:
        return None
    for cls in ifc_ancestors(ifc_class):
        for c in tax.categories:
            if cls in c.ifc_classes:
                return c
    return None


def match_family(family: Family) -> RuleMatch:
    """The most dangerous category the family's text or IFC class matches, and its hazard floor.

    Adding words to a family can only add matches, so it can raise a rating but never lower it.
    """
    tax = taxonomy()
    primary, secondary = _primary_text(family), _secondary_text(family)
    hits: list[tuple[Category, str, bool]] = []
    for c in tax.categories:
        term = _keyword_hit(c, primary)
        if term is None and c.group == "hazard":
            term = _keyword_hit(c, secondary)
        if term is not None:
            hits.append((c, term, False))
    by_class = _class_category(family.ifc_class, tax)
    if by_class is not None:
        hits.append((by_class, family.ifc_class or "", True))
    if not hits:
        return RuleMatch(None, None, None, None)
    # highest danger wins; ties keep table order (first listed = more specific), keywords before class
    best, term, is_class = max(hits, key=lambda h: h[0].danger)
    floors = [(c.floor, c.id) for c, _, _ in hits if c.floor is not None]
    floor, floor_cat = max(floors, key=lambda f: f[0]) if floors else (None, None)
    return RuleMatch(best, term, floor, floor_cat, is_class)


def hazard_floor(family: Family) -> tuple[float, str] | None:
    """The lowest danger any backend may give ``family`` and the category that sets it, or None.

    >>> from bimnav.scene import Family
    >>> hazard_floor(Family("Angle grinder", None, 1, [], [], {}, [], []))
    (0.8, 'power_tool')
    """
    m = match_family(family)
    return (m.floor, m.floor_category) if m.floor is not None else None


def rate_by_rules(family: Family) -> Rating:
    """The rules' rating of one family (never a silent zero: unknown families get the default)."""
    m = match_family(family)
    return Rating(danger=m.danger, reason=m.reason)


class RulesAssessor:
    """The offline default backend; deterministic, no model, not cached (it is instant)."""

    name = "rules"
    source = "rules"
    model: str | None = None
    cacheable = False

    def __init__(self, **_: Any) -> None:
        """The rules take no options (those meant for other backends are ignored)."""

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]:
        return {f.key: rate_by_rules(f) for f in families}
