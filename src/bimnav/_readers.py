"""Bounded readers for every file a user hands bimnav: regular files only, sizes and depths capped.

Every limit is a constant below, and every refusal is one :class:`~bimnav.errors.InputError`
line (:class:`~bimnav.errors.ResourceLimitError` for limits) naming the file and the limit:

- only regular files are read (a device such as ``/dev/zero``, a FIFO, a socket or a folder is
  refused after ``os.stat`` and again on the open descriptor, without reading);
- a file larger than its limit is refused before it is read (:data:`MAX_SCENE_BYTES`,
  :data:`MAX_SIDE_FILE_BYTES`, :data:`MAX_CONTEXT_BYTES`, :data:`MAX_IMAGE_BYTES`);
- JSON, YAML and TOML nesting deeper than :data:`MAX_DEPTH` is refused (never a RecursionError);
- YAML aliases are refused (:data:`MAX_YAML_ALIASES` is 0): no bimnav file needs them, and they
  are how a "billion laughs" document grows from a few hundred bytes to gigabytes;
- text that is not UTF-8 is named with the file and the offset of the first bad byte.
"""

from __future__ import annotations

import json
import os
import re
import stat
from pathlib import Path
from typing import Any

import yaml

from .errors import InputError, ResourceLimitError

#: Largest JSON scene read (bytes).
MAX_SCENE_BYTES = 256 << 20
#: Largest side file read (ROS map YAML, danger file, ``--config``), bytes.
MAX_SIDE_FILE_BYTES = 16 << 20
#: Largest ``--context-file`` (bytes): it goes into an LLM prompt.
MAX_CONTEXT_BYTES = 64 << 10
#: Largest map image read (bytes).
MAX_IMAGE_BYTES = 512 << 20
#: Deepest nesting of lists / mappings accepted in JSON, YAML and TOML.
MAX_DEPTH = 64
#: YAML aliases (``*name``) accepted in a document: none.
MAX_YAML_ALIASES = 0

_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _size(n: int) -> str:
    return f"{n / (1 << 20):.1f} MB" if n >= 1 << 20 else f"{n} bytes"


def check_regular(path: str | Path, what: str, limit: int, limit_name: str) -> os.stat_result:
    """``os.stat`` of ``path``, refusing anything but a regular file of at most ``limit`` bytes.

    Examples
    --------
    >>> check_regular("/dev/null", "the context file", 10, "MAX_CONTEXT_BYTES")
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: the context file /dev/null is a character device, not a regular file
    """
    try:
        st = os.stat(path)
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}", "check the path") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{what} {path} is {_kind(st.st_mode)}, not a regular file")
    if st.st_size > limit:
        raise ResourceLimitError(f"{what} {path} is {_size(st.st_size)}, over the {limit_name} limit of {_size(limit)}")
    return st


def read_bytes(path: str | Path, what: str, limit: int = MAX_SIDE_FILE_BYTES,
               limit_name: str = "MAX_SIDE_FILE_BYTES") -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (checked before and while reading)."""
    check_regular(path, what, limit, limit_name)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    with os.fdopen(fd, "rb") as fh:
        st = os.fstat(fh.fileno())
        if not stat.S_ISREG(st.st_mode):  # swapped between stat and open
            raise InputError(f"{what} {path} is {_kind(st.st_mode)}, not a regular file")
        try:
            data = fh.read(limit + 1)
        except OSError as exc:
            raise InputError(f"cannot read {what} {path}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise ResourceLimitError(f"{what} {path} is over the {limit_name} limit of {_size(limit)}")
    return data


def decode_text(data: bytes, what: str) -> str:
    """UTF-8 text (a leading BOM is dropped); a decoding error names ``what`` and the byte.

    Examples
    --------
    >>> decode_text(b"ok", "x.yaml")
    'ok'
    >>> decode_text(b"a\\xff", "x.yaml")
    Traceback (most recent call last):
    ...
    bimnav.errors.InputError: x.yaml is not UTF-8 text (byte 0xff at offset 1) (save it as UTF-8)
    """
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})",
                         "save it as UTF-8") from None


def read_text(path: str | Path, what: str, limit: int = MAX_SIDE_FILE_BYTES,
              limit_name: str = "MAX_SIDE_FILE_BYTES") -> str:
    """:func:`read_bytes` decoded as UTF-8."""
    return decode_text(read_bytes(path, what, limit, limit_name), f"{what} {path}")


_JSON_TOKENS = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]')


def json_depth(text: str) -> int:
    """The deepest bracket nesting of a JSON text (strings skipped).

    Examples
    --------
    >>> json_depth('{"a": [1, {"b": "]]]"}]}')
    3
    """
    depth = best = 0
    for m in _JSON_TOKENS.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            best = max(best, depth)
        elif c in "]}":
            depth -= 1
    return best


def _too_deep(what: str) -> ResourceLimitError:
    return ResourceLimitError(f"{what} nests deeper than the MAX_DEPTH limit of {MAX_DEPTH} levels")


def parse_json(text: str, what: str, **options: Any) -> Any:
    """``json.loads`` with the :data:`MAX_DEPTH` limit; syntax errors as one :class:`InputError` line."""
    if json_depth(text) > MAX_DEPTH:
        raise _too_deep(what)
    try:
        return json.loads(text, **options)
    except json.JSONDecodeError as exc:
        raise InputError(f"{what} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except RecursionError:
        raise _too_deep(what) from None


class _Refused(Exception):
    pass


class BoundedLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses aliases (:data:`MAX_YAML_ALIASES`) and deep nesting (:data:`MAX_DEPTH`)."""

    _depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise _Refused(f"uses the YAML alias *{event.anchor} at line {event.start_mark.line + 1}; "
                           f"the MAX_YAML_ALIASES limit is {MAX_YAML_ALIASES}: write the value out")
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH + 1:  # the document node itself is level 0
                raise _Refused(f"nests deeper than the MAX_DEPTH limit of {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def parse_yaml(text: str, what: str) -> Any:
    """One YAML document through :class:`BoundedLoader`; errors as one line naming ``what``.

    Examples
    --------
    >>> parse_yaml("a: [1, 2]", "x.yaml")
    {'a': [1, 2]}
    >>> parse_yaml("a: &x [1]\\nb: *x", "x.yaml")
    Traceback (most recent call last):
    ...
    bimnav.errors.ResourceLimitError: x.yaml uses the YAML alias *x at line 2; the MAX_YAML_ALIASES limit is 0: write the value out
    """
    try:
        return yaml.load(text, Loader=BoundedLoader)  # a SafeLoader subclass
    except _Refused as exc:
        raise ResourceLimitError(f"{what} {exc}") from None
    except RecursionError:
        raise _too_deep(what) from None
    except yaml.YAMLError as exc:
        raise InputError(f"{what} is not valid YAML: {str(exc).splitlines()[0]}") from None


def parse_toml(text: str, what: str) -> Any:
    """``tomllib.loads`` with the :data:`MAX_DEPTH` limit; errors as one line naming ``what``."""
    import tomllib

    if json_depth(re.sub(r"'[^'\n]*'", "''", text)) > MAX_DEPTH:
        raise _too_deep(what)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{what} is not valid TOML: {str(exc).splitlines()[0]}") from None
    except RecursionError:
        raise _too_deep(what) from None
