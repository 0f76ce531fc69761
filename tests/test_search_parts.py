"""Fig 9's search in parts (one job per dent layout, merged): the merge gives one job's
classification, and refuses parts of another problem or a missing part."""

import json
import math
import pickle

import pytest

from wrinkle import io
from wrinkle.cli import main

#: a 3-wavelength model on mesh level 0: the dents centred in the model and the layout at
#: 1.4 wavelengths land on one period-tripling state (about a minute in all)
PROBLEM = ["--mu-ratio", "10", "--growth-ratio", "2.5", "--width-over-lcrw", "3"]
PROBLEM += ["--depth-over-lcrw", "10", "--mesh", "0"]
SEARCH = ["--blocks", "3", "--layout", "1.4", "--method", "homotopy", "--nudge", "0.005"]


@pytest.fixture(scope="module")
def parts(tmp_path_factory):
    d = tmp_path_factory.mktemp("parts")
    part = ["multistability-part", *PROBLEM, *SEARCH]
    assert main([*part, "--part", "explore", "--out", str(d / "e.pkl")]) == 0
    for k in (0, 1):
        args = ["--part", f"homotopy-{k}", "--exploration", str(d / "e.pkl")]
        assert main([*part, *args, "--out", str(d / f"p{k}.pkl")]) == 0
    return d


