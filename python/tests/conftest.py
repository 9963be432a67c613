"""Shared fixtures: the repository's folders, and the `tvdsim` binary the comparisons run.

TVDSIM_BIN names the binary (e.g. "$CARGO_TARGET_DIR/release/tvdsim"); without it the tests that
compare with the command line are skipped, saying why, unless TVDSIM_REQUIRE_BIN=1 (as in CI)
makes a missing binary a failure.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


class Cli:
    """The `tvdsim` binary, run with the repository as its working folder."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __call__(self, *args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
        done = subprocess.run(
            [self.path, *args], cwd=cwd, capture_output=True, text=True, timeout=1800
        )
        if done.returncode != 0:
            raise AssertionError(
                f"tvdsim {' '.join(args)} exited {done.returncode}:\n{done.stderr}"
            )
        return done

    def json(self, *args: str) -> object:
        return json.loads(self(*args).stdout)


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli() -> Cli:
    path = os.environ.get("TVDSIM_BIN")
    why = None
    if not path:
        why = (
            "TVDSIM_BIN is not set: the comparisons with the command line need the tvdsim "
            "binary, e.g. TVDSIM_BIN=$CARGO_TARGET_DIR/release/tvdsim"
        )
    elif not os.access(path, os.X_OK):
        why = f"TVDSIM_BIN={path} is not an executable file"
    if why:
        if os.environ.get("TVDSIM_REQUIRE_BIN") == "1":
            pytest.fail(why + " (TVDSIM_REQUIRE_BIN=1)")
        pytest.skip(why)
    return Cli(path)
