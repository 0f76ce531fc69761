"""wrinkle.cluster: a job's cost read from SLURM's accounting, and the workflow profile's
resources checked against the recorded cluster run (docs/results/cluster/sacct.txt)."""

from pathlib import Path

import pytest

from wrinkle import cluster

ROOT = Path(__file__).resolve().parents[1]
# sacct -P -n -o JobIDRaw,JobName,Comment,State,ElapsedRaw,MaxRSS,ReqMem,TimelimitRaw
SACCT = """\
7|uuid|rule_path_wildcards_10_1_4|COMPLETED|95||2500M|30
7.batch|batch||COMPLETED|95|10240K||
7.0|uuid||COMPLETED|94|1572864K||
8|uuid|rule_path_wildcards_2.5_0_4|COMPLETED|130||2500M|30
8.0|uuid||COMPLETED|129|1.5G||
9|uuid|rule_c1|FAILED|6||300M|15
9.0|uuid||CANCELLED by 0|5|666300K||
10|other||COMPLETED|3||1000M|10
"""


def test_a_jobs_cost_is_its_largest_step_and_its_allocations_time():
    costs = cluster.parse_sacct(SACCT)
    assert set(costs) == {"path", "c1"}  # job 10 is no job of the workflow
    path = costs["path"]
    assert path.jobs == 2 and path.failed == []
    assert path.peak_rss_mb == pytest.approx(1.5 * 1024)  # 1572864K = 1.5G = 1536 MB
    assert path.longest_s == 130 and path.asked_mem_mb == 2500 and path.asked_runtime_min == 30
    assert costs["c1"].jobs == 0 and costs["c1"].failed == ["FAILED"]


def test_resources_below_the_measured_cost_with_the_margins_are_named():
    costs = cluster.parse_sacct(SACCT)
    assert cluster.check(costs) == []  # 2500 >= 1.5 x 1536, 30 min >= 2 x 130 s
    low = cluster.check(costs, {"path": {"mem_mb": 2000, "runtime": 4}})
    assert low == [
        "path: mem_mb 2000 below 2304 MB (the measured cost with its margin)",
        "path: runtime 4 below 4.333 min (the measured cost with its margin)",
    ]
    assert cluster.check(costs, {"c1": {"mem_mb": 1}}) == []  # no completed c1 job


def test_the_recorded_cluster_run_is_covered_by_the_profiles_resources():
    """Every rule's jobs on the one-node cluster asked for at least their measured peak memory
    and run time with the margins, and so does the workflow profile today: lowering a rule's
    resources below what its jobs were measured to need fails here."""
    record = ROOT / "docs/results/cluster/sacct.txt"
    costs = cluster.parse_sacct(record.read_text())
    assert sum(c.jobs for c in costs.values()) > 10
    assert cluster.check(costs) == []
    assert cluster.check(costs, cluster.profile_resources(ROOT)) == []
