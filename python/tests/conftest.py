"""Shared fixtures: the built CLI, the source tree, the default study.

CTest sets DRIBBLE_EXE, DRIBBLE_SOURCE_DIR and PYTHONPATH (python/CMakeLists.txt);
run by hand, the defaults are the repository and its build/ folder.
"""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("DRIBBLE_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
EXE = pathlib.Path(os.environ.get("DRIBBLE_EXE", SOURCE_DIR / "build" / "cli" / "dribble"))
DEFAULT_STUDY = SOURCE_DIR / "studies" / "default.json"


@pytest.fixture(scope="session")
def default_study_path():
    return DEFAULT_STUDY


@pytest.fixture(scope="session")
def default_study():
    import dribble
    return dribble.Study.load(str(DEFAULT_STUDY))


def run_cli(*args, check=True):
    """Runs the built `dribble` with `args`; returns the CompletedProcess."""
    done = subprocess.run([str(EXE), *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"dribble {' '.join(map(str, args))}: exit {done.returncode}\n"
                             f"{done.stderr}")
    return done


def cli_json(*args):
    return json.loads(run_cli(*args).stdout)
