"""Kill a running workflow with SIGKILL mid-job, then resume it with --rerun-incomplete.

A copy of the workflow (workflow/, config/, reference/) runs in a temporary directory with a
scene `resume` whose single target is one `path` run on a coarse mesh (mu_f/mu_s = 2,
L = 2 L_crw, mesh 1 at p = 4 without a bar member: ~15 s). The whole process group (snakemake
and the `wrinkle path` job it started) is killed once the job's log shows the first
bifurcation point (or after 5 s of continuation), i.e. mid-way through the job. The target must
then be absent: outputs are written to a temporary file and renamed into place, so a killed job
leaves no truncated netCDF/JSON under the target name. `snakemake --unlock` (a SIGKILLed
snakemake leaves its lock) followed by `--rerun-incomplete` must finish the job and give a
readable result.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
STEM = "path/mu_ratio~2/growth_ratio~1/width~2"
TARGET = f"results/resume/{STEM}.nc"
JSON = f"results/resume/{STEM}.json"
LOG = f"results/resume/logs/{STEM}.log"
# merged over config/config.yaml (snakemake merges nested mappings key by key)
SCENE = "scene: resume\npath:\n  discretisation: 1p4\n  bar: none\n"

pytestmark = pytest.mark.skipif(
    shutil.which("wrinkle") is None, reason="the workflow's shell commands need `wrinkle`"
)


def snakemake(*args):
    return [sys.executable, "-m", "snakemake", *args]


@pytest.fixture
def workdir(tmp_path):
    for d in ("workflow", "config", "reference"):
        shutil.copytree(ROOT / d, tmp_path / d)
    (tmp_path / "resume.yaml").write_text(SCENE)
    return tmp_path


def test_killed_path_job_resumes(workdir):
    run = snakemake(TARGET, "-c1", "--configfile", "resume.yaml")
    log = workdir / LOG
    with open(workdir / "first_run.txt", "w") as out:
        proc = subprocess.Popen(
            run, cwd=workdir, stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )
        try:
            # mid-way: the first bifurcation point is logged, or 5 s of continuation
            deadline, started = time.monotonic() + 180, None
            while time.monotonic() < deadline and proc.poll() is None:
                if log.exists():
                    started = started or time.monotonic()
                    if "B1:" in log.read_text() or time.monotonic() - started > 5:
                        break
                time.sleep(0.2)
            running = proc.poll() is None
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    first = (workdir / "first_run.txt").read_text()
    partial = log.read_text() if log.exists() else "(no job log)"
    assert running and log.exists(), f"the job was not caught mid-way:\n{first}\n{partial}"
    assert not (workdir / TARGET).exists(), "a killed job left its netCDF under the target name"
    assert not (workdir / JSON).exists(), "a killed job left its JSON under the target name"

    # A SIGKILLed snakemake leaves its lock behind: unlock, then resume.
    p = subprocess.run(
        snakemake("--unlock", "--configfile", "resume.yaml"),
        cwd=workdir,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    p = subprocess.run(
        run + ["--rerun-incomplete"], cwd=workdir, capture_output=True, text=True, timeout=600
    )
    assert p.returncode == 0, p.stdout + p.stderr

    with xr.open_dataset(workdir / TARGET) as ds:
        for var in ("g_f", "branch", "bif_g_f", "bif_label", "obs_pattern"):
            assert var in ds, var
        assert ds.sizes["point"] > 0 and ds.sizes["bifurcation"] >= 1
    summary = json.loads((workdir / JSON).read_text())
    assert summary["bifurcation_points"][0]["label"] == "B1"
    assert (workdir / f"results/resume/benchmarks/{STEM}.tsv").exists()
