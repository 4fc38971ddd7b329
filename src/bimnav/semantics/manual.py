"""Danger coefficients written by hand in a YAML or JSON file, as a backend or as overrides.

Three forms are accepted::

    Chair: 0.7                          # family: danger
    Grinder: {danger: 0.9, reason: Spinning disc., keep_out_m: 1.5}   # and a keep-out margin, m
    - {family: Forklift, danger: 1.0, reason: Busy aisle.}   # a list of records

Family names match exactly first, then ignoring case, spaces and punctuation.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bimnav.errors import InputError
from bimnav.scene import Family
from bimnav.semantics.base import AssessorWarning, Rating
from bimnav.semantics.rules import fold_text


def _value(family: str, value: Any, path: Path) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"Manual danger for family {family!r} in {path.name} is not a number: {value!r}.",
                         hint="write a number between 0 and 1")
    x = float(value)
    if math.isnan(x) or not 0.0 <= x <= 1.0:
        raise InputError(f"Manual danger for family {family!r} in {path.name} is {value!r}, outside [0, 1].",
                         hint="write a number between 0 and 1")
    return x


def _entry(family: Any, spec: Any, path: Path) -> tuple[str, Rating]:
    name = str(family)
    reason = None
    if isinstance(spec, dict):
        if "danger" not in spec:
            raise InputError(f"Manual entry for family {name!r} in {path.name} has no 'danger' value.",
                             hint="write e.g. {danger: 0.7, reason: ...}")
        danger = _value(name, spec["danger"], path)
        reason = spec.get("reason")
        keep_out = spec.get("keep_out_m")
        if keep_out is not None and (isinstance(keep_out, bool) or not isinstance(keep_out, (int, float))
                                     or not 0.0 <= float(keep_out) <= 50.0):
            raise InputError(f"Manual keep_out_m for family {name!r} in {path.name} is {keep_out!r}, "
                             "not a number of metres in [0, 50].", hint="write e.g. {danger: 0.9, keep_out_m: 1.0}")
    else:
        danger = _value(name, spec, path)
        keep_out = None
    text = str(reason).strip() if reason else f"Set by hand in {path.name}."
    return name, Rating(danger=danger, reason=text, keep_out_m=None if keep_out is None else float(keep_out))


def load_manual(path: str | Path) -> dict[str, Rating]:
    """Read a manual danger file into ``{family name: Rating}``.

    Raises
    ------
    InputError
        When the file is missing, not YAML/JSON, of another shape, or a value is not a number
        in [0, 1] (the message names the family).
    """
    from .._readers import parse_json, parse_yaml, read_text

    path = Path(path)
    text = read_text(path, "the manual danger file")
    what = f"the manual danger file {path.name}"
    data = parse_json(text, what) if path.suffix.lower() == ".json" else parse_yaml(text, what)
    entries: dict[str, Rating] = {}
    if isinstance(data, dict):
        for family, spec in data.items():
            name, rating = _entry(family, spec, path)
            entries[name] = rating
    elif isinstance(data, list):
        for i, rec in enumerate(data):
            if not isinstance(rec, dict) or "family" not in rec:
                raise InputError(f"Item {i + 1} of the manual danger file {path.name} has no 'family'.",
                                 hint="write e.g. - {family: Chair, danger: 0.5}")
            name, rating = _entry(rec["family"], rec, path)
            entries[name] = rating
    else:
        raise InputError(f"The manual danger file {path.name} holds no family ratings.",
                         hint="write a mapping 'family: danger' or a list of {family, danger, reason}")
    return entries


def match_manual(entries: dict[str, Rating], families: Sequence[Family], path: str | Path) -> dict[str, Rating]:
    """The entries that name one of ``families``, keyed by family key; warns about the others."""
    by_key = {f.key: f.key for f in families}
    by_fold: dict[str, str] = {}
    for f in families:
        by_fold.setdefault(fold_text(f.key), f.key)
    out: dict[str, Rating] = {}
    unmatched = []
    for name, rating in entries.items():
        key = by_key.get(name) or by_fold.get(fold_text(name))
        if key is None:
            unmatched.append(name)
        else:
            out.setdefault(key, rating)
    if unmatched:
        warnings.warn(f"{Path(path).name}: {len(unmatched)} manual entr{'y' if len(unmatched) == 1 else 'ies'} "
                      f"match no family in the model: {', '.join(map(repr, unmatched[:5]))}",
                      AssessorWarning, stacklevel=3)
    return out


class ManualAssessor:
    """The ``manual`` backend: ratings from a file; families it does not name are filled by the rules."""

    name = "manual"
    source = "manual"
    model: str | None = None
    cacheable = False

    def __init__(self, manual_file: str | Path | None = None, **_: Any) -> None:
        if manual_file is None:
            raise InputError("The manual assessor needs a danger file.",
                             hint="pass manual_file=PATH (CLI: --manual-file PATH)")
        self.path = Path(manual_file)
        self.entries = load_manual(self.path)

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]:
        return match_manual(self.entries, families, self.path)
