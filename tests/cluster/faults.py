"""The quick scene on a running SLURM cluster with three faults, then resumed: run from a clone
of this repository inside ``tests/cluster/start-slurm.sh`` (``test_slurm.py`` does)::

    python tests/cluster/faults.py OUT

Run 1 (``OUT/run1.log``) submits the scene with two rules' resources set too small on the
command line over the profile's (``bloch_point`` one minute of ``runtime``, ``c1``
300 MB of ``mem_mb``: each needs more) and cancels the ``table2`` job with ``scancel`` once
it has run a few seconds (its SLURM id in ``OUT/cancelled``). Run 2 (``OUT/run2.log``)
submits the scene again with the workflow's own resources. Afterwards SLURM's accounting of
every job of both runs is written to ``OUT/sacct.txt`` (``sacct --parsable2``: the fields of
``wrinkle.cluster.SACCT_FIELDS``) and the exit codes of the two runs to ``OUT/status.json``.
The checks are the test's.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import yaml

from wrinkle.cluster import SACCT_FIELDS

SCENE = [
    "snakemake",
    "--profile",
    "workflow/profiles/slurm",
    "--configfile",
    "config/scenes/quick.yaml",
]
#: too small on purpose: bloch_point runs about 1.5 min, c1 peaks at about 650 MB
FAULTS = {"bloch_point": {"runtime": 1}, "c1": {"mem_mb": 300}}


def set_resources(faults):
    """``--set-resources`` of the SLURM profile's per-rule resources with ``faults`` over them
    (on the command line the option replaces the profile's list whole)."""
    profile = yaml.safe_load(Path("workflow/profiles/slurm/config.yaml").read_text())
    rules = {r: dict(v) for r, v in profile["set-resources"].items()}
    for rule, res in faults.items():
        rules.setdefault(rule, {}).update(res)
    return ["--set-resources"] + [
        f"{r}:{k}={v}" for r, res in rules.items() for k, v in res.items()
    ]


CANCELLED_RULE = "table2"  # runs about 20 s: cancelled mid-run
CANCEL_AFTER_S = 3


def _running(comment_prefix):
    """SLURM ids of the running jobs whose comment (the executor's ``rule_<name>...``) starts
    with ``comment_prefix``, with their elapsed seconds."""
    out = subprocess.run(
        ["squeue", "-h", "-t", "R", "-o", "%i|%k|%M"], capture_output=True, text=True
    ).stdout
    jobs = []
    for line in out.splitlines():
        job, comment, used = line.split("|")
        if comment.startswith(comment_prefix):
            clock = reversed(used.split("-")[-1].split(":"))  # [days-][hours:]minutes:seconds
            secs = sum(int(x) * 60**i for i, x in enumerate(clock))
            jobs.append((job, secs))
    return jobs


def run_with_cancel(cmd, log, out):
    """Run ``cmd`` and ``scancel`` the first job of :data:`CANCELLED_RULE` that has run
    :data:`CANCEL_AFTER_S` seconds; the run's exit code."""
    with open(log, "w") as f:
        proc = subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT)
        cancelled = None
        while proc.poll() is None:
            if cancelled is None:
                for job, secs in _running(f"rule_{CANCELLED_RULE}"):
                    if secs >= CANCEL_AFTER_S:
                        subprocess.run(["scancel", job], check=True)
                        cancelled = job
                        (out / "cancelled").write_text(job + "\n")
                        break
            time.sleep(1)
        return proc.returncode


def main(out: Path) -> int:
    out.mkdir(parents=True, exist_ok=True)
    start = time.strftime("%Y-%m-%dT%H:%M:%S")
    status = {"run1": run_with_cancel([*SCENE, *set_resources(FAULTS)], out / "run1.log", out)}
    with open(out / "run2.log", "w") as f:
        status["run2"] = subprocess.run(SCENE, stdout=f, stderr=subprocess.STDOUT).returncode
    fields = ",".join(SACCT_FIELDS)
    sacct = subprocess.run(
        ["sacct", "-P", "-n", "-a", "-S", start, "-o", fields], capture_output=True, text=True
    )
    (out / "sacct.txt").write_text(sacct.stdout)
    (out / "status.json").write_text(json.dumps(status) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
