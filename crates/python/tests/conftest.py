"""Shared fixtures of the Python package's tests: the `rockfrag` binary to compare with,
and the repository's records."""
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
SAMPLES = REPO / "crates" / "motions" / "tests" / "data" / "at2-samples"
SUITE = REPO / "crates" / "motions" / "data" / "fema-p695"
SECTIONS = REPO / "examples" / "sections"


def _binary():
    env = os.environ.get("ROCKFRAG_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("debug", "release"):
        p = REPO / "target" / profile / "rockfrag"
        if p.exists():
            return p
    raise RuntimeError(
        "no rockfrag binary to compare with: set ROCKFRAG_BIN or run "
        "`cargo build -p rockfrag-cli`"
    )


@pytest.fixture(scope="session")
def cli():
    """Runs the binary and returns its stdout (text); a non-zero exit fails the test."""
    exe = _binary()

    def run(*args, check=True):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"rockfrag {' '.join(map(str, args))} failed: {p.stderr}")
        return p.stdout

    return run
