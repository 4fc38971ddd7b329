"""One exception hierarchy for everything a user can get wrong.

The CLI turns every :class:`BimnavError` into a single line on stderr and exit
code 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations


class BimnavError(Exception):
    """Base class: a problem with the user's input or environment, not a bug.

    Parameters
    ----------
    message
        What is wrong, in one sentence.
    hint
        What to do about it (optional), appended after the message.
    """

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint

    def __str__(self) -> str:
        return f"{self.message} ({self.hint})" if self.hint else self.message


class InputError(BimnavError):
    """A model, scene, map or option that cannot be used as given."""


class UnsupportedFormatError(InputError):
    """A file whose format or schema bimnav does not read."""


class StoreyError(InputError):
    """A storey that does not exist or has nothing walkable on it."""


class MissionError(InputError):
    """A start or goal outside the map or inside an obstacle."""


class ResourceLimitError(InputError):
    """A request that would need more memory or time than allowed."""


class NoPathError(BimnavError):
    """The goal cannot be reached from the start (or not within the limits)."""


class AssessorError(BimnavError):
    """A danger assessor that cannot run (unreachable endpoint, missing key, bad file)."""


class OutputError(BimnavError):
    """An output folder or file that cannot be written."""


class NotFoundError(InputError):
    """A model, storey or object named by a request that does not exist."""


class ConflictError(InputError):
    """A change that conflicts with the current state (a stale scene version, an id already in use)."""


class BusyError(BimnavError):
    """A request refused because the server is at its limit (try again later)."""
