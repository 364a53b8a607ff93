"""The shared driver of the atheris fuzz targets (one small ``fuzz_<reader>.py`` file each).

A target is a function ``read(path)`` over one input file. The contract under test is the
README's: bad input raises :class:`fmcwnet.InputError` (one line) -- anything else (another
exception, a crash, a hang, a multi-line message) is a finding. ``main(read, suffix)`` runs the
target under atheris (libFuzzer flags on the command line, e.g. ``-max_total_time=600``);
``replay(read, suffix, paths)`` runs it over saved inputs (the seed corpus and past findings);
``python fuzzing.py TARGET`` does that for one target (tests/python/test_fuzz_corpora.py runs it
in a child process with a time limit, so a hang in native code fails the test instead of the suite).
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from typing import Callable, Iterable

HERE = Path(__file__).resolve().parent
SEEDS = HERE / "seeds"  # seeds/<target>/: the seed corpus of each target (tracked)
FINDINGS = HERE / "findings"  # findings/<target>/: inputs that once broke the contract (tracked)
DATA = HERE.parents[1] / "data"

Reader = Callable[[str], object]


def run_one(read: Reader, data: bytes, suffix: str) -> None:
    """Write ``data`` to a temporary ``suffix`` file and read it; InputError (one line) is fine."""
    from fmcwnet import InputError

    fd, name = tempfile.mkstemp(suffix=suffix, prefix="fuzz-")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        try:
            read(name)
        except InputError as exc:
            text = str(exc)
            if "\n" in text or not text:
                raise AssertionError(f"InputError message is not one line: {text!r}") from None
    finally:
        os.unlink(name)


def replay(read: Reader, suffix: str, paths: Iterable[Path]) -> int:
    """Run ``read`` over every saved input in ``paths``; returns how many ran."""
    count = 0
    for p in paths:
        run_one(read, p.read_bytes(), suffix)
        count += 1
    return count


def saved_inputs(target: str) -> list:
    """The seed corpus and the past findings of ``target``."""
    return [p for d in (SEEDS / target, FINDINGS / target) if d.is_dir() for p in sorted(d.iterdir())]


def main(read: Reader, suffix: str) -> None:
    """Fuzz ``read`` with atheris; the Python package is instrumented for coverage."""
    import atheris

    def test_one_input(data: bytes) -> None:
        run_one(read, data, suffix)

    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


def instrumented(*libraries: str) -> None:
    """Import fmcwnet (and the pure-Python ``libraries`` a target parses with, e.g. libasterix)
    under atheris' coverage instrumentation (call before importing readers)."""
    import atheris

    with atheris.instrument_imports(include=["fmcwnet", *libraries]):
        for name in libraries:
            __import__(name)
        import fmcwnet  # noqa: F401
        import fmcwnet.calibration.flight  # noqa: F401
        import fmcwnet.calibration.io  # noqa: F401
        import fmcwnet.detection.api  # noqa: F401
        import fmcwnet.detection.radar  # noqa: F401


def target_name(file: str) -> str:
    """``fuzz_sites.py`` -> ``sites``."""
    return Path(file).stem[len("fuzz_"):]


if __name__ == "__main__":  # replay one target's saved inputs: python fuzzing.py TARGET
    import importlib

    name = sys.argv[1]
    module = importlib.import_module(f"fuzz_{name}")
    files = saved_inputs(name)
    print(replay(module.read, module.SUFFIX, files), "of", len(files))
