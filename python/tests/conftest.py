"""Shared fixtures: the repository's scenarios and the CLI binary the
Python results are compared with."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
ANALYSES = ROOT / "analyses"


def cli_binary() -> pathlib.Path:
    """`TRACKDYN_BIN`, else the workspace's release build (built if missing)."""
    env = os.environ.get("TRACKDYN_BIN")
    if env:
        return pathlib.Path(env)
    exe = ROOT / "target" / "release" / "trackdyn"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "trackdyn"], cwd=ROOT, check=True)
    return exe


@pytest.fixture(scope="session")
def cli():
    exe = cli_binary()

    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([str(exe), *args], capture_output=True, text=True, check=True)

    return run


@pytest.fixture(scope="session")
def analyses() -> pathlib.Path:
    return ANALYSES
