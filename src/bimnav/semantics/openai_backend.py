"""Danger ratings from any OpenAI-compatible chat endpoint (OpenAI, Ollama, vLLM, LM Studio, llama.cpp).

Configuration, first found wins: the option, then the environment —

``base_url``  ``OPENAI_BASE_URL`` (default: api.openai.com)
``api_key``   ``OPENAI_API_KEY`` (a local/other endpoint needs none: a placeholder is sent)
``model``     ``BIMNAV_LLM_MODEL`` (default: the first model the endpoint lists; ``gpt-4o-mini``
              on api.openai.com)

Requests use temperature 0 and a fixed seed. Structured output is tried in three steps, keeping
the first one the server accepts: ``response_format`` ``json_schema`` (OpenAI, vLLM, Ollama),
then ``json_object`` with a ``schema`` (llama-cpp-python's server, which answers HTTP 500 to the
first), then plain text parsed like the paper did.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Sequence
from typing import Any
from urllib.parse import urlparse

from bimnav.errors import AssessorError
from bimnav.scene import Family
from bimnav.semantics.base import Rating
from bimnav.semantics.parse import parse_answer
from bimnav.semantics.prompt import answer_schema, build_messages

log = logging.getLogger(__name__)

OPENAI_DEFAULT_MODEL = "gpt-4o-mini"
PLACEHOLDER_KEY = "sk-no-key-required"
FORMATS = ("json_schema", "json_object", "text")
# statuses with which servers reject a response_format they do not support
_FORMAT_REJECTED = {400, 404, 415, 422, 500, 501}
_TRANSIENT = {408, 409, 429, 502, 503, 504}


def is_official_openai(base_url: str | None) -> bool:
    """Whether ``base_url`` is OpenAI's own API (None means the client default, which is)."""
    return base_url is None or (urlparse(base_url).hostname or "").endswith("api.openai.com")


def chunked(items: Sequence[Family], size: int) -> list[Sequence[Family]]:
    """``items`` in consecutive runs of at most ``size``."""
    return [items[i:i + size] for i in range(0, len(items), max(1, size))]


def max_tokens_for(n_families: int) -> int:
    """An answer budget: about 90 tokens per family plus the JSON envelope."""
    return 120 + 90 * n_families


