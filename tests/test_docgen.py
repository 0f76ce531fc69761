"""The generated documentation (wrinkle.docgen) and the run record (wrinkle.runrecord): every
number comes from a stored output, a stale or unsourced block is found, a recorded run is a
copy of a finished one."""

import json
import os
import time

import pytest

from wrinkle import docgen, runrecord
from wrinkle.verify.report import CLAIM, DIFFERS, REPRODUCED, UNRESOLVED, Row, write


def _report_rows():
    return [
        Row("critical.eps_cr.mu1.rg1", "Biot strain", 0.458, 0.4571, DIFFERS, error_bar=1e-6),
        Row("fe.table2.rg2.065.g_f_cr", "Table 2 g_f", 0.409, 0.40901, REPRODUCED),
        Row("phase.differential.kink.mu10", "Fig 8 kink", 6.055, 6.059, UNRESOLVED),
        Row("multistability.L5.search", "Fig 9 quintupling", "quoted", "-", CLAIM),
        Row("limit.g2_exact_solver", "a limit", 1.0, 1.0, REPRODUCED, against="reference"),
    ]


def _finished_run(root, scene="t", seconds=(12.5, 3.0)):
    d = root / "results" / scene
    write(_report_rows(), d / "verification.md", d / "verification.nc", {"scene": scene})
    for name in ("table2.md", "summary.md"):
        (d / name).write_text(f"# {name}\n")
    (d / "figures").mkdir()
    (d / "figures" / "fig8.png").write_bytes(b"png")
    (d / "figures" / "fig8.pdf").write_bytes(b"pdf")
    bench = d / "benchmarks"
    (bench / "fe_width" / "mu_ratio~10").mkdir(parents=True)
    for i, s in enumerate(seconds):
        (bench / "fe_width" / "mu_ratio~10" / f"growth_ratio~{i}.tsv").write_text(
            f"s\th:m:s\n{s}\t0:00:{s}\n"
        )
    (bench / "verify.tsv").write_text("s\th:m:s\n4.0\t0:00:04\n")
    return d


def test_the_run_record_sums_the_job_seconds_per_group_and_counts_this_runs_jobs(tmp_path):
    start = time.time() - 5
    d = _finished_run(tmp_path)
    old = d / "benchmarks" / "verify.tsv"
    os.utime(old, (start - 100, start - 100))  # a job of an earlier invocation
    runrecord.write_record(d, start, start + 65.0, ["/x/bin/snakemake", "-c2"])
    rec = json.loads((d / "run.json").read_text())
    assert rec["groups"] == {
        "fe_width": {"jobs": 2, "job_s": 15.5},
        "verify": {"jobs": 1, "job_s": 4.0},
    }
    assert rec["jobs_run"] == 2 and rec["jobs_in_scene"] == 3 and rec["job_s_in_scene"] == 19.5
    assert rec["wall_s"] == 65.0 and rec["command"] == "snakemake -c2" and rec["cores"] >= 1
    # a run that ran nothing leaves the record as it is
    assert runrecord.write_record(d, time.time() + 10, time.time() + 11) is None
    assert json.loads((d / "run.json").read_text()) == rec


def test_a_recorded_run_feeds_the_glance_the_rows_and_the_cost(tmp_path):
    d = _finished_run(tmp_path)
    runrecord.write_record(d, time.time() - 30, time.time())
    rec = docgen.record("t", tmp_path)
    assert rec == tmp_path / "docs" / "results" / "t"
    assert sorted(p.name for p in (rec / "figures").iterdir()) == ["fig8.png"]  # PNG only
    assert (rec / "verification.nc").is_file() and (rec / "run.json").is_file()
    (tmp_path / "README.md").write_text(
        "<!-- glance:t -->\n<!-- /glance:t -->\n"
        "<!-- report-rows:t:phase.* -->\n<!-- /report-rows:t:phase.* -->\n"
    )
    stale, missing = docgen.run(write=True, root=tmp_path)
    assert missing == [] and stale == ["README.md", "docs/results/t/README.md"]
    text = (tmp_path / "README.md").read_text()
    fig8 = next(line for line in text.splitlines() if line.startswith("| [Fig 8]"))
    assert "(docs/results/t/figures/fig8.png)" in fig8
    cells = [c.strip() for c in fig8.split("|")]
    assert cells[3:9] == ["1", "0", "0", "1", "0", "0"]  # rows; one unresolved
    assert "`phase.differential.kink.mu10`" in fig8
    fig3 = next(line for line in text.splitlines() if line.startswith("| Fig 3"))
    assert "(differs)" in fig3  # the line's worst row; Fig 3 has no figure recorded: no link
    assert "| 3 | `phase.differential.kink.mu10` | Fig 8 kink | 6.055 | 6.059 |" in text
    cost = (rec / "README.md").read_text()
    assert "3 jobs" in cost and "| `fe_width` | 2 | 16 |" in cost
    assert "built again" not in cost
    assert docgen.run(write=False, root=tmp_path) == ([], [])
    # a report built again from the run's outputs by a later commit says so
    import xarray as xr

    ds = xr.load_dataset(rec / "verification.nc")
    ds.attrs["git_commit"] = "f" * 40
    ds.to_netcdf(rec / "verification.nc")
    docgen.run(write=True, root=tmp_path)
    cost = (rec / "README.md").read_text()
    assert "Its report was built again from this run's outputs at commit `ffffffffffff`" in cost


def test_a_block_without_rows_says_so_and_an_unknown_block_is_an_error(tmp_path):
    _finished_run(tmp_path)
    (tmp_path / "README.md").write_text(
        "<!-- report-rows:t:nothing.* -->\n<!-- /report-rows:t:nothing.* -->\n"
    )
    stale, missing = docgen.run(write=True, root=tmp_path)
    assert stale == ["README.md"] and missing == []
    assert (
        "No row of the recorded `t` report matches `nothing.*`."
        in (tmp_path / "README.md").read_text()
    )
    (tmp_path / "README.md").write_text("<!-- numbers -->\n<!-- /numbers -->\n")
    with pytest.raises(docgen.DocsError, match="unknown generated block 'numbers'"):
        docgen.run(write=False, root=tmp_path)


def test_only_a_finished_run_under_a_scene_name_is_recorded(tmp_path):
    with pytest.raises(docgen.DocsError, match="not a scene name"):
        docgen.record("../x", tmp_path)
    (tmp_path / "results" / "t").mkdir(parents=True)
    with pytest.raises(docgen.DocsError, match="not a finished run: verification.md"):
        docgen.record("t", tmp_path)
    assert not (tmp_path / "docs").exists()
