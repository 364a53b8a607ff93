"""The checked-in python/fmcwnet/_core.pyi is what pybind11-stubgen generates from the built extension
(regenerate with `make stubs`)."""

import importlib.util
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _generator():
    spec = importlib.util.spec_from_file_location("generate_stubs", REPO / "scripts" / "generate_stubs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_core_stub_is_generated_from_the_extension():
    diff = _generator().stale_diff()
    assert not diff, "python/fmcwnet/_core.pyi is stale: run `make stubs`\n" + diff[:4000]
