"""Fixtures: the repository's root (the tests run there, as the CLI's paths are relative to
it) and the CLI binaries `scripts/test.sh` built (target/debug, the test profile)."""

import os
import subprocess
from pathlib import Path

import pytest

import redundant_plan as rp

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session", autouse=True)
def in_root():
    """Every test and fixture runs in the repository's root."""
    here = os.getcwd()
    os.chdir(ROOT)
    yield
    os.chdir(here)


@pytest.fixture
def cli():
    """Runs one of the CLI binaries (plan, sim, validate) in the root; its CompletedProcess."""
    bins = Path(os.environ.get("REDUNDANT_PLAN_BIN_DIR", ROOT / "target" / "debug"))

    def run(name, *args):
        exe = bins / name
        if not exe.is_file():
            pytest.fail(f"{exe} is missing: build the binaries first (bash scripts/test.sh does)")
        return subprocess.run([str(exe), *map(str, args)], cwd=ROOT, capture_output=True, text=True)

    return run


@pytest.fixture(scope="session")
def frame_plan():
    """The default plan of the default path (optimal, margin 0.1, 64 bins), made once."""
    return rp.plan(rp.Path.from_file("paths/frame.json"))
