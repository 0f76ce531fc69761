import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def paper_values():
    return yaml.safe_load((ROOT / "reference" / "paper_values.yaml").read_text())


def snakemake_dry_run(*args, timeout=600):
    """The output (stdout and stderr) of ``snakemake -n --nolock *args`` from the root, run
    by the interpreter running the tests (no venv need be activated); a failing dry run fails
    the test with its last lines."""
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--nolock", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout + out.stderr
