"""Danger ratings from a local GGUF model run in-process by llama-cpp-python (``pip install 'bimnav[local]'``).

The answer is constrained to the answer schema by llama.cpp's JSON-schema grammar, so it is
always well-formed JSON; its content still goes through the same validation as any other backend.
Models under about 1B parameters rate poorly (they follow the format, not the meaning).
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
from bimnav.semantics.openai_backend import chunked, max_tokens_for
from bimnav.semantics.parse import parse_answer
from bimnav.semantics.prompt import answer_schema, build_messages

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


class LlamaCppAssessor:
    """The ``llamacpp`` backend.

    Parameters
    ----------
    model_path
        The GGUF file.
    n_ctx, n_threads
        Context length and CPU threads (default: all cores, at most 4).
    chunk_size, seed
        Families per prompt, and the sampling seed (temperature is 0 anyway).
    """

    name = "llamacpp"
    cacheable = True

    def __init__(self, model_path: str | os.PathLike[str] | None = None, *, n_ctx: int = 4096,
                 n_threads: int | None = None, chunk_size: int = 25, seed: int = 7, **_: Any) -> None:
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
        self.n_ctx = int(n_ctx)
        self.n_threads = int(n_threads or min(4, os.cpu_count() or 1))
        self.chunk_size = max(1, int(chunk_size))
        self.seed = int(seed)
        self.model = self.path.name
        self.source = f"llamacpp:{self.model}"
        # the same file name may hold another quantisation: the size tells them apart
        self.cache_id = f"{self.model}#{self.path.stat().st_size}"

    def complete(self, messages: list[dict[str, str]], keys: Sequence[str]) -> str:
        """The schema-constrained answer text for one chunk."""
        llm = _load_llama(self.path, self.n_ctx, self.n_threads, self.seed)
        try:
            out = llm.create_chat_completion(
                messages=messages, temperature=0.0, seed=self.seed, max_tokens=max_tokens_for(len(keys)),
                response_format={"type": "json_object", "schema": answer_schema(keys)},
            )
        except (ValueError, RuntimeError) as exc:  # e.g. prompt longer than the context
            raise AssessorError(f"llama.cpp failed on {self.model}: {exc}.",
                                hint="try a smaller chunk_size or a larger n_ctx") from None
        return out["choices"][0]["message"].get("content") or ""

    def rate(self, families: Sequence[Family], context: str | None) -> dict[str, Rating]:
        ratings: dict[str, Rating] = {}
        errors: list[str] = []
        _load_llama(self.path, self.n_ctx, self.n_threads, self.seed)  # a load failure ends it here
        for chunk in chunked(families, self.chunk_size):
            keys = [f.key for f in chunk]
            try:
                ratings.update(parse_answer(self.complete(build_messages(chunk, context), keys), keys).ratings)
            except AssessorError as exc:
                errors.append(exc.message)
        if not ratings and errors:
            raise AssessorError(errors[0])
        return ratings
