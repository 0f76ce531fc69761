"""The report's row model and its one status decision (wrinkle.verify.report)."""

import re

import numpy as np
import pytest

from wrinkle.verify.report import (
    CLAIM,
    DIFFERS,
    NOT_REPRODUCED,
    REPRODUCED,
    STATUSES,
    STRADDLES,
    UNRESOLVED,
    Printed,
    Row,
    by_agreement,
    by_error,
    by_value,
    by_verdict,
    check_ids,
    counts,
    load_paper_values,
    markdown,
    printed_tolerance,
    reviewer_summary,
    worst,
    write,
)


def test_tolerance_from_the_printed_digits(tmp_path):
    p = tmp_path / "pv.yaml"
    p.write_text("a: 0.4090\nb: 16\nc: 1.5e-3\nd: [2.065, 6.31]\n")
    pv = load_paper_values(p)
    assert pv["a"] == 0.409 and pv["a"].text == "0.4090"  # the trailing zero is a digit
    assert printed_tolerance(pv["a"]) == pytest.approx(5e-5)
    assert printed_tolerance(pv["b"]) == 0.5
    assert printed_tolerance(pv["c"]) == pytest.approx(5e-5)
    assert [printed_tolerance(x) for x in pv["d"]] == pytest.approx([5e-4, 5e-3])
    assert printed_tolerance(Printed(0.458, "0.458")) == pytest.approx(5e-4)


def test_a_missing_or_malformed_paper_values_file_names_it(tmp_path):
    with pytest.raises(ValueError, match="nope.yaml"):
        load_paper_values(tmp_path / "nope.yaml")
    (tmp_path / "bad.yaml").write_text("a: [1, 2\n")
    with pytest.raises(ValueError, match="bad.yaml"):
        load_paper_values(tmp_path / "bad.yaml")


def test_by_value_reaches_every_numeric_status():
    assert by_value(2.065, 2.0651, 5e-4, 1e-6) == REPRODUCED
    assert by_value(2.065, 2.0632, 5e-4, 1e-9) == DIFFERS  # the Biot threshold at 2.5
    assert by_value(2.065, 2.0642, 5e-4, 1e-3) == UNRESOLVED  # the bar straddles the edge
    assert by_value(2.065, 2.0632, 5e-4, None) == NOT_REPRODUCED  # no error bar
    assert by_value(2.065, 2.0651, 5e-4, None) == REPRODUCED
    assert by_value(2.065, float("nan"), 5e-4, 0.0) == NOT_REPRODUCED


def test_by_agreement_reaches_every_status():
    """Two estimates with bars (Bloch B2 0.2248064 +- 1e-9 against an FE p-family)."""
    ref, tol = 0.2248064, 1e-4 * 0.2248064
    assert by_agreement(ref, 0.2248060, 1e-9, 1.3e-6, tol) == REPRODUCED  # overlap, small bars
    assert by_agreement(ref, 0.2248088, 1e-9, 9.4e-7, tol) == DIFFERS  # 2.4e-6 apart > bars
    assert by_agreement(ref, 0.2249, 1e-9, 1e-4, tol) == UNRESOLVED  # overlap only by width
    assert by_agreement(ref, 0.2249, 1e-9, float("inf"), tol) == UNRESOLVED  # no FE bar
    assert by_agreement(ref, float("nan"), 1e-9, 1e-6, tol) == NOT_REPRODUCED


def test_by_verdict_the_two_finest_levels_decide():
    assert by_verdict(True, {3: True}) == REPRODUCED
    assert by_verdict(True, {3: False}) == NOT_REPRODUCED  # one level: not strong enough
    assert by_verdict(True, {3: False, 4: False}) == DIFFERS
    assert by_verdict(True, {3: False, 4: False}, can_differ=False) == NOT_REPRODUCED
    assert by_verdict(True, {3: True, 4: False}) == UNRESOLVED
    assert by_verdict(True, {2: True, 3: False, 4: False}) == DIFFERS  # level 2 does not count
    assert by_verdict(True, {3: None, 4: True}) == REPRODUCED  # a level without a verdict
    assert by_verdict(True, {}) == NOT_REPRODUCED


