"""What the workflow's jobs cost on a SLURM cluster, from its accounting (``sacct``), and the
check of the workflow profile's per-rule resources against it.

A job's rule is read from its comment, which Snakemake's SLURM executor sets to
``rule_<rule>`` or ``rule_<rule>_wildcards_<values>``; its peak memory is the largest
``MaxRSS`` over its steps, its run time the allocation's ``ElapsedRaw`` (seconds). A rule's
profile resources pass when ``mem_mb >= MEM_MARGIN * peak`` and ``runtime >= TIME_MARGIN *
longest`` over its completed jobs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

#: the ``sacct --parsable2 -o`` fields :func:`parse_sacct` reads, in this order
SACCT_FIELDS = (
    "JobIDRaw",
    "JobName",
    "Comment",
    "State",
    "ElapsedRaw",
    "MaxRSS",
    "ReqMem",
    "TimelimitRaw",
)
MEM_MARGIN = 1.5
TIME_MARGIN = 2.0
_UNITS = {"K": 1 / 1024, "M": 1.0, "G": 1024.0, "T": 1024.0**2}


@dataclass
class RuleCost:
    """One rule's completed jobs on the cluster: how many, the peak resident memory [MB], the
    longest and the summed run time [s], and the largest memory [MB] and time limit [min] they
    asked for; the states of its jobs that did not complete."""

    jobs: int = 0
    peak_rss_mb: float = 0.0
    longest_s: float = 0.0
    total_s: float = 0.0
    asked_mem_mb: float = 0.0
    asked_runtime_min: float = 0.0
    failed: list[str] = field(default_factory=list)


def rss_mb(text: str) -> float:
    """A ``MaxRSS`` or ``ReqMem`` value (``312456K``, ``1.2G``, ``1000Mn``, ``0``, empty) in
    MB."""
    text = text.strip().rstrip("nc")
    if not text:
        return 0.0
    if text[-1] in _UNITS:
        return float(text[:-1]) * _UNITS[text[-1]]
    return float(text) / 1024**2  # bytes


def rule_of(comment: str) -> str | None:
    """The rule of a job from the executor's comment (None for a job it did not submit)."""
    if not comment.startswith("rule_"):
        return None
    return comment.removeprefix("rule_").split("_wildcards_")[0]


def parse_sacct(text: str) -> dict[str, RuleCost]:
    """Per rule, the cost of its jobs in ``sacct -P -n -o`` output of :data:`SACCT_FIELDS`
    (allocation rows and their step rows ``<id>.batch``, ``<id>.0``, ...)."""
    jobs: dict[str, dict] = {}
    steps: dict[str, float] = {}
    for line in text.splitlines():
        if not line.strip():
            continue
        row = dict(zip(SACCT_FIELDS, line.split("|"), strict=True))
        job, _, step = row["JobIDRaw"].partition(".")
        if step:
            steps[job] = max(steps.get(job, 0.0), rss_mb(row["MaxRSS"]))
        else:
            jobs[job] = row
    costs: dict[str, RuleCost] = {}
    for job, row in jobs.items():
        rule = rule_of(row["Comment"])
        if rule is None:
            continue
        cost = costs.setdefault(rule, RuleCost())
        if row["State"] != "COMPLETED":
            cost.failed.append(row["State"])
            continue
        cost.jobs += 1
        cost.peak_rss_mb = max(cost.peak_rss_mb, steps.get(job, 0.0), rss_mb(row["MaxRSS"]))
        cost.longest_s = max(cost.longest_s, float(row["ElapsedRaw"] or 0))
        cost.total_s += float(row["ElapsedRaw"] or 0)
        cost.asked_mem_mb = max(cost.asked_mem_mb, rss_mb(row["ReqMem"]))
        cost.asked_runtime_min = max(cost.asked_runtime_min, float(row["TimelimitRaw"] or 0))
    return dict(sorted(costs.items()))


def profile_resources(root: Path) -> dict[str, dict]:
    """Per rule listed in the SLURM profile's ``set-resources``
    (``workflow/profiles/slurm/config.yaml``), its ``runtime`` [min] and ``mem_mb`` where
    given."""
    rules = yaml.safe_load((root / "workflow/profiles/slurm/config.yaml").read_text())
    return {
        rule: {k: float(v) for k, v in res.items() if k in ("runtime", "mem_mb")}
        for rule, res in (rules.get("set-resources") or {}).items()
    }


def _short(rule, what, asked, need, unit):
    return f"{rule}: {what} {asked:g} below {need:.4g} {unit} (the measured cost with its margin)"


def check(costs: dict[str, RuleCost], resources: dict[str, dict] | None = None) -> list[str]:
    """One line per rule whose resources are below its measured cost times the margins
    (:data:`MEM_MARGIN`, :data:`TIME_MARGIN`): with ``resources`` (:func:`profile_resources`)
    the rules listed there, else what every rule's jobs asked for on the cluster."""
    bad = []
    for rule, cost in costs.items():
        if not cost.jobs or (resources is not None and rule not in resources):
            continue
        asked = {"mem_mb": cost.asked_mem_mb, "runtime": cost.asked_runtime_min}
        if resources is not None:
            asked = resources[rule]
        mem, runtime = asked.get("mem_mb"), asked.get("runtime")
        if mem is not None and mem < MEM_MARGIN * cost.peak_rss_mb:
            bad.append(_short(rule, "mem_mb", mem, MEM_MARGIN * cost.peak_rss_mb, "MB"))
        if runtime is not None and 60 * runtime < TIME_MARGIN * cost.longest_s:
            bad.append(_short(rule, "runtime", runtime, TIME_MARGIN * cost.longest_s / 60, "min"))
    return bad


def table(costs: dict[str, RuleCost]) -> str:
    """The markdown table of each rule's measured cost against what its jobs asked for."""
    lines = [
        "| rule | jobs | peak RSS [MB] | longest [s] | mem_mb asked | runtime asked [min] |",
        "|---|---|---|---|---|---|",
    ]
    for rule, c in costs.items():
        if c.jobs:
            lines.append(
                f"| `{rule}` | {c.jobs} | {c.peak_rss_mb:.0f} | {c.longest_s:.0f} | "
                f"{c.asked_mem_mb:.0f} | {c.asked_runtime_min:.0f} |"
            )
    return "\n".join(lines) + "\n"
