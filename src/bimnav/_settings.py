"""The base of every settings object: frozen, no unknown fields, and one error type.

A mistake in a setting raises :class:`bimnav.errors.InputError` naming the field, never
pydantic's ``ValidationError``, so the library, the CLI and the service report it alike.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import InputError


def _described(model: Any, loc: tuple[Any, ...]) -> str | None:
    """The description of the field at ``loc`` in ``model`` (following nested settings), if any."""
    desc = None
    for part in loc:
        fields = getattr(model, "model_fields", None)
        if not isinstance(part, str) or not fields or part not in fields:
            return desc
        info = fields[part]
        desc = info.description
        model = info.annotation
    return desc


def validation_message(exc: ValidationError, what: str, model: Any = None) -> InputError:
    """The first error of ``exc`` as one :class:`InputError` line naming the field.

    The field is named by its description where it has one ("robot radius") and by its
    dotted path, so a user of the CLI and of the library both recognise it.
    """
    err = exc.errors()[0]
    loc = tuple(err.get("loc", ()))
    path = ".".join(str(p) for p in loc) or "value"
    msg = str(err.get("msg", "invalid value"))
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    desc = _described(model, loc) if model is not None else None
    if desc:
        return InputError(f"invalid {desc.split(',')[0].split(':')[0]} ({what} {path}): {msg}")
    return InputError(f"invalid {what} setting {path!r}: {msg}")


class Settings(BaseModel):
    """Frozen pydantic model whose validation errors are :class:`InputError`.

    Examples
    --------
    >>> from pydantic import Field
    >>> class Knob(Settings):
    ...     level: float = Field(1.0, ge=0)
    >>> Knob(level=-1)
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: invalid Knob setting 'level': Input should be greater than or equal to 0
    >>> Knob().model_copy(update={"level": 2.0}).level
    2.0
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    def __init__(self, **data: Any) -> None:
        try:
            super().__init__(**data)
        except ValidationError as exc:
            raise validation_message(exc, type(self).__name__, type(self)) from None

    def __setattr__(self, name: str, value: Any) -> None:
        # Settings are shared (defaults, a floor's config): changing one in place would change
        # every later run that uses it, so assignment is refused like any other bad setting.
        raise InputError(f"{type(self).__name__} settings are frozen: cannot set {name!r}",
                         "make a changed copy with .model_copy(update={...})")

    def __delattr__(self, name: str) -> None:
        raise InputError(f"{type(self).__name__} settings are frozen: cannot delete {name!r}")

    @classmethod
    def checked(cls, data: Any) -> Any:
        """``model_validate`` with the same error contract as the constructor."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise validation_message(exc, cls.__name__, cls) from None
