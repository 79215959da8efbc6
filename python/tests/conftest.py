import os
import subprocess

import pytest

import cellwatch


@pytest.fixture(scope="session")
def paper_cell():
    return cellwatch.scenario_path("paper_cell")


@pytest.fixture(scope="session")
def cli():
    """Runs the `cellwatch` command (CELLWATCH_EXE, set by ctest): (returncode, stdout, stderr)."""
    exe = os.environ.get("CELLWATCH_EXE")
    if not exe:
        pytest.skip("CELLWATCH_EXE is not set (ctest sets it)")

    def run(*args):
        p = subprocess.run([exe, *map(str, args)], capture_output=True, text=True, check=False)
        return p.returncode, p.stdout, p.stderr

    return run
