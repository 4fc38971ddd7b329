"""The danger record every assessor produces, the assessor protocol and the assessor registry."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from pydantic import BaseModel, Field

from bimnav.errors import AssessorError
from bimnav.scene import Family


class AssessorWarning(UserWarning):
    """A backend failed or answered badly and the rules stood in (the source says so), or a hand-set
    value went below a hazard floor."""


class Danger(BaseModel):
    """The danger coefficient of one family, with its reason and where it came from.

    ``danger`` is the value the potential field uses as the family's scale. With
    ``normalize="paper"`` it is the scaled value and ``rating`` keeps the assessed one;
    otherwise both are equal.
    """

    family: str
    ifc_class: str | None = None
    count: int = 0
    danger: float = Field(ge=0.0, le=1.0)
    reason: str
    source: str
    model: str | None = None
    cached: bool = False
    raw: str | None = None
    floor_applied: bool = False
    rating: float | None = Field(default=None, ge=0.0, le=1.0)
    low: float | None = Field(default=None, ge=0.0, le=1.0, description="lower end of the credible interval")
    high: float | None = Field(default=None, ge=0.0, le=1.0, description="upper end of the credible interval")
    evidence: str | None = Field(default=None, description="how the value was found: exact, fuzzy, class, unknown, "
                                                            "llm, fused, manual, model")
    samples: int = 0
    keep_out_m: float | None = Field(default=None, ge=0.0, le=50.0, description="keep-out margin set for the family "
                                                                          "(manual danger file), m")
    agreement: float | None = Field(default=None, ge=0.0, le=1.0, description="how much the LLM samples agree")

    def as_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (family, ifc_class, count, danger, reason, source, ...).

        >>> Danger(family="Chair", danger=0.5, reason="Movable.", source="rules").as_dict()["danger"]
        0.5
        """
        return self.model_dump()


@dataclass(frozen=True)
class Rating:
    """One backend answer for one family, before floors, overrides and normalisation."""

    danger: float
    reason: str
    raw: str | None = None
    low: float | None = None  # credible interval of the rating, when the backend knows one
    high: float | None = None
    evidence: str | None = None  # exact, fuzzy, class, unknown (rules); llm; manual
    keep_out_m: float | None = None  # a keep-out margin the backend sets for the family (manual file)


@runtime_checkable
class Assessor(Protocol):
    """What a backend provides.

    ``source`` is the label written into :attr:`Danger.source` (``"openai:<model>"``), ``model``
    the model name (None for rules), ``cacheable`` whether answers go to the disk cache.
    ``rate`` returns ratings for the families it could rate, keyed by family key; families it
    leaves out are filled from the rules. It raises :class:`AssessorError` when it cannot answer
    at all.
    """

    name: str
    cacheable: bool

    @property
    def source(self) -> str: ...

    @property
    def model(self) -> str | None: ...

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]: ...


AssessorFactory = Callable[..., Assessor]
_REGISTRY: dict[str, AssessorFactory] = {}


def register_assessor(name: str, factory: AssessorFactory) -> None:
    """Make ``factory(**options)`` available as ``assess(..., assessor=name)``."""
    _REGISTRY[name] = factory


def assessor_names() -> tuple[str, ...]:
    """The registered assessor names, in registration order."""
    return tuple(_REGISTRY)


def create_assessor(name: str, **options: Any) -> Assessor:
    """Build the assessor ``name`` with backend ``options``.

    Raises
    ------
    AssessorError
        When ``name`` is not a registered assessor.
    """
    try:
        factory = _REGISTRY[name]
    except KeyError:
        raise AssessorError(f"Unknown assessor {name!r}.",
                            hint=f"use one of: {', '.join(_REGISTRY)}") from None
    return factory(**options)