def test_by_error_and_worst():
    assert by_error(1e-5, 1e-4) == REPRODUCED and by_error(-2e-4, 1e-4) == DIFFERS
    assert by_error(None, 1e-4) == DIFFERS
    assert worst([REPRODUCED, UNRESOLVED, NOT_REPRODUCED]) == NOT_REPRODUCED
    assert worst([REPRODUCED, UNRESOLVED, DIFFERS]) == DIFFERS
    assert worst([REPRODUCED, UNRESOLVED]) == UNRESOLVED and worst([]) == REPRODUCED


def test_a_row_refuses_an_unknown_status_or_reference():
    with pytest.raises(ValueError, match="pass"):
        Row("a", "q", 1, 1, "pass")
    with pytest.raises(ValueError, match="closed form"):
        Row("a", "q", 1, 1, REPRODUCED, against="closed form")


def _rows():
    return [
        Row("a", "a reproduced", 1.0, 1.0, REPRODUCED),
        Row("b", "b claim", "quoted", "-", CLAIM, note="quoted; more"),
        Row("c", "c reference", 0.0, 3.0, DIFFERS, against="reference", note="x" * 300),
        Row("d", "d differs", "yes", "no", DIFFERS, evidence=["#a", "file.json: 0.25"]),
        Row("e", "e unresolved", 1.0, 1.1, UNRESOLVED),
    ]


def test_the_reviewer_summary_lists_every_row_not_reproduced_defects_first():
    body = [
        line for line in reviewer_summary(_rows()) if line.startswith("| ") and "---" not in line
    ]
    assert [line.split(" | ")[0] for line in body[1:]] == ["| 3", "| 4", "| 5", "| 2"]
    assert "| #1; file.json: 0.25 |" in body[2]  # evidence ids resolved to row numbers
    assert body[1].endswith("... |") and len(body[1]) < 260


def test_counts_and_defects():
    c = counts(_rows())
    assert [c[s] for s in STATUSES] == [1, 2, 1, 0, 1] and c["defects"] == 1


def test_dangling_or_duplicate_ids_are_refused():
    rows = _rows()
    rows[3].evidence.append("#zz")
    with pytest.raises(ValueError, match="#zz"):
        check_ids(rows)
    with pytest.raises(ValueError, match="duplicate"):
        check_ids(_rows() + [Row("a", "again", 1, 1, REPRODUCED)])


def KIND_WORDS(kinds):  # noqa: N802 (the report's words for each kind of reference)
    from wrinkle.verify.report import _KINDS

    return [_KINDS[k] for k in kinds]


def test_the_report_states_the_vocabulary_and_its_counts(tmp_path):
    md = markdown(_rows(), "t")
    first = md.splitlines()[2]
    assert first.startswith("5 findings: against the paper ")
    assert "against closed forms, exact solutions and second methods " in first
    assert "1 defects" in first
    kinds = {r.against for r in _rows()}
    assert sum(int(re.search(rf"{k} (\d+) \(", first).group(1)) for k in KIND_WORDS(kinds)) == 5
    for s in STATUSES:
        assert f"- `{s}`:" in md
    c = write(_rows(), tmp_path / "v.md", tmp_path / "v.nc", {"scene": "t"})
    assert c["defects"] == 1
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "v.nc")
    assert list(ds.status.values) == [r.status for r in _rows()]
    assert ds.attrs["count_differs"] == 2 and np.isnan(ds.error_bar.values[0])


def test_nothing_is_written_when_a_row_is_broken(tmp_path):
    rows = _rows()
    rows[0].evidence.append("#missing")
    with pytest.raises(ValueError):
        write(rows, tmp_path / "v.md", tmp_path / "v.nc", {})
    assert not list(tmp_path.iterdir())


