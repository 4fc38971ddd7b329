"""Bearer tokens with read and write scopes, compared in constant time."""

from __future__ import annotations

import hmac
from collections.abc import Sequence

from .settings import Token


class AuthError(Exception):
    """401 (no or unknown token) or 403 (a read token on a write endpoint)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status, self.message = status, message


def check(header: str | None, tokens: Sequence[Token] | None, scope: str) -> None:
    """Raise :class:`AuthError` unless ``header`` (``Authorization``) carries a token with ``scope``.

    ``tokens=None`` turns authentication off (``--no-auth`` on loopback). Every configured
    token is compared, with :func:`hmac.compare_digest`, so the time taken says nothing about
    which or how much of a token matched.
    """
    if tokens is None:
        return
    if not header:
        raise AuthError(401, "missing bearer token (send 'Authorization: Bearer TOKEN')")
    kind, _, value = header.partition(" ")
    if kind.lower() != "bearer" or not value.strip():
        raise AuthError(401, "malformed Authorization header (send 'Authorization: Bearer TOKEN')")
    given = value.strip().encode("utf-8", "replace")
    found = None
    for t in tokens:
        if hmac.compare_digest(given, t.secret) and found is None:
            found = t
    if found is None:
        raise AuthError(401, "invalid bearer token")
    if scope == "write" and found.scope != "write":
        raise AuthError(403, "this token may only read (changes need a write token)")
