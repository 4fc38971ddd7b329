"""Danger ratings from any OpenAI-compatible chat endpoint (OpenAI, Ollama, vLLM, LM Studio, llama.cpp).

Configuration, first found wins: the option, then the environment —

``base_url``  ``OPENAI_BASE_URL`` (default: api.openai.com)
``api_key``   ``OPENAI_API_KEY`` (a local/other endpoint needs none: a placeholder is sent)
``model``     ``BIMNAV_LLM_MODEL`` (default: the first model the endpoint lists; ``gpt-4o-mini``
              on api.openai.com)

Requests use temperature 0 and a fixed seed (``rate(..., sample=i)``: the sampling temperature
and seed ``seed + 1 + i``). Structured output is tried in three steps, keeping the first one the
server accepts: ``response_format`` ``json_schema`` (OpenAI, vLLM, Ollama), then ``json_object``
with a ``schema`` (llama-cpp-python's server, which answers HTTP 500 to the first), then plain
text parsed like the paper did. The schema is keyed by family ids, never names (see
:mod:`bimnav.semantics.prompt`).

Robustness on real servers:

- **Context.** The context length is ``context_length`` when given (``--llm-context``), else
  what the server tells (llama.cpp's ``/props``; ``/v1/models`` metadata: ``n_ctx``,
  ``max_model_len``, ``context_length``), else 128 000 on api.openai.com and
  :data:`DEFAULT_CONTEXT` (2048, llama.cpp's default) elsewhere. Families are packed into
  chunks whose estimated prompt plus answer budget fits in 90 % of it (at most ``chunk_size``
  a chunk); a server that still answers "context exceeded" gets the chunk split in halves.
- **Deadline.** ``timeout_s`` bounds each request as a whole — connect, send, every byte of
  the answer — by a watchdog, so a server trickling one byte a second cannot hold it longer.
  A request that timed out is never sent again (the server may still be working on it), and
  no further requests go to that server in the run.
- **Errors.** Connection refused and HTTP 408/409/429/502/503/504 are retried ``retries``
  times with backoff; everything else, including a body that is not JSON, ``choices`` of the
  wrong type or a garbage ``/models`` list, is an :class:`AssessorError` naming the endpoint
  and quoting one line of the server's error text (the pipeline then warns and uses the rules).
- **Validation.** An answer above 1, below 0, NaN, or with an empty or meaningless reason is
  invalid: those families are asked once more, then left to the rules (``problems`` says why).
"""

from __future__ import annotations

import json
import logging
import math
import os
import re
import threading
import time
from collections.abc import Sequence
from typing import Any
from urllib.parse import urlparse

from bimnav.errors import AssessorError
from bimnav.scene import Family
from bimnav.semantics.base import Rating
from bimnav.semantics.parse import read_answer
from bimnav.semantics.prompt import (
    MAX_REASON_CHARS,
    SYSTEM_PROMPT,
    answer_schema,
    build_messages,
    estimate_tokens,
    family_ids,
    family_records,
)

log = logging.getLogger(__name__)

OPENAI_DEFAULT_MODEL = "gpt-4o-mini"
OPENAI_URL = "https://api.openai.com/v1"
PLACEHOLDER_KEY = "sk-no-key-required"
FORMATS = ("json_schema", "json_object", "text")
DEFAULT_CONTEXT = 2048  # llama.cpp's (and llama-cpp-python's) default n_ctx: assumed when the server does not say
OPENAI_CONTEXT = 128_000
DEFAULT_CHUNK_SIZE = 25
CONTEXT_USE = 0.9  # share of the context a chunk's prompt + answer budget may fill
SAMPLE_TEMPERATURE = 0.8
MAX_BODY_BYTES = 8 * 1024 * 1024  # a longer answer is not an answer
PROBE_TIMEOUT_S = 5.0  # for /props and /models metadata
# statuses with which servers reject a response_format they do not support
_FORMAT_REJECTED = {400, 404, 415, 422, 500, 501}
_TRANSIENT = {408, 409, 429, 502, 503, 504}
_CONTEXT_ERROR = re.compile(r"context|n_ctx|too many tokens|maximum.*tokens|tokens.*exceed|prompt is too long",
                            re.IGNORECASE)


