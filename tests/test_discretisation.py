"""The discretisation study: errors against the reference family's extrapolation, the
cheapest candidate within the target, and its command's bad input."""

import json

import numpy as np
import pytest

from wrinkle.cli import main
from wrinkle.path.discretisation import choose, point_label, study

POINT = {"mu_ratio": 10.0, "growth_ratio": 1.0, "width_over_lcrw": 4.0}


def _family(name, members, refs=None):
    """A family study as ``wrinkle convergence --members`` writes it: ``members`` is
    ``[(label, runtime, {quantity: (g_f, mode)})]``; ``refs``: ``{quantity: (extrapolated,
    bar)}`` (the reference family's)."""
    names = list(dict.fromkeys(q for _, _, qs in members for q in qs))
    points = []
    for q in names:
        ext, bar = (refs or {}).get(q, (None, None))
        points.append(
            {
                "name": q,
                "mode": [qs.get(q, (None, None))[1] for _, _, qs in members],
                "g_f": [qs.get(q, (None, None))[0] for _, _, qs in members],
                "g_f_extrapolated": ext,
                "error_bar": bar,
            }
        )
    return {
        **POINT,
        "family": name,
        "members": [
            {"label": lab, "degree": 5, "per_wave": 4, "film_rows": 2, "runtime_s": t, "dofs": 1}
            for lab, t, _ in members
        ],
        "points": points,
        "folds": [],
        "other_children": [],
    }


def _studies(b2_mode_of_wave4="period-doubling"):
    s, d = "sinusoidal", "period-doubling"
    ref = _family(
        "p6",
        [
            ("3p4", 50, {"B1": (0.1, s), "B2": (0.2002, d), "B3": (0.3, d)}),
            ("3p5", 80, {"B1": (0.1, s), "B2": (0.20002, d), "B3": (0.3, d)}),
            ("3p6", 120, {"B1": (0.1, s), "B2": (0.200002, d), "B3": (0.3, d)}),
        ],
        {"B1": (0.1, 1e-6), "B2": (0.2, 2e-4), "B3": (0.3, 5e-4)},
    )
    h = _family(
        "h",
        [
            ("2p3", 10, {"B1": (0.1001, s), "B2": (0.21, d)}),
            ("3p3", 20, {"B1": (0.10001, s), "B2": (0.2004, d)}),
            ("4p3", 40, {"B1": (0.100001, s), "B2": (0.20005, d), "B3": (0.30003, d)}),
        ],
    )
    wave = _family(
        "p5wave",
        [
            ("wave4p5", 15, {"B1": (0.1, s), "B2": (0.2001, b2_mode_of_wave4), "B3": (0.3, d)}),
            ("wave5p5", 25, {"B1": (0.1, s), "B2": (0.20001, d), "B3": (0.3, d)}),
            ("wave6p5", 35, {"B1": (0.1, s), "B2": (0.200001, d), "B3": (0.3, d)}),
        ],
    )
    return {(point_label(f), f["family"]): f for f in (ref, h, wave)}


def test_the_cheapest_candidate_within_the_target_is_chosen():
    ds = study(_studies())
    assert list(ds.quantity.values) == ["B1", "B2", "B3"]
    j = list(ds.candidate.values).index("3p3")
    assert ds.rel_error.values[0, j, 1] == pytest.approx(2e-3)
    assert np.isnan(ds.rel_error.values[0, j, 2])  # it did not reach B3
    got = choose(ds, 1e-3)
    # wave4p5: 5e-4 + the reference's 2e-4 at B2; 4p3 (2.5e-4 + 2e-4) costs more; 3p3 is off
    # by 2e-3 at B2 and never reaches B3
    assert got["chosen"] == "wave4p5" and got["worst"] == pytest.approx(7e-4)
    assert got["undecidable"] == [] and got["cost_s"] == 15
    assert got["per_candidate"]["3p3"]["worst"] == np.inf
    assert got["per_candidate"]["4p3"]["worst"] == pytest.approx(6e-4)
    # another instability at B2 is no error to compare: wave4p5 misses B2, the next is chosen
    got = choose(study(_studies(b2_mode_of_wave4="anti-symmetric")), 1e-3)
    assert got["per_candidate"]["wave4p5"]["worst"] == np.inf
    assert got["chosen"] == "wave5p5"
    # at 1e-4 the reference's bars of B2 (2e-4) and B3 (5e-4) cannot decide: nothing is
    # chosen, and the cheapest within it on B1 alone is reported
    got = choose(ds, 1e-4)
    assert got["chosen"] is None and got["on_decidable"] == "wave4p5"
    assert got["undecidable"] == [("mu10_rg1_L4", "B2"), ("mu10_rg1_L4", "B3")]


