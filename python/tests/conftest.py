"""Fixtures: the repository, and the `seismic` command line the Python results are checked against."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli():
    """Runs the `seismic` binary of this checkout (built here by cargo if needed): cli(*args)
    returns the completed process."""
    binary = os.environ.get("SEISMIC_BIN")
    if not binary:
        subprocess.run(["cargo", "build", "--release", "--quiet", "--bin", "seismic"], cwd=REPO, check=True)
        binary = str(REPO / "target" / "release" / "seismic")

    def run(*args: str) -> subprocess.CompletedProcess:
        done = subprocess.run([binary, *map(str, args)], cwd=REPO, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        return done

    return run
