"""A persistent on-disk cache of model answers, one small JSON file per (backend, endpoint, model,
prompt, context, family, sample).

The folder is ``$BIMNAV_CACHE_DIR/assess`` when that variable is set, else the platform's user
cache folder (``platformdirs.user_cache_dir("bimnav")/assess``). Writes are atomic (temporary file
then ``os.replace``) and serialised with a file lock, so parallel runs never see half a file.

Each entry carries :data:`FORMAT_VERSION` and a SHA-256 checksum of its payload. An entry that is
truncated, bit-flipped, of another version, or holds a value a fresh answer could not (outside
[0, 1], NaN, an empty reason) is deleted and the family asked again (and re-cached);
:meth:`AnswerCache.warn_dropped` reports them as one :class:`~bimnav.semantics.base.AssessorWarning`. ``refresh`` in :func:`bimnav.semantics.assess`
never reads the cache, only replaces.
"""

from __future__ import annotations

import hashlib
import json
import math
import warnings
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout

from bimnav._cache import cache_folder, write_atomic
from bimnav.semantics.base import AssessorWarning, Rating

FORMAT_VERSION = 2
MAX_ENTRY_BYTES = 256 * 1024


def cache_dir() -> Path:
    """The folder answers are cached in (not created here)."""
    return cache_folder("assess")


def cache_key(backend: str, model: str | None, prompt_version: str, context: str | None,
              record: dict[str, Any], endpoint: str | None = None, sample: int | None = None) -> str:
    """A stable hex digest of everything an answer depends on.

    ``endpoint`` is the server's base URL (two servers may serve different weights under one
    model name); ``sample`` the index of a sampled answer (None: the deterministic one).

    >>> k1 = cache_key("openai", "m", "1", None, {"family": "Chair"})
    >>> k1 == cache_key("openai", "m", "1", "", {"family": "Chair"}), len(k1)
    (True, 64)
    >>> k1 == cache_key("openai", "m", "1", None, {"family": "Chair"}, endpoint="http://other:8080/v1")
    False
    """
    payload = json.dumps(
        {"backend": backend, "model": model, "prompt": prompt_version, "context": context or "",
         "family": record, "endpoint": (endpoint or "").rstrip("/"), "sample": sample},
        sort_keys=True, ensure_ascii=False, default=str,
    )
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()


def _checksum(payload: dict[str, Any]) -> str:
    body = json.dumps(payload, sort_keys=True, ensure_ascii=False, allow_nan=True)
    return hashlib.sha256(body.encode("utf-8")).hexdigest()


def _entry_problem(data: Any) -> str | None:
    """Why a decoded entry is unusable, or None."""
    from bimnav.semantics.parse import reason_problem

    if not isinstance(data, dict):
        return "not a JSON object"
    if data.get("version") != FORMAT_VERSION:
        return f"format version {data.get('version')!r}, expected {FORMAT_VERSION}"
    payload = data.get("payload")
    if not isinstance(payload, dict) or data.get("checksum") != _checksum(payload):
        return "checksum mismatch"
    d = payload.get("danger")
    if isinstance(d, bool) or not isinstance(d, (int, float)) or not math.isfinite(d) or not 0.0 <= d <= 1.0:
        return f"danger {d!r} outside [0, 1]"
    if not isinstance(payload.get("reason"), str) or reason_problem(payload["reason"]) is not None:
        return "no usable reason"
    if payload.get("raw") is not None and not isinstance(payload["raw"], str):
        return "raw answer is not text"
    return None


class AnswerCache:
    """Get and put :class:`Rating` objects by key; a broken or unwritable cache is never fatal."""

    def __init__(self, folder: Path | None = None, lock_timeout_s: float = 30.0) -> None:
        self.folder = folder if folder is not None else cache_dir()
        self.lock_timeout_s = lock_timeout_s
        self.dropped: list[tuple[str, str]] = []  # (entry file, why) deleted by this instance

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def _drop(self, path: Path, why: str) -> None:
        self.dropped.append((path.name, why))
        try:
            path.unlink(missing_ok=True)
        except OSError:
            pass

    def warn_dropped(self) -> None:
        """One warning for every bad entry :meth:`get` deleted since the last call."""
        if self.dropped:
            name, why = self.dropped[0]
            more = f" and {len(self.dropped) - 1} more" if len(self.dropped) > 1 else ""
            warnings.warn(f"bad answer-cache entry {name} ({why}){more}: deleted, asked again",
                          AssessorWarning, stacklevel=3)
            self.dropped = []

    def get(self, key: str) -> Rating | None:
        """The cached rating for ``key``, or None when absent; a bad entry is warned about and deleted."""
        path = self._path(key)
        try:
            if not path.is_file():
                return None
            if path.stat().st_size > MAX_ENTRY_BYTES:
                self._drop(path, "too large")
                return None
            raw = path.read_bytes()
        except OSError:
            return None
        try:
            data = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, ValueError, RecursionError):
            self._drop(path, "not valid JSON")
            return None
        problem = _entry_problem(data)
        if problem is not None:
            self._drop(path, problem)
            return None
        p = data["payload"]
        return Rating(danger=float(p["danger"]), reason=p["reason"], raw=p.get("raw"), evidence=p.get("evidence"))

    def put(self, key: str, rating: Rating) -> bool:
        """Store ``rating`` under ``key``; returns False (and stores nothing) when the folder is unusable."""
        path = self._path(key)
        payload = {"danger": rating.danger, "reason": rating.reason, "raw": rating.raw, "evidence": rating.evidence}
        entry = {"version": FORMAT_VERSION, "checksum": _checksum(payload), "payload": payload}
        body = json.dumps(entry, ensure_ascii=False).encode("utf-8")
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            with FileLock(str(self.folder / ".lock"), timeout=self.lock_timeout_s):
                return write_atomic(path, lambda fh: fh.write(body))
        except (OSError, Timeout):
            return False
