"""A persistent on-disk cache of model answers, one small JSON file per (backend, model, prompt, family).

The folder is ``$BIMNAV_CACHE_DIR/assess`` when that variable is set, else the platform's user
cache folder (``platformdirs.user_cache_dir("bimnav")/assess``). Writes are atomic (temporary file
then ``os.replace``) and serialised with a file lock, so parallel runs never see half a file.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout

from bimnav._cache import cache_folder, write_atomic
from bimnav.semantics.base import Rating


def cache_dir() -> Path:
    """The folder answers are cached in (not created here)."""
    return cache_folder("assess")


def cache_key(backend: str, model: str | None, prompt_version: str, context: str | None,
              record: dict[str, Any]) -> str:
    """A stable hex digest of everything an answer depends on.

    >>> k1 = cache_key("openai", "m", "1", None, {"family": "Chair"})
    >>> k1 == cache_key("openai", "m", "1", "", {"family": "Chair"}), len(k1)
    (True, 64)
    """
    payload = json.dumps(
        {"backend": backend, "model": model, "prompt": prompt_version, "context": context or "",
         "family": record},
        sort_keys=True, ensure_ascii=False, default=str,
    )
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()


class AnswerCache:
    """Get and put :class:`Rating` objects by key; a broken or unwritable cache is never fatal."""

    def __init__(self, folder: Path | None = None, lock_timeout_s: float = 30.0) -> None:
        self.folder = folder if folder is not None else cache_dir()
        self.lock_timeout_s = lock_timeout_s

    def _path(self, key: str) -> Path:
        return self.folder / key[:2] / f"{key}.json"

    def get(self, key: str) -> Rating | None:
        """The cached rating for ``key``, or None when absent or unreadable."""
        try:
            data = json.loads(self._path(key).read_text("utf-8"))
            return Rating(danger=float(data["danger"]), reason=str(data["reason"]), raw=data.get("raw"))
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def put(self, key: str, rating: Rating) -> bool:
        """Store ``rating`` under ``key``; returns False (and stores nothing) when the folder is unusable."""
        path = self._path(key)
        body = json.dumps({"danger": rating.danger, "reason": rating.reason, "raw": rating.raw},
                          ensure_ascii=False).encode("utf-8")
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            with FileLock(str(self.folder / ".lock"), timeout=self.lock_timeout_s):
                return write_atomic(path, lambda fh: fh.write(body))
        except (OSError, Timeout):
            return False
