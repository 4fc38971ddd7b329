"""Danger ratings from a local GGUF model run in-process by llama-cpp-python (``pip install 'bimnav[local]'``).

The answer is constrained to the answer schema by llama.cpp's JSON-schema grammar. The schema is
keyed by family ids and bounds each reason's length, so no family name ever reaches the grammar
(a ``"`` in a name used to crash llama.cpp) and a small model cannot ramble into truncated JSON.
Chunks are sized with the model's own tokenizer to fit ``n_ctx``; the content goes through the
same validation (and one retry of invalid answers) as the ``openai`` backend. Models under about
1B parameters rate poorly (they follow the format, not the meaning).
"""

from __future__ import annotations

import atexit
import os
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bimnav.errors import AssessorError
from bimnav.scene import Family
from bimnav.semantics.base import Rating
from bimnav.semantics.openai_backend import (
    DEFAULT_CHUNK_SIZE,
    SAMPLE_TEMPERATURE,
    ChunkedRater,
    ContextExceeded,
    max_tokens_for,
)
from bimnav.semantics.prompt import MAX_REASON_CHARS, answer_schema, build_messages

_MODELS: dict[tuple[str, int, int], Any] = {}  # loaded models, reused across calls
_LOCK = threading.Lock()


@atexit.register
def _close_models() -> None:
    """Free loaded models while the interpreter is still whole (llama.cpp's __del__ fails at shutdown)."""
    with _LOCK:
        for llm in _MODELS.values():
            close = getattr(llm, "close", None)
            if close is not None:
                close()
        _MODELS.clear()


def _load_llama(path: Path, n_ctx: int, n_threads: int, seed: int) -> Any:
    try:
        import llama_cpp
    except ImportError:
        raise AssessorError("The llamacpp assessor needs llama-cpp-python, which is not installed.",
                            hint="pip install 'bimnav[local]'") from None
    key = (str(path.resolve()), n_ctx, n_threads)
    with _LOCK:
        if key not in _MODELS:
            try:
                _MODELS[key] = llama_cpp.Llama(model_path=str(path), n_ctx=n_ctx, n_threads=n_threads,
                                               seed=seed, verbose=False)
            except (ValueError, RuntimeError) as exc:
                raise AssessorError(f"llama.cpp could not load {path.name}: {exc}.",
                                    hint="pass a GGUF model file") from None
        return _MODELS[key]


class LlamaCppAssessor(ChunkedRater):
    """The ``llamacpp`` backend.

    Parameters
    ----------
    model_path
        The GGUF file.
    n_ctx, n_threads
        Context length (default 2048, ``--llm-context``) and CPU threads (default: all cores,
        at most 4).
    chunk_size, seed, temperature
        Most families per prompt (fewer when they do not fit ``n_ctx``), the seed, and the
        temperature of sampled answers (``rate(..., sample=i)``; plain answers use 0).
    """

    name = "llamacpp"
    cacheable = True
    samples_supported = True

    def __init__(self, model_path: str | os.PathLike[str] | None = None, *, n_ctx: int | None = None,
                 n_threads: int | None = None, chunk_size: int | None = None, seed: int = 7,
                 temperature: float = SAMPLE_TEMPERATURE, context_length: int | None = None, **_: Any) -> None:
        if not model_path:
            raise AssessorError("The llamacpp assessor needs a GGUF model file.", hint="pass --model-path FILE")
        self.path = Path(model_path).expanduser()
        if not self.path.is_file():
            raise AssessorError(f"The GGUF model file {self.path} does not exist.", hint="check --model-path")
        try:
            import llama_cpp  # noqa: F401  (fail early, before any cache lookup)
        except ImportError:
            raise AssessorError("The llamacpp assessor needs llama-cpp-python, which is not installed.",
                                hint="pip install 'bimnav[local]'") from None
        self.n_ctx = int(n_ctx or context_length or 2048)
        if self.n_ctx < 256:
            raise AssessorError(f"n_ctx must be at least 256 tokens, got {self.n_ctx}.", hint="check --llm-context")
        self.n_threads = int(n_threads or min(4, os.cpu_count() or 1))
        self.chunk_size = max(1, int(chunk_size or DEFAULT_CHUNK_SIZE))
        self.seed = int(seed)
        self.temperature = float(temperature)
        self.problems: dict[str, str] = {}
        self.model = self.path.name
        self.source = f"llamacpp:{self.model}"
        # the same file name may hold another quantisation: the size tells them apart
        self.cache_id = f"{self.model}#{self.path.stat().st_size}"

    @property
    def where(self) -> str:
        return self.model

    def _tokens(self, llm: Any, text: str) -> int:
        return len(llm.tokenize(text.encode("utf-8", "replace"), add_bos=False, special=False))

    def complete(self, messages: list[dict[str, str]], n_families: int | Sequence[str], *,
                 temperature: float = 0.0, seed: int | None = None) -> str:
        """The schema-constrained answer text for one chunk of ``n_families``."""
        n = n_families if isinstance(n_families, int) else len(n_families)
        llm = _load_llama(self.path, self.n_ctx, self.n_threads, self.seed)
        budget = max_tokens_for(n)
        prompt = sum(self._tokens(llm, m["content"]) + 8 for m in messages) + 16
        if prompt + budget > self.n_ctx:
            raise ContextExceeded(f"prompt {prompt} + answer {budget} tokens > n_ctx {self.n_ctx}")
        try:
            out = llm.create_chat_completion(
                messages=messages, temperature=float(temperature), seed=self.seed if seed is None else int(seed),
                max_tokens=budget,
                response_format={"type": "json_object", "schema": answer_schema(n, MAX_REASON_CHARS)},
            )
        except (ValueError, RuntimeError) as exc:  # e.g. prompt longer than the context
            if "context" in str(exc).lower():
                raise ContextExceeded(str(exc)) from None
            raise AssessorError(f"llama.cpp failed on {self.model}: {exc}.",
                                hint="try a smaller --llm-chunk-size or a larger --llm-context") from None
        try:
            return out["choices"][0]["message"].get("content") or ""
        except (KeyError, IndexError, TypeError, AttributeError):
            raise AssessorError(f"llama.cpp gave a malformed completion on {self.model}.") from None

    def plan_chunks(self, families: Sequence[Family], context: str | None) -> list[list[Family]]:
        """``families`` packed into chunks whose prompt (counted by the model's tokenizer) and
        answer budget fit ``n_ctx``, at most ``chunk_size`` each."""
        llm = _load_llama(self.path, self.n_ctx, self.n_threads, self.seed)
        chunks: list[list[Family]] = []
        for f in families:
            if chunks and len(chunks[-1]) < self.chunk_size:
                trial = chunks[-1] + [f]
                msgs = build_messages(trial, context, retry=True)
                need = sum(self._tokens(llm, m["content"]) + 8 for m in msgs) + 16 + max_tokens_for(len(trial))
                if need <= self.n_ctx:
                    chunks[-1] = trial
                    continue
            chunks.append([f])
        return chunks

    def rate(self, families: Sequence[Family], context: str | None, *, sample: int | None = None) -> dict[str, Rating]:
        _load_llama(self.path, self.n_ctx, self.n_threads, self.seed)  # a load failure ends it here
        return super().rate(families, context, sample=sample)
