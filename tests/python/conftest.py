"""Shared fixtures of the spinpaint Python tests (tests/python, run by CTest and scripts/test.sh).

CTest sets PYTHONPATH to build/python, SPINPAINT_CLI to the built spinpaint-cli and SPINPAINT_SOURCE_DIR; run by
hand (``PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python``) the defaults are the source tree's
build/ folder.
"""

import json
import os
import pathlib
import signal
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("SPINPAINT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DEMO = SOURCE / "assets" / "demo"
DATA = SOURCE / "tests" / "data"

try:
    import spinpaint  # noqa: F401
except ImportError:  # by hand, without PYTHONPATH
    sys.path.insert(0, str(SOURCE / "build" / "python"))


def cli_path():
    return pathlib.Path(os.environ.get("SPINPAINT_CLI", SOURCE / "build" / "bin" / "spinpaint-cli"))


@pytest.fixture
def cli():
    """run(*args) -> the parsed --json output of spinpaint-cli (or its stdout without --json); fails on exit != 0."""
    path = cli_path()
    if not path.is_file():
        pytest.skip(f"{path} is not built (SPINPAINT_CLI)")

    def run(*args):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        assert p.returncode == 0, f"spinpaint-cli {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
        return json.loads(p.stdout) if "--json" in args else p.stdout

    return run


@pytest.fixture
def sigint_default():
    """Python's own SIGINT handler (KeyboardInterrupt) for the test, whatever the runner installed."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)
