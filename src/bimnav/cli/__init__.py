"""The ``bimnav`` command line: a thin layer over the library.

Each sub-command lives in its own module with ``register(subparsers)`` (adds its parser and
``set_defaults(func=run)``) and ``run(args) -> int``. A :class:`bimnav.errors.BimnavError`
becomes one line on stderr and exit code 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import BimnavError

COMMANDS = ("demo", "plan", "compare", "assess", "storeys", "floorplan", "evaluate", "export")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bimnav",
        description="Safe, explainable robot paths from building models.",
    )
    parser.add_argument("--version", action="version", version=f"bimnav {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"{__name__}.{name}":
                continue  # command not built yet
            raise
        module.register(sub)
    return parser


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("bimnav")
    except PackageNotFoundError:
        return "unknown"




def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
