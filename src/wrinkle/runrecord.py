"""The run record of a scene: what ran, where, how long (``results/<scene>/run.json``).

Written by the workflow at the end of every successful run (``onsuccess`` in
``workflow/Snakefile``), read by ``wrinkle docs`` to generate the cost of a scene into the
documentation (never typed). The record holds the commit, the CPU model and core count, the
start and end (UTC, ISO 8601), the wall time in seconds, the number of jobs that ran in this
invocation and, for every group of jobs (a rule, or a rule family: the first path component
of its ``benchmark:`` files under ``results/<scene>/benchmarks/``), the number of its jobs in
the scene and their summed job seconds (the jobs of earlier invocations included). A run
that ran no job (nothing to be done) leaves an existing record as it is.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import os
import platform
from pathlib import Path

from wrinkle import __version__
from wrinkle.io import git_commit, write_text


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``; the platform's processor string elsewhere)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _group_of(bench: Path, root: Path) -> str:
    """The group of a benchmark file: its first path component below ``root``
    (``fe_width/mu_ratio~10/...tsv`` -> ``fe_width``), or its stem (``table2.tsv``)."""
    rel = bench.relative_to(root)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def job_seconds(bench_root: Path, since: float | None = None) -> tuple[dict, int]:
    """``({group: {"jobs": n, "job_s": seconds}}, ran)``: every benchmark file under
    ``bench_root`` summed per group (column ``s`` of Snakemake's benchmark TSV), and the number
    of them written at or after ``since`` (a POSIX time: the jobs of this invocation)."""
    groups: dict[str, dict] = {}
    ran = 0
    for f in sorted(bench_root.rglob("*.tsv")) if bench_root.is_dir() else []:
        try:
            with f.open() as fh:
                rows = list(csv.DictReader(fh, delimiter="\t"))
            seconds = sum(float(r["s"]) for r in rows) / max(1, len(rows))
        except (OSError, KeyError, ValueError):
            continue
        r = groups.setdefault(_group_of(f, bench_root), {"jobs": 0, "job_s": 0.0})
        r["jobs"] += 1
        r["job_s"] = round(r["job_s"] + seconds, 3)
        if since is not None and f.stat().st_mtime >= since:
            ran += 1
    return dict(sorted(groups.items())), ran


def _iso(t: float) -> str:
    return _dt.datetime.fromtimestamp(t, _dt.UTC).isoformat(timespec="seconds")


def record(scene_dir, start: float, end: float, argv=None) -> dict | None:
    """The run record of the scene under ``scene_dir`` for a run from ``start`` to ``end``
    (POSIX times), or ``None`` if no job ran in it."""
    scene_dir = Path(scene_dir)
    groups, ran = job_seconds(scene_dir / "benchmarks", since=start)
    if ran == 0:
        return None
    return {
        "scene": scene_dir.name,
        "wrinkle_version": __version__,
        "git_commit": git_commit(),
        "cpu_model": cpu_model(),
        "cores": os.cpu_count(),
        "start": _iso(start),
        "end": _iso(end),
        "wall_s": round(end - start, 1),
        "jobs_run": ran,
        "jobs_in_scene": sum(r["jobs"] for r in groups.values()),
        "job_s_in_scene": round(sum(r["job_s"] for r in groups.values()), 1),
        "command": " ".join([Path(argv[0]).name, *argv[1:]]) if argv else None,
        "groups": groups,
    }


def write_record(scene_dir, start: float, end: float, argv=None) -> Path | None:
    """Write :func:`record` to ``scene_dir/run.json`` (atomically); ``None`` if no job ran."""
    rec = record(scene_dir, start, end, argv)
    if rec is None:
        return None
    return write_text(json.dumps(rec, indent=1) + "\n", Path(scene_dir) / "run.json")