def is_official_openai(base_url: str | None) -> bool:
    """Whether ``base_url`` is OpenAI's own API (None means the client default, which is)."""
    if base_url is None:
        return True
    try:
        host = urlparse(base_url).hostname or ""
    except ValueError:
        return False
    return host == "api.openai.com" or host.endswith(".api.openai.com")


def chunked(items: Sequence[Family], size: int) -> list[Sequence[Family]]:
    """``items`` in consecutive runs of at most ``size``."""
    return [items[i:i + size] for i in range(0, len(items), max(1, size))]


def max_tokens_for(n_families: int) -> int:
    """An answer budget: about 90 tokens per family plus the JSON envelope."""
    return 120 + 90 * n_families


def one_line(text: Any, n: int = 200) -> str:
    """``text`` on one line, cut to ``n`` characters (server error texts are untrusted and long).

    >>> one_line("Requested tokens (2600)\\nexceed context window of 2048")
    'Requested tokens (2600) exceed context window of 2048'
    """
    s = " ".join("".join(ch if ch.isprintable() else " " for ch in str(text)).split())
    return s if len(s) <= n else s[: n - 1] + "…"


def server_error_text(raw: bytes) -> str:
    """The error message of an error body (``{"error": {"message": ...}}``, ``{"detail": ...}``, text)."""
    try:
        data = json.loads(raw)
    except (ValueError, RecursionError):
        return one_line(raw.decode("utf-8", "replace"))
    if isinstance(data, dict):
        err = data.get("error", data.get("detail", data.get("message")))
        if isinstance(err, dict):
            err = err.get("message", err)
        if isinstance(err, list) and err and isinstance(err[0], dict):
            err = err[0].get("msg", err[0])
        if err is not None:
            return one_line(err)
    return one_line(data)


def context_from_metadata(props: Any = None, models: Any = None) -> int | None:
    """The context length a server reports: llama.cpp's ``/props``, else ``/v1/models`` metadata.

    >>> context_from_metadata({"default_generation_settings": {"n_ctx": 4096}})
    4096
    >>> context_from_metadata(None, {"data": [{"id": "m", "max_model_len": 32768}]})
    32768
    >>> context_from_metadata("garbage", {"data": "garbage"}) is None
    True
    """
    def number(v: Any) -> int | None:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 64:
            return None
        return int(v)

    if isinstance(props, dict):
        settings = props.get("default_generation_settings")
        for d in (settings if isinstance(settings, dict) else {}, props):
            n = number(d.get("n_ctx"))
            if n:
                return n
    data = models.get("data") if isinstance(models, dict) else None
    if isinstance(data, list):
        for m in data:
            if not isinstance(m, dict):
                continue
            meta = m.get("meta")
            if not isinstance(meta, dict):
                meta = {}
            for d, k in ((m, "n_ctx"), (meta, "n_ctx"), (m, "max_model_len"), (m, "context_length"),
                         (m, "context_window"), (m, "max_context_length"), (meta, "n_ctx_train")):
                n = number(d.get(k))
                if n:
                    return n
    return None


class _TimedOut(Exception):
    pass


class _Unreachable(Exception):
    pass


class ContextExceeded(Exception):
    """The prompt did not fit the model's context (the message says by how much, when known)."""


