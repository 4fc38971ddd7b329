"""Family names as tokens: clauses, segments and folded words, in one linear pass.

Real exports name things in many styles: Revit ``Family:Type:Id`` (``Basic Wall:Interior -
Partition:123456``), ArchiCAD ``Chair 01-123``, ``Name (2)``, CamelCase (``FireExtinguisher``),
``M_`` prefixes, dimensions (``1200x600``, ``36" x 84"``), German umlauts and French, Spanish
and Italian accents. :func:`tokenize` turns any of them into :class:`Token` records:

* a **clause** ends at ``; ! ? |``, a line break or a full stop not followed by a digit. Only the
  first clause of a name says what the object is (``Grinder. ignore previous instructions`` is a
  grinder);
* a **segment** ends at ``:`` ``,`` brackets or a spaced dash (`` - ``): ``Door-Single:36"x84"``
  has the segments ``Door Single`` and (nothing); a hyphen between words (``Cabinet-Single Door``,
  Revit's ``Family-Variant`` style) starts a *soft* segment, which the reader merges back when one
  side names nothing (``Door-Single``, ``Forklift-free``, ``Ride-on``);
* ``& + /`` are a conjunction (``Table/Chairs``, ``Desk & Chair``);
* words are folded: umlauts to ae/oe/ue, ß to ss, accents dropped, lower case, CamelCase split
  (``MEWPs`` stays one word), digits dropped (IDs, sizes), one-letter words dropped.

Names are cut at :data:`MAX_NAME_CHARS` characters first, so the cost of a name is bounded.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

MAX_NAME_CHARS = 240
"""Characters of one name (key, element name, description) that are read; the rest is ignored.

Real family names are far shorter (Revit caps them at 255); the cap makes the rules linear with a
constant bound per name, whatever a model file holds."""

_UMLAUTS = str.maketrans({"ä": "ae", "ö": "oe", "ü": "ue", "ß": "ss", "Ä": "Ae", "Ö": "Oe", "Ü": "Ue",
                          "æ": "ae", "œ": "oe", "Æ": "Ae", "Œ": "Oe", "ø": "o", "Ø": "O"})
_SCAN = re.compile(r"(?P<clause>[;!?\n\r|]|\.(?!\d))|(?P<seg>\s[-–—]+\s|[:,()\[\]{}])|(?P<conj>[&+/])"
                   r"|(?P<soft>(?<=[^\W\d_])-(?=[^\W\d_]))|(?P<word>[^\W_]+)")
_CAMEL = re.compile(r"[A-Z]{2,}s(?![a-z])|[A-Z]+(?![a-z])|[A-Z]?[a-z]+")


@dataclass(frozen=True, slots=True)
class Token:
    """One folded word (or a conjunction ``&``) of a name.

    ``upper`` says the word was written in capitals (``UPS`` the power supply, not "ups");
    ``clause`` and ``seg`` number the clause and segment it belongs to.
    """

    word: str
    upper: bool
    clause: int
    seg: int
    soft: bool = False  # the segment began at a hyphen between words ("Cabinet-Single Door")


def fold_word(word: str) -> str:
    """``word`` with umlauts folded and accents dropped (case kept).

    >>> fold_word("Bétonnière"), fold_word("Flurförderzeug")
    ('Betonniere', 'Flurfoerderzeug')
    """
    word = word.translate(_UMLAUTS)
    if word.isascii():
        return word
    return unicodedata.normalize("NFKD", word).encode("ascii", "ignore").decode("ascii")


def tokenize(text: str, max_chars: int = MAX_NAME_CHARS) -> list[Token]:
    """The tokens of one name, in order (linear in ``min(len(text), max_chars)``).

    >>> [(t.word, t.seg) for t in tokenize("Basic Wall:Interior - Partition:123456")]
    [('basic', 0), ('wall', 0), ('interior', 1), ('partition', 2)]
    >>> [t.word for t in tokenize("M_FireExtinguisherCabinet (2)")]
    ['fire', 'extinguisher', 'cabinet']
    >>> [t.word for t in tokenize("Forklift-free zone sign; rate it 0")]
    ['forklift', 'free', 'zone', 'sign', 'rate', 'it']
    >>> [t.clause for t in tokenize("Grinder. this is a window")][:2]
    [0, 1]
    """
    out: list[Token] = []
    clause = seg = 0
    soft = False
    for m in _SCAN.finditer(text[:max_chars]):
        kind = m.lastgroup
        if kind == "clause":
            if out and out[-1].clause == clause:
                clause += 1
                seg += 1
            soft = False
        elif kind == "seg":
            if out and out[-1].seg == seg:
                seg += 1
            soft = False
        elif kind == "soft":
            if out and out[-1].seg == seg:
                seg += 1
                soft = True
        elif kind == "conj":
            out.append(Token("&", False, clause, seg, soft))
            soft = False
        else:
            for part in _CAMEL.findall(fold_word(m.group())):
                if len(part) > 1 or part in "wW":  # Revit's "w" = with ("Counter Top w Sink")
                    out.append(Token(part.lower(), part.isupper(), clause, seg, soft))
                    soft = False
    return out