def test_the_study_command_writes_the_dataset_and_refuses_what_is_not_a_family(tmp_path, capsys):
    files = []
    for k, f in enumerate(_studies().values()):
        files.append(tmp_path / f"f{k}.json")
        files[-1].write_text(json.dumps(f))
    out = tmp_path / "study.nc"
    rc = main(["discretisation-study", "--families", *map(str, files), "--out", str(out), "--json"])
    assert rc == 0 and json.loads(capsys.readouterr().out)["chosen"] == "wave4p5"
    assert out.exists()
    x = tmp_path / "x.nc"
    rc = main(["discretisation-study", "--families", str(files[1]), "--out", str(x)])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "no 'p6' family" in err
    (tmp_path / "bad.json").write_text(json.dumps({"points": []}))
    rc = main(["discretisation-study", "--families", str(tmp_path / "bad.json"), "--out", "y.nc"])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "--families: not a family study" in err
    assert not x.exists()


def test_the_study_figure_is_in_the_house_style(tmp_path, monkeypatch):
    """Error against run time per family, one panel per kind of quantity, drawn strictly."""
    from wrinkle import io, plots
    from wrinkle.plots.discretisation import plot

    monkeypatch.setattr(plots, "STRICT", True)
    io.write_dataset(study(_studies()), tmp_path / "study.nc")
    files = plot(tmp_path / "study.nc", tmp_path / "study")
    assert all(f.exists() for f in map(type(tmp_path), files))


def test_a_recorded_study_renders_its_choice_and_the_old_discretisations_errors(tmp_path):
    """`wrinkle docs --record-study discretisation` copies the study from results/paper; its
    block names the chosen candidate and prints the 16-node level 3's errors beside it."""
    from wrinkle import docgen, io

    src = tmp_path / "results" / "paper" / "accuracy"
    src.mkdir(parents=True)
    ds = study(_studies())
    with pytest.raises(docgen.DocsError, match="no finished discretisation study"):
        docgen.record_study("discretisation", tmp_path)
    io.write_dataset(ds, src / "discretisation.nc")
    (src / "discretisation.json").write_text(json.dumps(choose(ds, 1e-3)))
    (src / "discretisation.png").write_bytes(b"png")
    with pytest.raises(docgen.DocsError, match="not one of"):
        docgen.record_study("elsewhere", tmp_path)
    docgen.record_study("discretisation", tmp_path)
    text = docgen.gen_discretisation(tmp_path)
    assert "Chosen: **`wave4p5`**" in text
    assert "| **`wave4p5`** | p5wave | 5 | 4 | 2 | 1 | 15 | 7.0e-04 |" in text
    assert "| `3p3` | h | 5 | 4 | 2 | 1 | 20 | misses a quantity |" in text  # (the fixture: p 5)
    # B2 at the point: wave4p5 +5e-4 and 3p3 +2e-3 against the reference's 0.2
    assert "| mu10_rg1_L4 | B2 | 0.200000 | 2.0e-04 | +5.0e-04 | +2.0e-03 |" in text
    assert "| mu10_rg1_L4 | B3 | 0.300000 | 5.0e-04 | +0.0e+00 | another mode / absent |" in text


def test_the_per_point_bars_are_checked_against_the_reference():
    """The cheap bar |g_p - g_(p-1)| covers B2 (error 2.5e-4 within 2.75e-3 + 2e-4) but not B1
    (error 2e-4 against a bar of 1e-4 + 1e-6: ratio 1.99); the family's own bar covers B2."""
    from wrinkle.path.discretisation import bar_check

    s, d = "sinusoidal", "period-doubling"
    fams = _studies()
    w6 = _family(
        "w6p",
        [
            ("wave6p4", 30, {"B1": (0.10001, s), "B2": (0.2006, d)}),
            ("wave6p5", 40, {"B1": (0.10002, s), "B2": (0.20005, d)}),
            ("wave6p6", 60, {"B1": (0.10002, s), "B2": (0.20001, d)}),
        ],
        {"B2": (0.20001, 1e-4)},
    )
    fams[(point_label(w6), "w6p")] = w6
    got = bar_check(fams, "w6p")
    assert got["middle"] == "wave6p5" and got["cheap_covers"] == [1, 2]
    b1, b2 = sorted(got["rows"], key=lambda r: r["quantity"])
    assert b1["cheap_bar"] == pytest.approx(1e-4) and not b1["cheap_covers"]
    assert b2["mid_error"] == pytest.approx(2.5e-4) and b2["cheap_covers"]
    assert b2["family_error"] == pytest.approx(5e-5) and b2["family_covers"]
    assert b1["family_covers"] is None and got["family_covers"] == [1, 1]
    assert got["worst_cheap_ratio"] == pytest.approx(1.99)
    with pytest.raises(ValueError, match="no 'p5wave' family beside|three members"):
        bar_check({k: v for k, v in fams.items() if k[1] != "p5wave"}, "p5wave")
