"""Danger assessment: a coefficient in [0, 1] and a reason for every object family.

>>> from bimnav.scene import Family
>>> from bimnav.semantics import assess, danger_table
>>> print(danger_table(assess([Family("Grinder", None, 1, [], [], {}, [], [])])))
Object evaluation and danger coefficients
  Grinder (x1)  0.90 [0.85-0.95]  Power tool with a cutting, abrasive or rotating part: laceration and entanglement (rule 'power_tool', matched 'grinder').  [rules]

Backends: ``rules`` (offline default; reads the whole name in en/de/fr/es/it, see
:mod:`bimnav.semantics.rules`), ``openai`` (any OpenAI-compatible endpoint), ``llamacpp``
(a local GGUF file) and ``manual`` (a YAML/JSON file). See docs/danger.md.
"""

from __future__ import annotations

from typing import Any

from bimnav.semantics.base import (
    Assessor,
    AssessorWarning,
    Danger,
    Rating,
    assessor_names,
    create_assessor,
    register_assessor,
)
from bimnav.semantics.manual import ManualAssessor, load_manual
from bimnav.semantics.normalize import normalize_scales
from bimnav.semantics.parse import ParsedAnswer, parse_answer
from bimnav.semantics.pipeline import assess, danger_table
from bimnav.semantics.rules import RulesAssessor, hazard_floor, match_family, rate_by_rules


def _openai(**options: Any) -> Assessor:
    from bimnav.semantics.openai_backend import OpenAIAssessor

    return OpenAIAssessor(**options)


def _llamacpp(**options: Any) -> Assessor:
    from bimnav.semantics.llamacpp_backend import LlamaCppAssessor

    return LlamaCppAssessor(**options)


register_assessor("rules", RulesAssessor)
register_assessor("openai", _openai)
register_assessor("llamacpp", _llamacpp)
register_assessor("manual", ManualAssessor)

ASSESSORS = assessor_names()

__all__ = [
    "ASSESSORS", "Assessor", "AssessorWarning", "Danger", "ParsedAnswer", "Rating", "assess", "assessor_names",
    "create_assessor", "danger_table", "hazard_floor", "load_manual", "match_family", "normalize_scales",
    "parse_answer", "rate_by_rules", "register_assessor",
]
