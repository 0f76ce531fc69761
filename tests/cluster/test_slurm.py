"""The workflow on a real one-node SLURM cluster (tests/cluster/start-slurm.sh), on demand:
``WRINKLE_SLURM=1 python -m pytest tests/cluster`` (root, apt; about 25 minutes). The quick
scene runs from fresh clones of this repository, once locally and once with every job
submitted through ``sbatch`` (``--profile workflow/profiles/slurm``) with three faults
(``tests/cluster/faults.py``): a job cancelled with ``scancel`` mid-run is resubmitted and
completes; a job over its ``runtime`` and one over its ``mem_mb`` are reported by rule with
SLURM's state; the next run, with the workflow's own resources, runs only those and what
depends on them. The two result trees must then be equal (``python -m wrinkle.compare``), the
log must name each job's SLURM id, and the rules' resources must cover what SLURM's accounting
measured (``wrinkle.cluster``). Then four points of the dense 3-D diagram's grid and two of the
paper scene's larger jobs run on the same cluster (``tests/cluster/dense-points.sh``). With
``WRINKLE_SLURM_RECORD=DIR`` the accounting is kept in ``DIR/sacct.txt``
(``docs/results/cluster``: the docs' resource table)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from wrinkle import cluster

ROOT = Path(__file__).resolve().parents[2]
START = ROOT / "tests" / "cluster" / "start-slurm.sh"

pytestmark = pytest.mark.skipif(
    os.environ.get("WRINKLE_SLURM") != "1",
    reason="a real SLURM cluster: set WRINKLE_SLURM=1 (root, apt; about 25 minutes)",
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


def _errors(log):
    """``{rule: message}`` of the ``Error in rule`` blocks of a Snakemake log."""
    return dict(re.findall(r"Error in rule (\w+):\n\s+message: ([^\n]*)", log))


def _job_stats(log):
    """The rules of a Snakemake log's first ``Job stats`` table."""
    table = log.split("Job stats:", 1)[1].split("total", 1)[0]
    return {line.split()[0] for line in table.splitlines()[3:] if line.strip()}


def test_the_quick_scene_through_a_one_node_slurm_cluster_with_faults(tmp_path):
    local = _clone(tmp_path, "local")
    scene = ["--configfile", "config/scenes/quick.yaml"]
    assert _run(["snakemake", "-c2", *scene], local, tmp_path / "local.log") == 0
    repo = _clone(tmp_path, "cluster")
    out = tmp_path / "out"
    env = {**os.environ, "WRINKLE_SLURM_DIR": str(tmp_path / "slurm")}  # its own database
    then = f"python tests/cluster/faults.py {out} && tests/cluster/dense-points.sh {out}"
    cmd = [str(START), "--", "bash", "-c", then]
    rc = _run(cmd, repo, tmp_path / "cluster.log", env)
    assert rc == 0, (tmp_path / "cluster.log").read_text()[-3000:]
    status = json.loads((out / "status.json").read_text())
    run1, run2 = ((out / f"run{i}.log").read_text() for i in (1, 2))
    record = os.environ.get("WRINKLE_SLURM_RECORD")
    if record:
        Path(record).mkdir(parents=True, exist_ok=True)
        shutil.copy(out / "sacct.txt", Path(record) / "sacct.txt")

    # run 1: the cancelled job is resubmitted and completes; the two jobs over their limits are
    # named by rule with SLURM's state (each tried twice: retries 1), the run fails
    cancelled = (out / "cancelled").read_text().split()[0]
    errors = _errors(run1)
    assert status["run1"] != 0, run1[-3000:]
    assert f"SLURM-job '{cancelled}' failed, SLURM status is: 'CANCELLED'" in run1, errors
    assert "Trying to restart job" in run1
    assert (repo / "results/quick/table2.md").is_file()
    # past its limit a job is TIMEOUT; SLURM kills it at its next check of the limits (every
    # 30 s or so): the quick scene's bloch job (about 70 s) may end before it is killed
    assert "SLURM status is: 'TIMEOUT'" in errors.get("bloch_point", ""), errors
    # a cluster with cgroups reports OUT_OF_MEMORY; this one (memory from /proc, the step
    # killed by OverMemoryKill) FAILED, with SLURM's reason in its log
    assert re.search(r"SLURM status is: '(OUT_OF_MEMORY|FAILED)'", errors.get("c1", "")), errors
    # SLURM's reason is in the job's SLURM log, which the error names (show-failed-logs shows
    # it too, unless the rule's own log is empty: Snakemake stops at the first empty log)
    slurm_log = re.search(r"Error in rule c1:.*?log: [^\n]*?(\S+/slurm_logs/\S+\.log)", run1, re.S)
    assert "exceeded memory limit" in Path(slurm_log.group(1)).read_text()
    # run 2: only the failed rules and what depends on them
    assert status["run2"] == 0, run2[-3000:]
    again = _job_stats(run2)
    assert {"bloch_point", "c1"} <= again, again
    assert not again & {"table2", "path", "fe_width", "critical_uniform"}, again
    dense = (out / "dense.log").read_text()
    ids = set(re.findall(r"submitted with SLURM jobid (\d+)", run1 + run2 + dense))
    costs = cluster.parse_sacct((out / "sacct.txt").read_text())
    assert len(ids) == sum(c.jobs + len(c.failed) for c in costs.values()) > 10, (ids, costs)
    assert set(costs["bloch_point"].failed) == {"TIMEOUT"}, costs["bloch_point"]
    assert set(costs["c1"].failed) <= {"OUT_OF_MEMORY", "FAILED"}, costs["c1"]
    assert costs["table2"].failed == ["CANCELLED by 0"], costs["table2"]
    assert all(not c.failed for r, c in costs.items() if r not in ("bloch_point", "c1", "table2"))
    assert not cluster.check(costs, cluster.profile_resources(repo))
    # the dense scene's route: its grid points and two of the paper scene's larger jobs
    assert "submitted with SLURM jobid" in dense
    assert len(list((repo / "results/paper/path").rglob("width~4.json"))) == 4
    assert costs["path"].jobs == 4 and not costs["path"].failed

    out = subprocess.run(
        ["python", "-m", "wrinkle.compare", str(local / "results/quick"), "results/quick"],
        cwd=repo,
        capture_output=True,
        text=True,
    )
    # equal to 1e-9 but for a Bloch refinement family whose differences are at round-off
    # (the depth family's bar is ~5e-10 relative: its ratio and observed order are noise, and
    # so are the digits of them that the report's evidence text prints); its bar itself
    # within 1e-5 relative
    bad = [line for line in out.stdout.splitlines() if "[" in line]  # a variable above 1e-9
    for line in bad:
        if line.split()[1] == "verification.nc":
            assert line.split("[")[1].rstrip("]").split()[0] == "evidence", line
            continue
        assert line.split()[1].startswith("bloch/"), line
        worst = dict(re.findall(r"(\w+) ([\d.e+-]+)", line.split("[")[1]))
        assert set(worst) <= {"family_ratio", "family_observed_order", "family_error_bar"}, line
        assert float(worst.get("family_error_bar", 0)) < 1e-5, line