def test_the_merged_parts_are_one_jobs_search(parts, capsys):
    """Each part compares its state with the known ones only, so both parts find the
    period-tripling new; merged, the second layout's state is "same as" the first's, without
    a stretch or a nudging record of its own: what one job's search (the states compared with
    the earlier layouts' as it goes, wrinkle.path.search.imperfection_search) gives."""
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.search import imperfection_search

    merge = ["multistability-merge", *PROBLEM, *SEARCH, "--exploration", str(parts / "e.pkl")]
    merge += ["--parts", str(parts / "p1.pkl"), str(parts / "p0.pkl")]  # (any order)
    capsys.readouterr()
    assert main([*merge, "--out", str(parts / "m.nc"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    first, second = d["search"]
    assert first["new"] and first["pattern"] == "period-tripling"
    assert not second["new"] and second["same_as"] == first["shape"]
    assert math.isnan(second["g_f_from"]) and math.isnan(second["g_f_to"])
    assert [n["shape"] for n in d["nudging"]] == [first["shape"]]
    assert io.open_dataset(parts / "m.nc").attrs["discretisation"] == "0p3"

    from wrinkle.bilayer import Bilayer

    s = io.load_pickle(parts / "e.pkl", "multistability setting", {}, "--exploration")
    *_, prob = exploration_problem(Bilayer(10.0, 2.5), 3.0, 10.0, 0, 3)
    one = imperfection_search(
        prob,
        s.g_star,
        s.g_load,
        s.known_at(prob, s.g_star),
        (3,),
        0.01,
        (s.g_start, s.g_end),
        None,
        on_path=lambda x, g: s.on_path(prob, x, g),
        layouts=([1.4],),
    )
    assert [(f.new, f.same_as, f.name) for f in one] == [
        (f["new"], f["same_as"], f["pattern"]) for f in (first, second)
    ]
    assert one[0].g_from == pytest.approx(first["g_f_from"], rel=1e-12)
    assert one[0].g_to == pytest.approx(first["g_f_to"], rel=1e-12)


def test_the_merge_refuses_a_missing_part_or_another_problems(parts, tmp_path, capsys):
    merge = ["multistability-merge", *PROBLEM, *SEARCH, "--exploration", str(parts / "e.pkl")]
    out = ["--out", str(tmp_path / "m.nc")]
    assert main([*merge, "--parts", str(parts / "p0.pkl"), *out]) == 1
    assert "--parts: no file of part homotopy-1" in capsys.readouterr().err
    wide = [*merge[:6], "4", *merge[7:]]  # --width-over-lcrw 4
    assert main([*wide, "--parts", str(parts / "p0.pkl"), str(parts / "p1.pkl"), *out]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "computed for width_over_lcrw = 3.0, not 4.0" in err[0]
    twice = ["--parts", str(parts / "p0.pkl"), str(parts / "p0.pkl"), str(parts / "p1.pkl")]
    assert main([*merge, *twice, *out]) == 1
    assert "--parts: two files of part homotopy-0" in capsys.readouterr().err
    # a part of another exploration of the same problem (its g*) is not merged
    other = tmp_path / "e2.pkl"
    s = io.load_pickle(parts / "e.pkl", "multistability setting", {}, "--exploration")
    s.g_star *= 1.001
    with open(parts / "e.pkl", "rb") as fh:
        d = pickle.load(fh)
    io.write_pickle(s, other, d["kind"], {**d["key"], "g_star": s.g_star})
    alien = [*merge[: merge.index("--exploration") + 1], str(other)]
    alien += ["--parts", str(parts / "p0.pkl"), str(parts / "p1.pkl")]
    assert main([*alien, *out]) == 1
    assert "computed for g_star" in capsys.readouterr().err
    bad = tmp_path / "bad.pkl"
    bad.write_bytes(b"not a pickle")
    assert main([*merge, "--parts", str(bad), *out]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--parts" in err[0] and "not readable" in err[0]
    assert not (tmp_path / "m.nc").exists()


def test_one_job_writes_what_the_merged_parts_write(parts, capsys):
    """``wrinkle multistability`` (every part in one process, no files between them) and the
    parts' merge from their files: the same states, ranges, ends and nudging records (run
    times aside). (Both merge: the one-job semantics are the test above's.)"""
    merge = ["multistability-merge", *PROBLEM, *SEARCH, "--exploration", str(parts / "e.pkl")]
    merge += ["--parts", str(parts / "p0.pkl"), str(parts / "p1.pkl")]
    runs = []
    for argv in (merge, ["multistability", *PROBLEM, *SEARCH]):
        capsys.readouterr()
        assert main([*argv, "--out", str(parts / "x.nc"), "--json"]) == 0
        runs.append(json.loads(capsys.readouterr().out))

    def kept(d):
        return (
            [{k: v for k, v in f.items() if "runtime" not in k} for f in d["search"]],
            d["nudging"],
            d["g_star"],
        )

    assert repr(kept(runs[0])) == repr(kept(runs[1]))  # (repr: NaN equal to NaN)


#: the deflated searches of the same model, one soft mode (8 seeds), dealt over two parts
DEFLATION = ["--method", "deflation", "--deflation-at", "0.5", "--deflation-modes", "1"]
DEFLATION += ["--deflation-parts", "2", "--nudge", "0.005"]


@pytest.fixture(scope="module")
def deflation_parts(tmp_path_factory):
    d = tmp_path_factory.mktemp("deflation")
    part = ["multistability-part", *PROBLEM, *DEFLATION]
    assert main([*part, "--part", "explore", "--out", str(d / "e.pkl")]) == 0
    for k in (0, 1):
        args = ["--part", f"deflation-{k}", "--exploration", str(d / "e.pkl")]
        assert main([*part, *args, "--out", str(d / f"d{k}.pkl")]) == 0
    return d


def _load(path):
    with open(path, "rb") as fh:
        return pickle.load(fh)


def test_the_deflated_searches_seeds_are_dealt_over_the_parts(deflation_parts, capsys):
    """Seeds (shift, amplitude, mode, sign) in order, 8 with one mode, dealt round robin:
    part 0 the even ones (signs +), part 1 the odd ones (signs -), so each part runs 4
    seeds (a seed is tried again after each state it finds); merged, the cost is the parts'
    sum, and a part not in 0..n-1 is refused in one line."""
    got = [_load(deflation_parts / f"d{k}.pkl")["value"] for k in (0, 1)]
    for k, p in enumerate(got):
        assert p.name == f"deflation-{k}"
        assert p.deflation_cost["searches"] == 4 + len(p.finds)
        sign = "+" if k == 0 else "-"
        assert all(f"observable state {sign} " in f.shape for f in p.finds)
    merge = ["multistability-merge", *PROBLEM, *DEFLATION]
    merge += ["--exploration", str(deflation_parts / "e.pkl")]
    merge += ["--parts", *(str(deflation_parts / f"d{k}.pkl") for k in (1, 0))]
    capsys.readouterr()
    assert main([*merge, "--out", str(deflation_parts / "m.nc"), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["deflation_searches"] == sum(p.deflation_cost["searches"] for p in got)
    part = ["multistability-part", *PROBLEM, *DEFLATION, "--part", "deflation-2"]
    part += ["--exploration", str(deflation_parts / "e.pkl"), "--out", "x.pkl"]
    assert main(part) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--part" in err[0] and "deflation-2" in err[0]


def test_a_state_two_seed_groups_find_is_one_state(parts):
    """Each part deflates its own finds only, so two parts can find one state; merged, the
    later part's copy is "same as" the earlier's, without a stretch (one job deflates it
    and never finds it twice), and the parts' costs add. The state here is the homotopy's
    period-tripling, taken as found by deflation in two seed groups."""
    import copy

    from wrinkle.bilayer import Bilayer
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.multistability import Part, merge

    s = io.load_pickle(parts / "e.pkl", "multistability setting", {}, "--exploration")
    (found,) = [f for f in _load(parts / "p0.pkl")["value"].finds if f.new]
    cost = {"searches": 3, "factorisations": 40, "ends": {"iteration budget": 2}}
    groups = []
    for k, sign in enumerate("+-"):
        f = copy.deepcopy(found)
        f.method, f.shape = "deflation", f"deflation, from the observable state {sign} mode 0"
        groups.append(Part(f"deflation-{k}", [f], [], 1.0, dict(cost)))
    *_, prob = exploration_problem(Bilayer(10.0, 2.5), 3.0, 10.0, 0, 3)
    res = merge(prob, s, groups)
    shapes = [g.finds[0].shape for g in groups]
    first, second = (next(f for f in res.finds if f.shape == x) for x in shapes)
    assert first.new and first.g_to > first.g_from
    assert not second.new and second.same_as == first.shape and math.isnan(second.g_from)
    assert res.deflation_cost == {
        "searches": 6,
        "factorisations": 80,
        "ends": {"iteration budget": 4},
    }
