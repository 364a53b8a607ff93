"""Every fuzz target over its seed corpus and over the inputs that once broke the contract
(tests/fuzz/findings/<target>/): each ends in a result or a one-line InputError."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parents[1] / "fuzz"
sys.path.insert(0, str(FUZZ))
import fuzzing  # noqa: E402

TARGETS = sorted(p.stem[len("fuzz_"):] for p in FUZZ.glob("fuzz_*.py"))


def test_every_target_has_seeds():
    for t in TARGETS:
        assert list((fuzzing.SEEDS / t).iterdir()), t


@pytest.mark.parametrize("target", TARGETS)
def test_replay(target):
    module = importlib.import_module(f"fuzz_{target}")
    files = [p for d in (fuzzing.SEEDS / target, fuzzing.FINDINGS / target) if d.is_dir() for p in sorted(d.iterdir())]
    assert fuzzing.replay(module.read, module.SUFFIX, files) == len(files)
