"""Fixtures: the CLI (`gggv`, release build) to compare the package against."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _cli_path() -> Path:
    if os.environ.get("GGGV_CLI"):
        return Path(os.environ["GGGV_CLI"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "gggv"


@pytest.fixture(scope="session")
def cli() -> Path:
    """The release CLI; built with cargo when missing (tests/run builds it first)."""
    path = _cli_path()
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "gggv"], cwd=REPO, check=True)
    assert path.exists(), f"no CLI at {path}"
    return path


@pytest.fixture(scope="session")
def cli_sweep(cli, tmp_path_factory):
    """Runs `gggv sweep ARGS --out DIR` once per argument list; returns DIR."""
    done = {}

    def run(*args: str) -> Path:
        if args not in done:
            out = tmp_path_factory.mktemp("cli")
            subprocess.run([str(cli), "sweep", *args, "--out", str(out)], check=True,
                           capture_output=True)
            done[args] = out
        return done[args]

    return run