class OpenAIAssessor:
    """The ``openai`` backend.

    Parameters
    ----------
    base_url, model, api_key
        Endpoint, model name and key (see the module docstring for the environment defaults).
    timeout_s
        Per-request timeout; local CPU servers need 60-120 s.
    retries, backoff_s
        Attempts after a connection error, timeout or 429/5xx, waiting ``backoff_s * 2**i``.
    chunk_size
        Families per request (big models are sent in several requests).
    seed
        Sent with every request for reproducible sampling.
    client
        An ``openai.OpenAI`` instance to use instead of building one.
    """

    name = "openai"
    cacheable = True

    def __init__(self, base_url: str | None = None, model: str | None = None, api_key: str | None = None,
                 *, timeout_s: float = 120.0, retries: int = 2, backoff_s: float = 2.0, chunk_size: int = 25,
                 seed: int = 7, client: Any = None, **_: Any) -> None:
        import openai

        self._openai = openai
        self.base_url = base_url or os.environ.get("OPENAI_BASE_URL") or None
        key = api_key or os.environ.get("OPENAI_API_KEY")
        if not key:
            if is_official_openai(self.base_url):
                raise AssessorError("The openai assessor needs an API key for api.openai.com.",
                                    hint="set OPENAI_API_KEY or pass --api-key; or point --base-url "
                                         "at a local OpenAI-compatible server")
            key = PLACEHOLDER_KEY
        if chunk_size < 1 or retries < 0 or timeout_s <= 0:
            raise AssessorError("chunk_size must be >= 1, retries >= 0 and timeout_s > 0.")
        self.timeout_s = float(timeout_s)
        self.retries = int(retries)
        self.backoff_s = float(backoff_s)
        self.chunk_size = int(chunk_size)
        self.seed = int(seed)
        self.client = client or openai.OpenAI(base_url=self.base_url, api_key=key,
                                              timeout=self.timeout_s, max_retries=0)
        self._model = model or os.environ.get("BIMNAV_LLM_MODEL") or None
        self.format: str | None = None  # the structured-output form the server accepted
        self.requests = 0  # chat requests sent (for the audit trail and tests)

    # -- identity -----------------------------------------------------------------------------
    @property
    def where(self) -> str:
        return self.base_url or "api.openai.com"

    @property
    def model(self) -> str:
        """The model name; asks the endpoint for its first model when none was configured."""
        if self._model is None:
            if is_official_openai(self.base_url):
                self._model = OPENAI_DEFAULT_MODEL
            else:
                page = self._call(lambda: self.client.models.list())
                ids = [m.id for m in getattr(page, "data", [])]
                if not ids:
                    raise AssessorError(f"The endpoint {self.where} lists no models.",
                                        hint="pass --model NAME")
                self._model = ids[0]
        return self._model

    @property
    def source(self) -> str:
        return f"openai:{self.model}"

    @property
    def cache_id(self) -> str:
        return self.model

    # -- requests -----------------------------------------------------------------------------
    def _call(self, fn):
        """``fn()`` with retries on transient failures; every failure ends as AssessorError."""
        openai = self._openai
        last: Exception | None = None
        for attempt in range(self.retries + 1):
            try:
                return fn()
            except openai.AuthenticationError:
                raise AssessorError(f"The endpoint {self.where} rejected the API key.",
                                    hint="check OPENAI_API_KEY / --api-key") from None
            except openai.NotFoundError as exc:
                raise AssessorError(f"The endpoint {self.where} has no model {self._model!r} "
                                    f"(HTTP 404).", hint="check --model / BIMNAV_LLM_MODEL") from exc
            except openai.APIStatusError as exc:
                if exc.status_code not in _TRANSIENT:
                    raise
                last = exc
            except (openai.APIConnectionError, openai.APITimeoutError) as exc:
                last = exc
            if attempt < self.retries:
                wait = self.backoff_s * 2 ** attempt
                log.warning("LLM endpoint %s: %s; retrying in %.1f s", self.where, type(last).__name__, wait)
                time.sleep(wait)
        if isinstance(last, openai.APIStatusError):
            kind, hint = f"kept failing with HTTP {last.status_code}", "see the server log or try again later"
        elif isinstance(last, openai.APITimeoutError):
            kind, hint = f"timed out ({self.timeout_s:g} s)", "raise --llm-timeout or use a smaller model"
        else:
            kind, hint = "could not be reached", "start the server or check --base-url"
        raise AssessorError(f"The LLM endpoint {self.where} {kind} after {self.retries + 1} attempt(s).",
                            hint=hint) from last

    def _response_format(self, fmt: str, keys: Sequence[str]) -> dict[str, Any] | None:
        if fmt == "json_schema":
            return {"type": "json_schema",
                    "json_schema": {"name": "danger_assessments", "strict": True,
                                    "schema": answer_schema(keys)}}
        if fmt == "json_object":
            return {"type": "json_object", "schema": answer_schema(keys)}
        return None

    def complete(self, messages: list[dict[str, str]], keys: Sequence[str]) -> str:
        """The answer text for one chunk, stepping down the structured-output forms as needed."""
        model = self.model
        start = FORMATS.index(self.format) if self.format else 0
        for fmt in FORMATS[start:]:
            kwargs: dict[str, Any] = dict(model=model, messages=messages, temperature=0, seed=self.seed,
                                          max_tokens=max_tokens_for(len(keys)))
            rf = self._response_format(fmt, keys)
            if rf is not None:
                kwargs["response_format"] = rf
            try:
                self.requests += 1
                resp = self._call(lambda: self.client.chat.completions.create(**kwargs))
            except self._openai.APIStatusError as exc:
                if fmt != "text" and exc.status_code in _FORMAT_REJECTED:
                    log.info("%s rejected response_format %s (HTTP %s); trying the next form",
                             self.where, fmt, exc.status_code)
                    continue
                raise AssessorError(f"The LLM endpoint {self.where} failed with HTTP {exc.status_code}.",
                                    hint="see the server log") from exc
            self.format = fmt
            choices = getattr(resp, "choices", None) or []
            content = choices[0].message.content if choices else None
            return content or ""
        raise AssessorError(f"The LLM endpoint {self.where} rejected every request form.")  # pragma: no cover

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]:
        ratings: dict[str, Rating] = {}
        errors: list[str] = []
        for chunk in chunked(families, self.chunk_size):
            keys = [f.key for f in chunk]
            text = self.complete(build_messages(chunk, context), keys)
            try:
                parsed = parse_answer(text, keys)
            except AssessorError as exc:
                errors.append(exc.message)
                continue
            if parsed.unknown:
                log.info("ignored %d assessments for unknown families", len(parsed.unknown))
            ratings.update(parsed.ratings)
        if not ratings and errors:
            raise AssessorError(errors[0])
        return ratings
