"""Shared fixtures of the python tests (tests/python, docs/python.md).

ctest runs them as `python3 -m pytest -q tests/python` with PYTHONPATH at build/python and
PUSHTAMP_CLI at build/app/pushtamp (tests/python/CMakeLists.txt); by hand:

    PYTHONPATH=build/python PUSHTAMP_CLI=build/app/pushtamp /usr/bin/python3 -m pytest -q tests/python
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

import pushtamp

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent


def cli() -> str:
    """The pushtamp CLI the bindings are compared with (PUSHTAMP_CLI, else build/app/pushtamp)."""
    path = os.environ.get("PUSHTAMP_CLI", str(REPO / "build" / "app" / "pushtamp"))
    assert os.access(path, os.X_OK), f"the pushtamp CLI is not at {path} (set PUSHTAMP_CLI)"
    return path


def run_cli(*args: str, ok_codes=(0,)) -> dict:
    """Runs `pushtamp ARGS --json` and returns its one json object."""
    p = subprocess.run([cli(), *args, "--json"], capture_output=True, text=True, timeout=120)
    assert p.returncode in ok_codes, f"pushtamp {' '.join(args)}: exit {p.returncode}\n{p.stderr}"
    return json.loads(p.stdout)


@pytest.fixture(scope="session")
def world() -> pushtamp.World:
    """One world (robot, solver, push oracle and its gl context) for the whole run."""
    return pushtamp.World()


@pytest.fixture(scope="session")
def learned() -> pushtamp.Pusher:
    """The learned pusher with the shipped policy (loading it builds a 2.8 M parameter network)."""
    return pushtamp.Pusher("learned")


@pytest.fixture(scope="session")
def shipped_policy() -> pushtamp.Policy:
    """The C++ policy rebuilt from assets/models/pusher-5cubes.pt."""
    return pushtamp.Policy(pushtamp.asset_path("models/pusher-5cubes.pt"))


@pytest.fixture(scope="session")
def interlock() -> pushtamp.Scene:
    """The demo's 5-cube interlock, which the solver alone cannot solve."""
    return pushtamp.generate("interlock", 5, 3)


@pytest.fixture(scope="session")
def one_cube() -> pushtamp.Scene:
    """One cube in an empty bin: solvable, with a two-step plan."""
    return pushtamp.generate("uniform", 1, 0)
