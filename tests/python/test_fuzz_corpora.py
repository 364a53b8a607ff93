"""Every fuzz target over its seed corpus and over the inputs that once broke the contract
(tests/fuzz/findings/<target>/): each ends in a result or a one-line InputError. Each target is
replayed in a child process with a time limit: a hang inside native code (libhdf5 was one) fails
its test with the target named instead of stalling the suite."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

FUZZ = Path(__file__).resolve().parents[1] / "fuzz"
sys.path.insert(0, str(FUZZ))
import fuzzing  # noqa: E402

TARGETS = sorted(p.stem[len("fuzz_"):] for p in FUZZ.glob("fuzz_*.py"))
REPLAY_LIMIT_S = 120  # the whole corpus of a target replays in about a second


def test_every_target_has_seeds():
    for t in TARGETS:
        assert list((fuzzing.SEEDS / t).iterdir()), t


@pytest.mark.parametrize("target", TARGETS)
def test_replay(target):
    files = fuzzing.saved_inputs(target)
    env = dict(os.environ, MPLBACKEND="Agg")
    try:
        done = subprocess.run([sys.executable, "fuzzing.py", target], cwd=FUZZ, env=env, capture_output=True,
                              text=True, timeout=REPLAY_LIMIT_S)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{target}: replay still running after {REPLAY_LIMIT_S} s (a hang) over {len(files)} inputs")
    assert done.returncode == 0, done.stderr[-4000:]
    assert done.stdout.split()[0] == str(len(files)), done.stdout
