"""Shared fixtures: the nac-sim binary beside the extension (for comparisons with the CLI)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def nac_sim_binary() -> pathlib.Path:
    """The command-line binary: $NAC_SIM, else target/release/nac-sim (built if missing)."""
    path = pathlib.Path(os.environ.get("NAC_SIM", ROOT / "target" / "release" / "nac-sim"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "nac-sim"], cwd=ROOT, check=True)
    return path