class ChunkedRater:
    """What the LLM backends share: ask per chunk, validate, ask invalid families once more.

    A subclass provides ``complete(messages, n, temperature=, seed=)``, ``plan_chunks(families,
    context)``, ``seed`` and ``temperature``; ``complete`` raises :class:`ContextExceeded` when
    the prompt does not fit (the chunk is then split).
    """

    seed: int
    temperature: float
    problems: dict[str, str]

    @property
    def where(self) -> str:
        """The server or model named in log messages."""
        raise NotImplementedError

    def complete(self, messages: list[dict[str, str]], n_families: int | Sequence[str], *,
                 temperature: float = 0.0, seed: int | None = None) -> str:
        """The answer text for one chunk; raises :class:`ContextExceeded` when the prompt does not fit."""
        raise NotImplementedError

    def plan_chunks(self, families: Sequence[Family], context: str | None) -> list[list[Family]]:
        """``families`` split into chunks that fit the model's context."""
        raise NotImplementedError

    def _rate_chunk(self, chunk: Sequence[Family], context: str | None, retry: bool, sample: int | None,
                    ratings: dict[str, Rating], problems: dict[str, str]) -> None:
        keys = [f.key for f in chunk]
        temperature = 0.0 if sample is None else self.temperature
        seed = self.seed if sample is None else self.seed + 1 + int(sample)
        try:
            text = self.complete(build_messages(chunk, context, retry=retry), len(chunk),
                                 temperature=temperature, seed=seed)
        except ContextExceeded as exc:
            if len(chunk) == 1:
                problems[keys[0]] = f"too long for the server's context ({exc})"
                return
            half = len(chunk) // 2
            log.info("%s: context exceeded (%s); splitting a chunk of %d", self.where, exc, len(chunk))
            self._rate_chunk(chunk[:half], context, retry, sample, ratings, problems)
            self._rate_chunk(chunk[half:], context, retry, sample, ratings, problems)
            return
        parsed = read_answer(text, keys, dict(zip(family_ids(len(chunk)), keys)))
        ratings.update(parsed.ratings)
        for k in keys:
            if k not in parsed.ratings:
                problems[k] = parsed.problems.get(k, "missing from the answer")

    def rate(self, families: Sequence[Family], context: str | None, *, sample: int | None = None) -> dict[str, Rating]:
        """Ratings for ``families``; invalid or missing answers are asked once more, then left out
        (``self.problems`` says why). ``sample`` selects a sampled answer (temperature > 0, own seed)."""
        ratings: dict[str, Rating] = {}
        problems: dict[str, str] = {}
        error: AssessorError | None = None
        pending = list(families)
        for attempt in (0, 1):
            if not pending:
                break
            try:
                for chunk in self.plan_chunks(pending, context):
                    self._rate_chunk(chunk, context, attempt == 1, sample, ratings, problems)
            except AssessorError as exc:
                error = exc
                break
            pending = [f for f in pending if f.key not in ratings]
        if error is not None and not ratings:
            raise error
        self.problems = {f.key: (problems.get(f.key) or (error.message if error else "missing from the answer"))
                         for f in families if f.key not in ratings}
        return ratings