def test_the_docs_counts_come_from_the_report(tmp_path):
    from wrinkle import docgen
    from wrinkle.verify.readme import count_block
    from wrinkle.verify.report import dataset

    block = count_block(dataset(_rows()), "t")
    assert (
        "5 findings: 1 reproduced, 2 differs, 1 unresolved, 0 not reproduced, 1 claim; 1 defects"
        in block
    )
    write(_rows(), tmp_path / "results/t/v.md", tmp_path / "results/t/verification.nc", {})
    readme = tmp_path / "README.md"
    readme.write_text(
        "a\n<!-- verification-counts:t -->\nold\n<!-- /verification-counts:t -->\nb\n"
    )
    assert docgen.run(write=False, root=tmp_path) == (["README.md"], [])  # stale, not written
    assert "old" in readme.read_text()
    assert docgen.run(write=True, root=tmp_path) == (["README.md"], [])
    new = readme.read_text()
    assert "old" not in new and block in new and new.endswith("b\n")
    assert docgen.run(write=False, root=tmp_path) == ([], [])
    readme.write_text("<!-- verification-counts:u -->\n<!-- /verification-counts:u -->\n")
    stale, missing = docgen.run(write=True, root=tmp_path)
    assert (
        stale == [] and len(missing) == 1 and "results/u/verification.nc is missing" in missing[0]
    )


