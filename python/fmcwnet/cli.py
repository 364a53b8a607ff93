"""The ``fmcwnet`` command line. Each concept registers its own subcommands.

Errors in the user's input end the program with one line on stderr and exit code 2; no traceback.
"""

from __future__ import annotations

import argparse
import sys
from typing import List, Optional

from . import __version__
from .calibration import cli as calibration_cli
from .detection import cli as detection_cli
from .network import cli as network_cli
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
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    calibration_cli.register(sub)
    detection_cli.register(sub)
    recording_cli.register(sub)
    streaming_cli.register(sub)
    network_cli.register(sub)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ValueError, OSError) as exc:  # InputError is a ValueError; C++ InvalidInput arrives as ValueError
        message = " ".join(str(exc).split()) or type(exc).__name__
        print(f"fmcwnet {args.command}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"fmcwnet {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
