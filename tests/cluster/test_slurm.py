"""The workflow on a real one-node SLURM cluster (tests/cluster/start-slurm.sh), on demand:
``WRINKLE_SLURM=1 python -m pytest tests/cluster`` (root, apt; about ten minutes). The quick
scene runs twice from fresh clones of this repository, once locally and once with every job
submitted through ``sbatch`` (``--profile workflow/profiles/slurm``); the two result trees
must be equal (``python -m wrinkle.compare``), the run's log must name each job's SLURM id,
and SLURM's accounting must list every job completed."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
START = ROOT / "tests" / "cluster" / "start-slurm.sh"

pytestmark = pytest.mark.skipif(
    os.environ.get("WRINKLE_SLURM") != "1",
    reason="a real SLURM cluster: set WRINKLE_SLURM=1 (root, apt; about ten minutes)",
)


def _clone(tmp_path, name):
    """A fresh clone of this repository's HEAD beside a link to the shared references."""
    repo = tmp_path / name / "repo"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(repo)], check=True)
    shared = ROOT.parent / "shared"
    if shared.exists():
        (tmp_path / name / "shared").symlink_to(shared)
    return repo


def _run(cmd, cwd, log, env=None):
    with open(log, "w") as f:
        return subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=env).returncode


def test_the_quick_scene_through_a_one_node_slurm_cluster(tmp_path):
    scene = ["--configfile", "config/scenes/quick.yaml"]
    local = _clone(tmp_path, "local")
    assert _run(["snakemake", "-c2", *scene], local, tmp_path / "local.log") == 0
    cluster = _clone(tmp_path, "cluster")
    check = (
        "snakemake --profile workflow/profiles/slurm --configfile config/scenes/quick.yaml && "
        "sacct -n -X -P -o JobID,JobName,State > ../sacct.txt"
    )
    env = {**os.environ, "WRINKLE_SLURM_DIR": str(tmp_path / "slurm")}  # its own database
    rc = _run([str(START), "--", "bash", "-c", check], cluster, tmp_path / "cluster.log", env)
    log = (tmp_path / "cluster.log").read_text()
    assert rc == 0, log[-3000:]
    ids = set(re.findall(r"submitted with SLURM jobid (\d+)", log))
    states = [line.split("|") for line in (cluster.parent / "sacct.txt").read_text().split()]
    assert states and all(s[2] == "COMPLETED" for s in states), states
    assert len(ids) >= len(states) > 10, (len(ids), len(states))
    out = subprocess.run(
        ["python", "-m", "wrinkle.compare", str(local / "results/quick"), "results/quick"],
        cwd=cluster,
        capture_output=True,
        text=True,
    )
    # equal to 1e-9 but for a Bloch refinement family whose differences are at round-off
    # (the depth family's bar is ~5e-10 relative: its ratio and observed order are noise, and
    # so are the digits of them that the report's evidence text prints); its bar itself
    # within 1e-5 relative
    bad = [
        line
        for line in out.stdout.splitlines()
        if line and not line.startswith(" 0.00e+00") and "files compared" not in line
    ]
    for line in bad:
        if line.split()[1] == "verification.nc":
            assert line.split("[")[1].rstrip("]").split()[0] == "evidence", line
            continue
        assert line.split()[1].startswith("bloch/"), line
        worst = dict(re.findall(r"(\w+) ([\d.e+-]+)", line.split("[")[1]))
        assert set(worst) <= {"family_ratio", "family_observed_order", "family_error_bar"}, line
        assert float(worst.get("family_error_bar", 0)) < 1e-5, line
