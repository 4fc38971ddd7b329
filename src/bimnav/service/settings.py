"""The service's own settings (limits, models folder) and its bearer tokens."""

from __future__ import annotations

import ipaddress
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from pydantic import Field

from .._settings import Settings
from ..errors import InputError

TOKEN_ENV = "BIMNAV_TOKEN"
MIN_TOKEN_LENGTH = 16
SCOPES = ("read", "write")


class ServiceSettings(Settings):
    """Where the models are, and every limit of the service (each answered with a 4xx/503, never a hang).

    Examples
    --------
    >>> ServiceSettings(models_dir=".").max_body_bytes
    1000000
    """

    models_dir: Path = Field(description="folder the models are served from (by file name)")
    max_body_bytes: int = Field(1_000_000, ge=1024, le=1 << 30, description="largest request body, bytes (413 above)")
    max_cells: int = Field(16_000_000, ge=1, le=60_000_000, description="largest floor plan a request may build, cells (413 above)")
    plan_time_budget_s: float = Field(10.0, gt=0, le=3600, description="search time budget per planner and request, s")
    request_timeout_s: float = Field(60.0, gt=0, le=7200, description="longest a plan may take before a 503 (the search stops at its budget)")
    max_plans_per_model: int = Field(4, ge=1, le=1024, description="plans running at once per model (503 above)")
    plan_threads: int = Field(4, ge=1, le=256, description="worker threads for planning and loading")
    max_changes: int = Field(1000, ge=1, le=100_000, description="changes per request")
    max_live_maps: int = Field(8, ge=1, le=256, description="prepared floors kept per model (per storey, robot and danger setting)")


@dataclass(frozen=True)
class Token:
    secret: bytes
    scope: str


def read_tokens(path: str | Path | None, env: dict[str, str] | None = None) -> list[Token]:
    """Tokens from a file (``TOKEN read|write`` per line, ``#`` comments) and ``$BIMNAV_TOKEN`` (write).

    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "tokens"
    >>> _ = p.write_text("# robots\\nr0b0t-read-token-123 read\\n")
    >>> [t.scope for t in read_tokens(p, env={})]
    ['read']
    """
    environ: Mapping[str, str] = os.environ if env is None else env
    tokens: list[Token] = []
    if path is not None:
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read the tokens file {p}: {getattr(exc, 'strerror', None) or exc}") from None
        for n, line in enumerate(text.splitlines(), 1):
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            parts = line.split()
            if len(parts) != 2 or parts[1] not in SCOPES:
                raise InputError(f"{p}:{n}: expected 'TOKEN read' or 'TOKEN write'")
            tokens.append(Token(_checked(parts[0], f"{p}:{n}"), parts[1]))
    value = environ.get(TOKEN_ENV)
    if value:
        tokens.append(Token(_checked(value.strip(), TOKEN_ENV), "write"))
    return tokens


def _checked(token: str, where: str) -> bytes:
    if len(token) < MIN_TOKEN_LENGTH or not re.fullmatch(r"[\x21-\x7e]+", token):
        raise InputError(f"{where}: a token must be at least {MIN_TOKEN_LENGTH} printable characters without spaces")
    return token.encode("ascii")


def is_loopback(host: str) -> bool:
    """Whether ``host`` only accepts connections from this machine.

    >>> is_loopback("127.0.0.1"), is_loopback("::1"), is_loopback("0.0.0.0"), is_loopback("localhost")
    (True, True, False, True)
    """
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False