class OpenAIAssessor(ChunkedRater):
    """The ``openai`` backend.

    Parameters
    ----------
    base_url, model, api_key
        Endpoint, model name and key (see the module docstring for the environment defaults).
    timeout_s
        Deadline of one request as a whole (connect + send + the whole answer); local CPU
        servers need 60-120 s.
    retries, backoff_s
        Attempts after a refused connection or HTTP 408/409/429/502/503/504, waiting
        ``backoff_s * 2**i``. Timeouts are never retried.
    chunk_size
        Most families per request (default 25); fewer when the context is short.
    context_length
        The server's context in tokens (default: asked from the server, see the module docstring).
    seed
        Sent with every request for reproducible sampling.
    temperature
        Of ``rate(..., sample=i)`` requests (plain requests use 0).
    """

    name = "openai"
    cacheable = True
    samples_supported = True

    def __init__(self, base_url: str | None = None, model: str | None = None, api_key: str | None = None,
                 *, timeout_s: float = 120.0, retries: int = 2, backoff_s: float = 2.0,
                 chunk_size: int | None = None, context_length: int | None = None, seed: int = 7,
                 temperature: float = SAMPLE_TEMPERATURE, **_: Any) -> None:
        self.base_url = base_url or os.environ.get("OPENAI_BASE_URL") or None
        key = api_key or os.environ.get("OPENAI_API_KEY")
        if not key:
            if is_official_openai(self.base_url):
                raise AssessorError("The openai assessor needs an API key for api.openai.com.",
                                    hint="set OPENAI_API_KEY or pass --api-key; or point --base-url "
                                         "at a local OpenAI-compatible server")
            key = PLACEHOLDER_KEY
        self.api_key = key
        try:
            timeout_s, retries, backoff_s = float(timeout_s), int(retries), float(backoff_s)
            chunk = DEFAULT_CHUNK_SIZE if chunk_size is None else int(chunk_size)
            ctx = None if context_length is None else int(context_length)
        except (TypeError, ValueError, OverflowError):
            raise AssessorError("timeout_s, retries, backoff_s, chunk_size and context_length must be numbers.") from None
        if not (math.isfinite(timeout_s) and timeout_s > 0) or retries < 0 or chunk < 1 \
                or not (math.isfinite(backoff_s) and backoff_s >= 0) or (ctx is not None and ctx < 256):
            raise AssessorError(f"Bad LLM option: timeout_s must be a finite number > 0 (got {timeout_s!r}), "
                                "retries >= 0, chunk_size >= 1, context_length >= 256.",
                                hint="check --llm-timeout, --llm-chunk-size and --llm-context")
        self.timeout_s = timeout_s
        self.retries = retries
        self.backoff_s = backoff_s
        self.chunk_size = chunk
        self._context = ctx
        self.seed = int(seed)
        self.temperature = float(temperature)
        self._model = model or os.environ.get("BIMNAV_LLM_MODEL") or None
        self.format: str | None = None  # the structured-output form the server accepted
        self.requests = 0  # chat requests sent (for the audit trail and tests)
        self.problems: dict[str, str] = {}  # family -> why the last rate() left it to the rules
        self._dead: str | None = None  # set after a timeout: no more requests to this server

    # -- identity -----------------------------------------------------------------------------
    @property
    def where(self) -> str:
        return one_line(self.base_url or "api.openai.com", 80)

    @property
    def endpoint(self) -> str:
        """The endpoint, as the cache keys it."""
        return (self.base_url or OPENAI_URL).rstrip("/")

    @property
    def model(self) -> str:
        """The model name; asks the endpoint for its first model when none was configured."""
        if self._model is None:
            if is_official_openai(self.base_url):
                self._model = OPENAI_DEFAULT_MODEL
            else:
                data = self._get_json("/models")
                items = data.get("data") if isinstance(data, dict) else None
                ids = [m["id"] for m in items if isinstance(m, dict) and isinstance(m.get("id"), str) and m["id"]] \
                    if isinstance(items, list) else []
                if not ids:
                    raise AssessorError(f"The endpoint {self.where} lists no models (its /models answer holds "
                                        "no model ids).", hint="pass --model NAME")
                self._model = ids[0]
        return self._model

    @property
    def source(self) -> str:
        return f"openai:{self.model}"

    @property
    def cache_id(self) -> str:
        return self.model

    @property
    def context_length(self) -> int:
        """The context in tokens: the option, else what the server reports, else a safe default."""
        if self._context is None:
            if is_official_openai(self.base_url):
                self._context = OPENAI_CONTEXT
            else:
                props = models = None
                self._url("/models")  # a malformed URL is an AssessorError here, not in a probe
                root = re.sub(r"/v1/?$", "", self.endpoint)
                try:
                    props = self._probe(root + "/props")
                    if context_from_metadata(props) is None:
                        models = self._probe(self._url("/models"))
                except _TimedOut:
                    # a server that cannot answer /props in time will not answer a chat request either
                    self._dead = (f"The LLM endpoint {self.where} timed out "
                                  f"({min(self.timeout_s, PROBE_TIMEOUT_S):g} s for its /props or /models)")
                    raise AssessorError(self._dead + ".", hint="raise --llm-timeout or check the server") from None
                self._context = context_from_metadata(props, models) or DEFAULT_CONTEXT
                log.info("LLM endpoint %s: context %d tokens", self.where, self._context)
        return self._context

    # -- HTTP ---------------------------------------------------------------------------------
    def _url(self, path: str) -> str:
        import httpx

        url = self.endpoint + path
        try:
            parsed = httpx.URL(url)
            if parsed.scheme not in ("http", "https") or not parsed.host:
                raise ValueError("needs http:// or https:// and a host")
        except (httpx.InvalidURL, ValueError, TypeError) as exc:
            raise AssessorError(f"The LLM endpoint URL {self.where!r} is malformed: {one_line(exc, 80)}.",
                                hint="check --base-url (e.g. http://127.0.0.1:8080/v1)") from None
        return url

    def _send(self, method: str, url: str, body: dict[str, Any] | None, timeout_s: float) -> tuple[int, bytes]:
        """One HTTP exchange bounded by ``timeout_s`` in total (a watchdog thread; the client's own
        timeouts only bound each read, which a trickling server resets with every byte)."""
        import httpx

        deadline = time.monotonic() + timeout_s
        result: dict[str, Any] = {}
        headers = {"Authorization": f"Bearer {self.api_key}", "Accept": "application/json"}

        def work() -> None:
            try:
                timeout = httpx.Timeout(timeout_s, connect=min(timeout_s, 10.0))
                with httpx.Client(timeout=timeout) as client, \
                        client.stream(method, url, json=body, headers=headers) as resp:
                    parts, size = [], 0
                    for part in resp.iter_bytes():
                        size += len(part)
                        if size > MAX_BODY_BYTES:
                            raise AssessorError(f"The LLM endpoint {self.where} sent more than "
                                                f"{MAX_BODY_BYTES // 2**20} MB.")
                        if time.monotonic() > deadline:
                            raise _TimedOut()
                        parts.append(part)
                    result["ok"] = (resp.status_code, b"".join(parts))
            except BaseException as exc:
                result["error"] = exc

        thread = threading.Thread(target=work, name="bimnav-llm-request", daemon=True)
        thread.start()
        thread.join(max(0.0, deadline - time.monotonic()))
        if thread.is_alive() or isinstance(result.get("error"), (_TimedOut, httpx.TimeoutException)):
            if isinstance(result.get("error"), httpx.ConnectTimeout):
                raise _Unreachable("connect timeout")
            raise _TimedOut()
        exc = result.get("error")
        if exc is None:
            return result["ok"]
        if isinstance(exc, AssessorError):
            raise exc
        if isinstance(exc, httpx.ConnectError):
            raise _Unreachable(one_line(exc, 120))
        if isinstance(exc, httpx.InvalidURL):
            raise AssessorError(f"The LLM endpoint URL {self.where!r} is malformed: {one_line(exc, 80)}.",
                                hint="check --base-url (e.g. http://127.0.0.1:8080/v1)") from None
        if isinstance(exc, Exception):
            raise AssessorError(f"The LLM endpoint {self.where} broke off the answer: "
                                f"{type(exc).__name__}: {one_line(exc, 120)}.",
                                hint="see the server's log; it may have crashed") from None
        raise exc

    def _http(self, method: str, path: str, body: dict[str, Any] | None = None) -> tuple[int, bytes]:
        """A request with retries on refused connections and transient statuses."""
        if self._dead:
            raise AssessorError(self._dead)
        url = self._url(path)
        last = ""
        for attempt in range(self.retries + 1):
            try:
                status, raw = self._send(method, url, body, self.timeout_s)
            except _TimedOut:
                self._dead = (f"The LLM endpoint {self.where} timed out ({self.timeout_s:g} s for one answer); "
                              "the request was not sent again")
                raise AssessorError(self._dead + ".", hint="raise --llm-timeout, lower --llm-chunk-size or use "
                                                           "a smaller model") from None
            except _Unreachable as exc:
                last = f"could not be reached ({exc})"
            else:
                if status not in _TRANSIENT:
                    return status, raw
                last = f"kept failing with HTTP {status}: {server_error_text(raw)}"
            if attempt < self.retries:
                wait = self.backoff_s * 2 ** attempt
                log.warning("LLM endpoint %s %s; retrying in %.1f s", self.where, last, wait)
                time.sleep(wait)
        hint = "start the server or check --base-url" if last.startswith("could not") else "try again later"
        raise AssessorError(f"The LLM endpoint {self.where} {last} after {self.retries + 1} attempt(s).", hint=hint)

    def _probe(self, url: str) -> Any:
        """GET ``url`` once with a short deadline; its JSON, or None on any failure."""
        try:
            status, raw = self._send("GET", url, None, min(self.timeout_s, PROBE_TIMEOUT_S))
            return json.loads(raw) if status == 200 else None
        except (_Unreachable, AssessorError, ValueError, RecursionError):
            return None

    def _get_json(self, path: str) -> Any:
        status, raw = self._http("GET", path)
        if status in (401, 403):
            raise AssessorError(f"The endpoint {self.where} rejected the API key (HTTP {status}).",
                                hint="check OPENAI_API_KEY / --api-key")
        if status != 200:
            raise AssessorError(f"The endpoint {self.where} answered {path} with HTTP {status}: "
                                f"{server_error_text(raw)}", hint="check --base-url")
        return _json_body(raw, self.where)

    # -- requests -----------------------------------------------------------------------------
    def _response_format(self, fmt: str, n: int) -> dict[str, Any] | None:
        # maxLength is for grammar-based servers; OpenAI's strict mode may reject it
        bound = None if is_official_openai(self.base_url) else MAX_REASON_CHARS
        if fmt == "json_schema":
            return {"type": "json_schema",
                    "json_schema": {"name": "danger_assessments", "strict": True, "schema": answer_schema(n, bound)}}
        if fmt == "json_object":
            return {"type": "json_object", "schema": answer_schema(n, bound)}
        return None

    def complete(self, messages: list[dict[str, str]], n_families: int | Sequence[str], *,
                 temperature: float = 0.0, seed: int | None = None) -> str:
        """The answer text for one chunk of ``n_families``, stepping down the structured-output forms."""
        n = n_families if isinstance(n_families, int) else len(n_families)
        model = self.model
        start = FORMATS.index(self.format) if self.format else 0
        for fmt in FORMATS[start:]:
            body: dict[str, Any] = {"model": model, "messages": messages, "temperature": temperature,
                                    "seed": self.seed if seed is None else seed, "max_tokens": max_tokens_for(n)}
            rf = self._response_format(fmt, n)
            if rf is not None:
                body["response_format"] = rf
            self.requests += 1
            status, raw = self._http("POST", "/chat/completions", body)
            if status == 200:
                self.format = fmt
                return _answer_text(_json_body(raw, self.where), self.where)
            text = server_error_text(raw)
            if status in (401, 403):
                raise AssessorError(f"The endpoint {self.where} rejected the API key (HTTP {status}).",
                                    hint="check OPENAI_API_KEY / --api-key")
            if status == 400 and _CONTEXT_ERROR.search(text):
                raise ContextExceeded(text)
            if status == 404 and "model" in text.lower():
                raise AssessorError(f"The endpoint {self.where} has no model {model!r} (HTTP 404: {text}).",
                                    hint="check --model / BIMNAV_LLM_MODEL")
            if fmt != "text" and status in _FORMAT_REJECTED:
                log.info("%s rejected response_format %s (HTTP %s: %s); trying the next form",
                         self.where, fmt, status, text)
                continue
            raise AssessorError(f"The LLM endpoint {self.where} failed with HTTP {status}: {text}",
                                hint="the server's own message is quoted above")
        raise AssessorError(f"The LLM endpoint {self.where} rejected every request form.")  # pragma: no cover

    def plan_chunks(self, families: Sequence[Family], context: str | None) -> list[list[Family]]:
        """``families`` packed into chunks that fit the context (estimated) and ``chunk_size``."""
        fixed = estimate_tokens(SYSTEM_PROMPT) + estimate_tokens(json.dumps(context or "", ensure_ascii=False)) + 150
        budget = int(self.context_length * CONTEXT_USE) - fixed - max_tokens_for(0)
        chunks: list[list[Family]] = []
        used = 0
        for f, rec in zip(families, family_records(families)):
            cost = estimate_tokens(json.dumps(rec, ensure_ascii=False, indent=1)) + 10 + max_tokens_for(1) - max_tokens_for(0)
            if chunks and len(chunks[-1]) < self.chunk_size and used + cost <= budget:
                chunks[-1].append(f)
                used += cost
            else:
                chunks.append([f])
                used = cost
        return chunks


def _json_body(raw: bytes, where: str) -> Any:
    try:
        return json.loads(raw)
    except (ValueError, RecursionError):
        raise AssessorError(f"The LLM endpoint {where} sent a body that is not JSON: "
                            f"{one_line(raw[:200].decode('utf-8', 'replace'), 80)!r}.",
                            hint="is --base-url an OpenAI-compatible API (usually ending in /v1)?") from None


def _answer_text(data: Any, where: str) -> str:
    """``choices[0].message.content`` of a chat completion, checking every step of the shape."""
    choices = data.get("choices") if isinstance(data, dict) else None
    if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
        raise AssessorError(f"The LLM endpoint {where} sent a malformed chat completion "
                            f"('choices' is {type(choices).__name__}, not a list of objects).",
                            hint="is --base-url an OpenAI-compatible API?")
    message = choices[0].get("message")
    content = message.get("content") if isinstance(message, dict) else None
    if content is None:
        text = choices[0].get("text")  # legacy completion shape
        content = text if isinstance(text, str) else ""
    if not isinstance(content, str):
        raise AssessorError(f"The LLM endpoint {where} sent a malformed chat completion (content is "
                            f"{type(content).__name__}).")
    return content
