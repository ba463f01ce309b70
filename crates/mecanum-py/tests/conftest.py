"""Shared fixtures: the repository's root and the `mecanum` command line, which the tests
compare the package with (its outputs bit for bit, its error messages word for word)."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
PAPER_CIRCLE = REPO / "fixtures" / "scenarios" / "paper-circle.toml"


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO


@pytest.fixture(scope="session")
def mecanum_cli():
    """A function running the `mecanum` binary: `$MECANUM_BIN` if set (ci.sh builds it),
    otherwise `cargo run --release --bin mecanum` in the repository. It returns the completed
    process (stdout and stderr as text); the working directory is the repository's root."""
    binary = os.environ.get("MECANUM_BIN")
    if binary:
        command = [binary]
    else:
        command = ["cargo", "run", "--quiet", "--release", "--bin", "mecanum", "--"]

    def run(*args, cwd=REPO):
        return subprocess.run(
            [*command, *map(str, args)],
            cwd=cwd,
            capture_output=True,
            text=True,
            check=False,
        )

    return run