def test_docs_check_fails_on_a_stale_block_in_one_line(tmp_path, monkeypatch, capsys):
    from wrinkle import docgen
    from wrinkle.cli import main

    write(_rows(), tmp_path / "results/t/v.md", tmp_path / "results/t/verification.nc", {})
    (tmp_path / "README.md").write_text(
        "<!-- verification-counts:t -->\nold\n<!-- /verification-counts:t -->\n"
    )
    monkeypatch.setattr(docgen, "ROOT", tmp_path)
    monkeypatch.setattr(docgen.run, "__defaults__", (tmp_path, None, None))
    assert main(["docs", "--check"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "README.md" in err[0] and "run wrinkle docs" in err[0]
    assert main(["docs"]) == 0
    assert main(["docs", "--check"]) == 0


def test_no_computed_result_is_typed_into_the_verify_package():
    """The leading digits of results other stages compute (Biot thresholds, c1 sign change,
    meeting point, Table 2 widths and points, path points) must not appear as literals."""
    import re
    from pathlib import Path

    import wrinkle.verify

    computed = ["2.0632", "6.0590", "1.7785", "1.7517", "5.3856", "0.57086", "67.539", "81.047"]
    computed += ["104.23", "0.40850", "0.2493", "0.2416", "0.2571", "0.2474", "4.3775"]
    src = Path(wrinkle.verify.__file__).parent
    for f in src.glob("*.py"):
        text = f.read_text()
        for c in computed:
            assert not re.search(rf"(?<![\d.]){re.escape(c)}", text), f"{f.name} types {c}"


def test_the_html_report_is_one_page_with_every_row_and_the_unreproduced_first(tmp_path):
    from wrinkle.cli import main

    nc = tmp_path / "v.nc"
    write(_rows(), tmp_path / "v.md", nc, {"scene": "t"})
    assert main(["verification-html", "--report", str(nc), "--out", str(tmp_path / "v.html")]) == 0
    page = (tmp_path / "v.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and "scene <code>t</code>" in page
    assert "5 rows: 1 reproduced, 2 differs, 1 unresolved, 0 not reproduced, 1 claim" in page
    first, everything = page.split("<h2>All rows</h2>")
    assert first.count("<tr style=") == 4 and everything.count("<tr style=") == 5
    assert first.index("c reference") < first.index("e unresolved") < first.index("b claim")
    assert all(q in everything for q in ("a reproduced", "b claim", "d differs"))


def test_each_figure_gets_a_page_of_its_rows_worst_first(tmp_path):
    from wrinkle.cli import main
    from wrinkle.verify.figures import FIGURES, slug

    rows = [
        Row("fe.table2.a", "table 2 a", 1.0, 1.0, REPRODUCED),
        Row("fe.table2.b", "table 2 b", 1.0, 2.0, DIFFERS),
        Row("phase.differential.x", "fig 8 x", "yes", "no", UNRESOLVED),
        Row("accuracy.other", "no figure's", 1.0, 1.0, REPRODUCED),
    ]
    nc = tmp_path / "v.nc"
    write(rows, tmp_path / "v.md", nc, {"scene": "t"})
    out = tmp_path / "pages"
    assert main(["verification-html", "--report", str(nc), "--figures-dir", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{slug(f.key)}.html" for f in FIGURES)
    table2 = (out / "table-2.html").read_text()
    assert "2 rows: 1 reproduced, 1 differs" in table2
    assert table2.index("table 2 b") < table2.index("table 2 a")  # the differing row first
    assert "fig 8 x" in (out / "fig-8.html").read_text() and "fig 8 x" not in table2
    assert "computes none of its rows" in (out / "fig-9.html").read_text()
    assert not any("no figure's" in p.read_text() for p in out.iterdir())


def test_the_html_verb_needs_an_output(tmp_path, capsys):
    from wrinkle.cli import main

    nc = tmp_path / "v.nc"
    write(_rows(), tmp_path / "v.md", nc, {"scene": "t"})
    with pytest.raises(SystemExit) as exc:
        main(["verification-html", "--report", str(nc)])
    assert "give --out, --figures-dir or both" in str(exc.value)


def test_a_differing_row_says_which_tolerance_it_fails():
    paper = Printed(0.4090, "0.4090")
    tol = printed_tolerance(paper)  # 5e-5

    def row(ours, bar, stated):
        r = Row("x", "q", paper, ours, by_value(paper, ours, tol, bar), tol=tol)
        r.error, r.error_bar, r.stated_tol = ours - paper, bar, stated
        return r

    weak = row(0.4105, 1e-5, 0.002)  # 1.5e-3 off: beyond the digits, within 0.002
    strong = row(0.4120, 1e-5, 0.002)  # 3e-3 off: beyond the stated accuracy
    straddles = row(0.4105, 6e-4, 0.002)  # |error| + bar = 2.1e-3 > 0.002 > |error| - bar
    bar_decides = row(0.4120, 6e-4, 0.002)  # |error| - bar = 2.4e-3 > 0.002
    unstated = row(0.4105, 1e-5, None)
    assert [r.status for r in (weak, strong, straddles, bar_decides, unstated)] == [DIFFERS] * 5
    assert straddles.beyond == STRADDLES and not straddles.within_stated
    assert weak.beyond == "printed digits" and weak.within_stated
    assert strong.beyond == "stated accuracy" and not strong.within_stated
    assert bar_decides.beyond == "stated accuracy"
    assert unstated.beyond == "printed digits" and not unstated.within_stated
    assert row(0.40902, 1e-6, 0.002).beyond == ""  # reproduced: no tolerance failed
    assert counts([weak, strong, unstated])["within_stated"] == 1
    mesh = row(0.4105, 1e-5, None)
    mesh.against = "mesh"  # our own other discretisation: no printed digits to fail
    assert mesh.status == DIFFERS and mesh.beyond == ""


def test_paper_numbers_print_with_the_papers_digits():
    from wrinkle.verify.report import fmt, fmt_like

    paper = Printed(0.4090, "0.4090")
    assert fmt(paper) == "0.4090" and fmt_like(0.409612345, paper) == "0.409612"
    assert fmt_like(0.5, Printed(16, "16")) == "0.50" and fmt_like(0.5, 1.0) == "0.5"


def test_the_report_has_a_summary_and_a_section_per_figure_with_short_cells(tmp_path):
    import xarray as xr

    paper = Printed(0.4090, "0.4090")
    rows = [
        Row(
            "fe.table2.rg2.g_f_cr",
            "Table 2 g_f",
            paper,
            0.4105,
            DIFFERS,
            tol=5e-5,
            stated_tol=0.002,
            error=0.0015,
            error_bar=1e-5,
            note="n" * 400,
        ),
        Row("fe.table2.rg2.width", "Table 2 L", 1.0, 1.0, REPRODUCED, tol=0.5),
        Row("critical.eps_cr.mu1.rg1", "eps", 0.458, 0.4581, REPRODUCED, tol=5e-4),
        Row(
            "c1.ref",
            "c1 vs a closed form",
            1.0,
            1.0,
            REPRODUCED,
            against="reference",
            evidence=["file.json: " + "1.0 " * 120],
        ),
        Row("accuracy.other", "no figure's", 1.0, 1.0, REPRODUCED),
    ]
    md = markdown(rows, "t")
    assert md.splitlines()[2].startswith(
        "5 findings: against the paper 4 (3 reproduced, 1 differs; 1 of the 1 differing only "
        "beyond the printed digits, within the paper's stated accuracy); against closed forms"
    )
    # the summary in words: what reproduces, each finding that differs, what stays open
    assert "- **What reproduces**: 3 of the 4 findings against the paper and the literature; " in md
    assert "1 of the 1 checks against closed forms" in md
    assert "- **What differs** (1; 1 of them only beyond the printed digits" in md
    assert "  - #1 Table 2 g_f: ours 0.410500 against 0.4090, beyond the printed digits." in md
    assert "- [Table 2](#table-2-fe-flat-path-bifurcations-at-mu_fmu_s--25): 2 rows" in md
    assert "worst: #1 Table 2 g_f (differs (beyond the printed digits))" in md
    sections = [line for line in md.splitlines() if line.startswith("## ")]
    assert sections[2:] == [
        "## Fig 3: critical strain and width against mu_f/mu_s, uniform growth",
        "## Fig 6: super/subcritical boundary (c1 = 0)",
        "## Table 2: FE flat-path bifurcations at mu_f/mu_s = 2.5",
        "## Other rows: accuracy studies and limits",
    ]
    table2 = md.split("## Table 2")[1].split("## Other")[0]
    assert (
        "| 0.4090 | 0.410500 |" in table2
        and "| 5e-05 | 0.002 | differs (beyond the printed digits)" in table2
    )
    assert "- #1 `fe.table2.rg2.g_f_cr`: " + "n" * 400 in table2  # the note in the details
    cells = [c for line in md.splitlines() if line.startswith("|") for c in line.split(" | ")]
    assert max(len(c) for c in cells) <= 300
    assert "Evidence: file.json: 1.0 1.0" in md.split("## Fig 6")[1]  # a long one, in full
    write(rows, tmp_path / "v.md", tmp_path / "v.nc", {"scene": "t"})
    ds = xr.open_dataset(tmp_path / "v.nc")
    assert list(ds.figure.values) == ["Table 2", "Table 2", "Fig 3", "Fig 6", ""]
    assert float(ds.tolerance[0]) == 5e-5 and float(ds.stated_accuracy[0]) == 0.002
    assert np.isnan(float(ds.stated_accuracy[1])) and str(ds.reference.values[0]) == "0.4090"
    assert str(ds.beyond.values[0]) == "printed digits" and str(ds.note.values[0]) == "n" * 400


def test_an_evidence_row_is_shown_but_not_counted_as_a_finding():
    """A per-point check of a threshold (or the same number by a second route) is evidence
    of the finding it supports: in its section, marked, and out of the counts."""
    rows = [
        Row("phase.uniform.doubling", "threshold", 2.5, "in (3.5, 5]", DIFFERS),
        Row("path.mu2.75.doubling", "at 2.75", "yes", "no", DIFFERS),
        Row("path.mu10.doubling", "at 10", "yes", "yes", REPRODUCED),
    ]
    for r in rows[1:]:
        r.evidence_of = "phase.uniform.doubling"
    c = counts(rows)
    assert c[DIFFERS] == 1 and c[REPRODUCED] == 0 and c["evidence_rows"] == 2
    md = markdown(rows, "t")
    first = md.splitlines()[2]
    assert first.startswith("1 findings: against the paper 1 (1 differs)")
    assert "and 2 rows of evidence of other rows (not counted)" in first
    assert "| differs (evidence of #1) |" in md
    reviewer = md.split("## For the reviewer")[1].split("\n## ")[0]
    assert "at 2.75" not in reviewer  # the reviewer's table lists findings
