"""The ``fmcwnet`` command line. Each concept registers its own subcommands.

Errors in the user's input end the program with one line on stderr and exit code 2; an internal
error with one line and exit code 1 (``--debug``: the traceback); see :func:`main`.
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from pathlib import Path
from typing import List, Optional

from . import __version__
from .errors import InputError
from .calibration import cli as calibration_cli
from .detection import cli as detection_cli
from .recording import cli as recording_cli
from .streaming import cli as streaming_cli

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> "NoReturn":  # type: ignore[name-defined]  # noqa: F821
        # One line on stderr, exit 2 (argparse's own code), usage hint kept short.
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} -h')\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="fmcwnet", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"fmcwnet {__version__}")
    parser.add_argument("--debug", action="store_true", help="on an internal error, print the traceback")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    calibration_cli.register(sub)
    detection_cli.register(sub)
    recording_cli.register(sub)
    streaming_cli.register(sub)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Run one command. Exit codes: 0 done; 2 bad input (an :class:`~fmcwnet.InputError`, from
    Python or the core, or an ``OSError`` on one of the user's paths: one line naming the file,
    row and field); 1 an internal error (one line; the traceback with ``--debug``); 130 interrupted."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"fmcwnet {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.filename is None or not _is_user_path(exc.filename, args):
            return _internal(args, exc)
        reason = exc.strerror or type(exc).__name__
        print(f"fmcwnet {args.command}: error: {exc.filename}: {reason}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"fmcwnet {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the one place internal errors are reported
        return _internal(args, exc)


def _is_user_path(filename: object, args: argparse.Namespace) -> bool:
    """Whether ``filename`` is (under) a path the user gave on the command line."""
    try:
        target = Path(os.fspath(filename)).absolute()  # type: ignore[arg-type]
    except TypeError:
        return False
    for value in vars(args).values():
        for given in value if isinstance(value, list) else [value]:
            if isinstance(given, (str, os.PathLike)) and given:
                p = Path(given).absolute()
                if target == p or p in target.parents or target.parent == p.parent:
                    return True
    return False


def _internal(args: argparse.Namespace, exc: BaseException) -> int:
    if getattr(args, "debug", False):
        traceback.print_exception(exc, file=sys.stderr)
    summary = " ".join(str(exc).split()) or type(exc).__name__
    print(f"fmcwnet {args.command}: internal error: {type(exc).__name__}: {summary} (a bug: please report it; "
          f"--debug prints the traceback)", file=sys.stderr)
    return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
