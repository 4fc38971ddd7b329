"""The ``bimnav`` command line: a thin layer over the library.

Each sub-command lives in its own module with ``register(subparsers)`` (adds its parser and
``set_defaults(func=run)``) and ``run(args) -> int``. A :class:`bimnav.errors.BimnavError`
becomes one line on stderr and exit code 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from contextlib import contextmanager

from ..errors import BimnavError

COMMANDS = ("demo", "plan", "compare", "tradeoff", "assess", "storeys", "floorplan", "evaluate", "export", "serve",
            "batch")


POINT_OPTIONS = ("--start", "--goal")
_NEGATIVE_POINT = re.compile(r"-\s*[\d.]+(e-?\d+)?\s*,\s*-?\s*[\d.]+(e-?\d+)?", re.IGNORECASE)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (plus exit code 2), like every other error."""

    def error(self, message: str):
        self.exit(2, f"bimnav: error: {message} (see '{self.prog} --help')\n")


def join_negative_points(argv: list[str]) -> list[str]:
    """``--start -3.5,2`` -> ``--start=-3.5,2``: argparse would take ``-3.5,2`` for an option."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        if argv[i] in POINT_OPTIONS and i + 1 < len(argv) and _NEGATIVE_POINT.fullmatch(argv[i + 1]):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="bimnav",
        description="Safe, explainable robot paths from building models.",
    )
    parser.add_argument("--version", action="version", version=f"bimnav {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("bimnav")
    except PackageNotFoundError:
        return "unknown"




class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that staged outputs are rolled back like on Ctrl-C."""


def _on_sigterm(signum, frame):
    raise Terminated()


@contextmanager
def _sigterm_raises():
    """Turn SIGTERM into :class:`Terminated` while a command runs (main thread only)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def main(argv: list[str] | None = None) -> int:
    """Run one command; SIGTERM and Ctrl-C are clean aborts (exit 143 / 130, no output left half-done)."""
    try:  # outside the handler's context too: a SIGTERM right as it is installed is caught as well
        with _sigterm_raises():
            return _main(argv)
    except Terminated:
        print("bimnav: terminated", file=sys.stderr)
        return 143


def _main(argv: list[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(join_negative_points(list(sys.argv[1:] if argv is None else argv)))
    except SystemExit as exc:  # argparse already printed its message
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except BimnavError as exc:
        print(f"bimnav: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("bimnav: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`, which stopped reading
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
