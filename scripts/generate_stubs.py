"""Generates python/fmcwnet/_core.pyi from the built _core extension with pybind11-stubgen.

    python scripts/generate_stubs.py           # rewrite python/fmcwnet/_core.pyi (make stubs)
    python scripts/generate_stubs.py --check   # exit 1 with a diff when the checked-in stub is stale

The stub is never edited by hand: the bindings' signatures and docstrings are its source. It imports
whichever fmcwnet this interpreter finds (the installed package after `make python`).
"""

from __future__ import annotations

import argparse
import difflib
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STUB = REPO / "python" / "fmcwnet" / "_core.pyi"
# Default arguments that are bound C++ objects have no Python expression: stubgen writes "...".
STUBGEN_ARGS = ["--numpy-array-wrap-with-annotated", "--ignore-invalid-expressions", "<.*>", "--exit-code"]


def generate() -> str:
    """The stub of the importable fmcwnet._core, as text."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(
            [sys.executable, "-m", "pybind11_stubgen", "fmcwnet._core", "-o", out, *STUBGEN_ARGS],
            check=True,
            capture_output=True,
            text=True,
        )
        return (Path(out) / "fmcwnet" / "_core.pyi").read_text()


def stale_diff() -> str:
    """The unified diff from the checked-in stub to a fresh one ('' when they agree)."""
    fresh, current = generate(), STUB.read_text() if STUB.exists() else ""
    return "".join(
        difflib.unified_diff(
            current.splitlines(True), fresh.splitlines(True), "python/fmcwnet/_core.pyi (checked in)", "generated"
        )
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare instead of writing")
    args = parser.parse_args()
    if args.check:
        diff = stale_diff()
        sys.stdout.write(diff or "python/fmcwnet/_core.pyi is up to date\n")
        return 1 if diff else 0
    STUB.write_text(generate())
    print(f"wrote {STUB.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
