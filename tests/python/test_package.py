import importlib.metadata
import re

import fmcwnet


def test_version_matches_core():
    # Two independent paths from CMakeLists.txt's project(VERSION): the wheel's metadata (scikit-build-core's
    # regex provider) and the C++ library (the generated version header, through fmcwnet::version()).
    assert re.fullmatch(r"[0-9]+\.[0-9]+\.[0-9]+", fmcwnet._core.__version__)
    assert importlib.metadata.version("fmcwnet") == fmcwnet._core.__version__
    assert fmcwnet.__version__ == fmcwnet._core.__version__


def test_all_names_exist():
    for name in fmcwnet.__all__:
        assert hasattr(fmcwnet, name), name


def test_cli_version(run_cli):
    proc = run_cli("--version", check=True)
    assert fmcwnet.__version__ in proc.stdout


def test_cli_unknown_command_is_one_line_exit_2(run_cli, assert_one_line_error):
    assert_one_line_error(run_cli("no-such-command"), "invalid choice")
