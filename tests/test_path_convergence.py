"""Refinement families of the FE discretisation (``wrinkle convergence``)."""

import copy
import json
from dataclasses import replace

import pytest

from wrinkle.analytic.critical import sinusoidal_minimum
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.bilayer import Bilayer
from wrinkle.fe import families
from wrinkle.fe.mesh import LEVELS, bilayer_mesh
from wrinkle.io import write_dataset
from wrinkle.path import budget
from wrinkle.path import convergence as cv
from wrinkle.path.family_dataset import to_dataset


def test_b1_of_a_p_family_brackets_the_exact_finite_model(tmp_path):
    """B1 of a coarse p family (level 0, p = 2, 3, 4): the extrapolated value and its bar
    contain the exact finite-depth eigenvalue of the same model; the members converge to it."""
    point = cv.Point(10.0, 1.0, 1.0, max_depth=1, growth_max_factor=1.6, growth_max=0.0)
    members = [families.Member(f"0p{p}", LEVELS[0], p, p) for p in (2, 3, 4)]
    res = cv.study(point, members=members)
    b1 = res["points"][0]
    assert b1["name"] == "B1" and b1["mode_agrees"] and b1["mode"][0] == "sinusoidal"
    loc, Lc = sinusoidal_minimum(Bilayer(10.0, 1.0))
    exact = modal_growths(2, Lc, 30 * Lc, Bilayer(10.0, 1.0))[0]
    err = [abs(g / exact - 1) for g in b1["g_f"]]
    assert err[0] > 20 * err[1] > 20 * 20 * err[2]  # exponential in p
    assert b1["asymptotic"] and 0 < b1["contraction"] < 0.2
    assert abs(b1["g_f_extrapolated"] / exact - 1) <= b1["error_bar"]
    # the bar (at least |d2| / 3 for a p family: wrinkle.refinement) is below the middle
    # member's error: the family says more than its p = 3 member
    assert b1["error_bar"] < err[1]
    # max_depth = 1: B1 ends the exploration unswitched, so no member has a verdict on it
    assert res["branches"][0] == {"origin": "B1", "stable": [None] * 3, "verdict": "unresolved"}
    assert [m["degree"] for m in res["members"]] == [2, 3, 4]
    assert res["members"][0]["dofs"] < res["members"][2]["dofs"]
    json.dumps(res)  # JSON-ready
    ds = to_dataset(res)
    assert ds["g_f"].shape == (1, 3) and ds["g_f"].attrs["units"] == "1"
    write_dataset(ds, tmp_path / "family~p.nc", runtime_s=res["runtime_s"])  # CF-checked


def _fake_run(table, ties=None):
    """``run_member`` returning the given points (and near-ties) per member label."""

    def run(point, member):
        return {
            "dofs": 10,
            "runtime_s": 0.1,
            "stop": "test",
            "observable_path": [],
            "points": table[member.label],
            "ties": copy.deepcopy((ties or {}).get(member.label, [])),
        }

    return run


def _pt(name, g, mode="period-doubling", stable=True, waves=1.0):
    return {
        "name": name,
        "g_f": g,
        "mode": mode,
        "waves": waves,
        "kind": "bifurcation",
        "stable_branch": stable,
        "fold_g_f": None,
        "restabilises_g_f": None,
    }


def test_verdicts_and_modes_decide_what_is_extrapolated(monkeypatch):
    members = [families.Member(n, LEVELS[3], 3, v) for n, v in (("a", 1), ("b", 2), ("c", 4))]
    table = {
        "a": [_pt("B1", 1.0), _pt("B2", 2.0, stable=True)],
        "b": [_pt("B1", 0.9), _pt("B2", 2.1, mode="period-tripling", stable=False)],
        "c": [_pt("B1", 0.85), _pt("B2", 2.05, stable=True)],
    }
    monkeypatch.setattr(cv, "run_member", _fake_run(table))
    res = cv.study(cv.Point(10.0, 1.0, 2.0), members=members)
    b1, b2 = res["points"]
    # B1: geometric with rho = 0.5 -> Aitken 0.8, bar 3 x 0.05 relative to 0.8; order 1
    assert b1["g_f_extrapolated"] == pytest.approx(0.8)
    assert b1["error_bar"] == pytest.approx(3 * 0.05 / 0.8)
    assert b1["observed_order"] == pytest.approx(1.0)
    assert res["branches"][0]["verdict"] == "stable"
    # B2: the members found different instabilities, and the two finest disagree on the branch
    assert not b2["mode_agrees"] and b2["g_f_extrapolated"] is None and b2["error_bar"] is None
    assert res["branches"][1]["verdict"] == "unresolved"
    # a point the finest member did not reach is not extrapolated and its verdict unresolved
    table["c"] = table["c"][:1]
    res = cv.study(cv.Point(10.0, 1.0, 2.0), members=members)
    assert res["points"][1]["g_f"][2] is None and res["points"][1]["g_f_extrapolated"] is None
    assert res["branches"][1]["verdict"] == "unresolved"


def test_member_runs_combined_give_the_family_run_at_once(monkeypatch, tmp_path):
    """One job per member (``wrinkle convergence --member``, then ``--members``): the family
    built from the members' JSON equals the one run at once; a member of another point or a
    wrong order is one line."""
    from wrinkle.cli import main

    table = {
        "3p3": [_pt("B1", 1.0), _pt("B2", 2.0, stable=True)],
        "3p4": [_pt("B1", 0.9), _pt("B2", 1.9, stable=False)],
        "3p5": [_pt("B1", 0.85), _pt("B2", 1.88, stable=False)],
    }
    monkeypatch.setattr(cv, "run_member", _fake_run(table))
    point = cv.Point(10.0, 1.0, 2.0, max_depth=2)
    at_once = cv.study(point, "p")
    runs = [json.loads(json.dumps(cv.member_run(point, m))) for m in ("3p3", "3p4", "3p5")]
    combined = cv.study(point, "p", runs=runs)
    for key in ("points", "branches", "folds", "refines", "family"):
        assert combined[key] == at_once[key]
    assert [m["label"] for m in combined["members"]] == ["3p3", "3p4", "3p5"]
    assert combined["runtime_s"] >= 3 * 0.1  # the members' run times summed
    with pytest.raises(ValueError, match="in this order"):
        cv.study(point, "p", runs=runs[::-1])
    # one run per discretisation: the wave family's middle member is the p family's 3p4
    assert cv.member_run(point, "wave8")["member"]["label"] == "3p4"
    table.update(wave4=table["3p3"], wave16=table["3p5"])
    wave = [cv.member_run(point, m) for m in ("wave4", "3p4", "wave16")]
    combined = cv.study(point, "wave", runs=wave)["members"]
    assert [m["label"] for m in combined] == ["wave4", "wave8", "wave16"]
    assert [m["value"] for m in combined] == [4, 8, 16]  # the family's, not the run's
    with pytest.raises(ValueError, match="another point"):
        cv.study(cv.Point(10.0, 1.5, 2.0, max_depth=2), "p", runs=runs)
    files = []
    for r in runs:
        files.append(tmp_path / f"{r['member']['label']}.json")
        files[-1].write_text(json.dumps(r))
    argv = ["convergence", "--mu-ratio", "10", "--growth-ratio", "1", "--width-over-lcrw", "2"]
    argv += ["--max-depth", "2", "--out", str(tmp_path / "f.nc"), "--members"]
    assert main(argv + [str(f) for f in files]) == 0 and (tmp_path / "f.nc").is_file()
    assert main(argv[:-3] + ["--growth-ratio", "1.5", "--members"] + [str(f) for f in files]) == 1


@pytest.mark.parametrize("wavelength", [9.8, 17.2])  # L_crw at mu_f/mu_s = 2.5 and 50
def test_families_refine_one_resolution_each(wavelength):
    """On the meshes actually built (the first substrate row is capped): per family, which of
    columns, film rows, substrate rows (count and first row) change; the separated families
    by a factor 2 per member, with level 3 at p = 4 in the middle."""

    def features(m):
        me = bilayer_mesh(4 * wavelength, 30 * wavelength, wavelength, m.level, m.degree)
        ye, xe = me.y[:: m.degree], me.x[:: m.degree]
        return {
            "columns": len(xe) - 1,
            "film": int((ye > 0).sum()),
            "substrate": (int((ye < 0).sum()), round(float(ye[ye < 0].max()), 9)),
        }

    base = features(families.Member("3p4", LEVELS[3], 4, 4))
    expect = {"p": set(), "p6": set(), "h": {"columns", "film", "substrate"}}
    expect.update(film={"film"}, wave={"columns"}, depth={"substrate"})
    # the discretisation study's candidates: levels at p = 4 (level 3 adds a film row), at
    # p = 5 (levels 0-2: one film row each), elements per wavelength at p = 5
    expect.update(p4h={"columns", "film", "substrate"}, p5h={"columns", "substrate"})
    expect.update(p5wave={"columns"})
    expect.update(w6p=set())  # p = 4, 5, 6 on one mesh (6 elements per wavelength)
    candidates = {"p4h": 4, "p5h": 5, "p5wave": 5}
    for name, (what, members) in families.FAMILIES.items():
        if name == "bar":  # not a refinement family: the production and its bar member
            assert [m.label for m in members] == [families.PRODUCTION_BAR, families.PRODUCTION]
            continue
        assert len(members) == 3 and what
        vals = [m.value for m in members]
        assert vals == sorted(vals) and len(set(vals)) == 3, name
        f = [features(m) for m in members]
        changed = {k for k in f[0] if len({str(x[k]) for x in f}) > 1}
        assert changed == expect[name], name
        degrees = [m.degree for m in members]
        if name == "p":
            assert degrees == [3, 4, 5]
        elif name in ("p6", "w6p"):
            assert degrees == [4, 5, 6]
        elif name == "h":
            assert degrees == [3, 3, 3]
        elif name in candidates:
            assert degrees == [candidates[name]] * 3
        else:
            assert degrees == [4, 4, 4] and f[1] == base, name
            assert vals[1] / vals[0] == vals[2] / vals[1] == 2.0
    assert families.FAMILIES["film"][1][2].level.n_film == 4


def test_an_unknown_family_is_one_line():
    with pytest.raises(ValueError, match="--family: unknown refinement family 'q'"):
        families.family("q")


def test_a_verdict_needs_the_same_mode_and_folds_are_extrapolated(monkeypatch):
    members = [families.Member(n, LEVELS[3], 4, v) for n, v in (("a", 1), ("b", 2), ("c", 4))]

    def child(g, fold, mode="anti-symmetric"):
        p = _pt("B2", g, mode=mode, stable=False)
        p.update(fold_g_f=fold, restabilises_g_f=fold + 1e-4)
        return p

    table = {
        "a": [_pt("B1", 1.0), child(2.0, 1.9)],
        "b": [_pt("B1", 0.9), child(2.1, 1.8)],
        "c": [_pt("B1", 0.85), child(2.05, 1.75)],
    }
    monkeypatch.setattr(cv, "run_member", _fake_run(table))
    res = cv.study(cv.Point(10.0, 1.0, 2.0), members=members)
    assert res["branches"][1]["verdict"] == "unstable"
    folds = {f["quantity"]: f for f in res["folds"]}
    assert set(folds) == {"fold_g_f", "restabilises_g_f"}
    assert folds["fold_g_f"]["g_f_extrapolated"] == pytest.approx(1.7)  # rho = 0.5
    # same stability flags, but the finest member found another instability: unresolved,
    # and nothing of that child extrapolated
    table["c"][1]["mode"] = "period-tripling"
    res = cv.study(cv.Point(10.0, 1.0, 2.0), members=members)
    assert res["branches"][1]["verdict"] == "unresolved" and res["folds"] == []
    assert res["branches"][0]["verdict"] == "stable"


def _summary(tmp_path, paths, b2):
    """A p-family summary at (3.5, 1, L = 4) whose members' observable paths are ``paths``
    (pattern lists) and whose B2 ``g_f`` are ``b2``, as ``wrinkle convergence --json`` writes."""
    members = [families.Member(f"3p{p}", LEVELS[3], p, p) for p in (3, 4, 5)]
    res = {
        "family": "p",
        "mu_ratio": 3.5,
        "growth_ratio": 1.0,
        "width_over_lcrw": 4.0,
        "members": [
            {
                **m.to_dict(),
                "dofs": 100,
                "runtime_s": 1.0,
                "observable_path": [{"pattern": q} for q in pats],
            }
            for m, pats in zip(members, paths, strict=True)
        ],
    }
    b1 = cv.family_quantity(
        "B1", [{"g_f": g} for g in (0.1201, 0.12002, 0.12)], members, res["members"], "g_f"
    )
    q = cv.family_quantity("B2", [{"g_f": g} for g in b2], members, res["members"], "g_f")
    res["points"] = [
        {"name": "B1", "mode": ["sinusoidal"] * 3, **b1},
        {"name": "B2", "mode": ["period-doubling"] * 3, **q},
    ]
    stable = ["period-doubling" in p for p in paths]
    res["branches"] = [
        {"origin": "B1", "stable": [True] * 3, "verdict": cv._verdict([True] * 3, [("s", 1)] * 3)},
        {"origin": "B2", "stable": stable, "verdict": cv._verdict(stable, [("pd", 1)] * 3)},
    ]
    f = tmp_path / "family~p.json"
    f.write_text(json.dumps(res))
    return f


def test_the_p_family_decides_the_reports_verdicts_at_its_point(tmp_path):
    """The report's layer: the p family's members join the level check's levels as
    ``(degree, level)`` keys, its two finest decide (p = 4 and 5 on level 3), and its rows
    put the scene's value against the extrapolated one with the family's bar."""
    from wrinkle.verify import path as vp
    from wrinkle.verify.report import DIFFERS, REPRODUCED, UNRESOLVED, by_family_verdict

    sin, pd = "sinusoidal", "period-doubling"
    f = _summary(tmp_path, [[sin], [sin, pd], [sin, pd]], [0.30, 0.29, 0.2875])
    ev = vp.convergence_evidence([f])
    levels, ids, family = vp.verdict_levels(ev, 3.5, 1.0, "doubling", 3, False)
    assert levels == {(3, 3): False, (4, 3): True, (5, 3): True}
    assert ids == ["#path.convergence.mu3.5.rg1.w4.p"]
    assert family == ((3, 3), (4, 3), (5, 3))  # B1, B2 of p = 4, 5 within 1 %: converged
    assert by_family_verdict(True, levels, family) == REPRODUCED
    assert by_family_verdict(False, levels, family) == DIFFERS
    assert vp.describe_levels(levels, "doubling").startswith("level 3: ")
    assert "level 3 p = 5: " in vp.describe_levels(levels, "doubling")
    rows = {r.id: r for r in vp.convergence_rows(ev, [], 3)}
    assert all(i[1:] in rows for i in ids)  # the evidence a verdict row cites is a row
    assert rows["path.convergence.mu3.5.rg1.w4.p"].status == UNRESOLVED  # no scene run
    b2 = rows["path.convergence.mu3.5.rg1.w4.p.B2"]
    # rho = 0.25: Aitken 0.2875 - 0.0025^2 / (-0.0025 + 0.01) = 0.286667, bar 3 x 0.000833
    assert b2.error == pytest.approx((0.30 - 0.286667) / 0.286667, rel=1e-4)
    assert b2.status == DIFFERS  # 4.7 % from the extrapolated value: beyond 1 % and the bar
    assert rows["path.convergence.mu3.5.rg1.w4.p.B2.branch"].status == UNRESOLVED  # no scene
    # the two finest members disagree: the verdict there is unresolved
    f = _summary(tmp_path, [[sin, pd], [sin, pd], [sin]], [0.30, 0.29, 0.2875])
    levels, _, family = vp.verdict_levels(
        vp.convergence_evidence([f]), 3.5, 1.0, "doubling", 3, True
    )
    assert by_family_verdict(True, levels, family) == UNRESOLVED


@pytest.mark.parametrize(
    "b2, converged",
    [((0.30, 0.29, 0.2875), True), ((0.33, 0.30, 0.29), False), ((0.30, None, 0.2875), False)],
)
def test_a_family_decides_only_where_it_shows_convergence(tmp_path, b2, converged):
    """Two finest members agreeing on the verdict are not enough: their growths up to the
    verdict's points must agree within 1 % (B2 3.3 % apart: an unconverged ladder) and both
    must have found the point. Unconverged, the verdict is unresolved, whatever it is; the
    sinusoid rests on B1 only, where the members agree."""
    from wrinkle.verify import path as vp
    from wrinkle.verify.report import REPRODUCED, UNRESOLVED, by_family_verdict

    sin, pd = "sinusoidal", "period-doubling"
    f = _summary(tmp_path, [[sin, pd]] * 3, list(b2))
    ev = vp.convergence_evidence([f])
    levels, _, family = vp.verdict_levels(ev, 3.5, 1.0, "doubling", 3, True)
    assert bool(family) is converged
    assert by_family_verdict(True, levels, family) == (REPRODUCED if converged else UNRESOLVED)
    levels, _, family = vp.verdict_levels(ev, 3.5, 1.0, "sinusoidal", 3, True)
    assert family is None and vp.verdict_status(True, levels, family) == REPRODUCED


@pytest.mark.parametrize(
    "scene_path, status",
    [(["sinusoidal", "period-doubling"], "reproduced"), (["sinusoidal"], "differs")],
)
def test_the_scenes_verdicts_against_the_p_familys_finest(tmp_path, scene_path, status):
    from wrinkle.verify import path as vp

    sin, pd = "sinusoidal", "period-doubling"
    f = _summary(tmp_path, [[sin], [sin, pd], [sin, pd]], [0.30, 0.29, 0.2875])
    run = tmp_path / "path" / "mu_ratio~3.5" / "growth_ratio~1" / "width~4.json"
    run.parent.mkdir(parents=True)
    run.write_text(
        json.dumps(
            {"observable_path": [{"pattern": q} for q in scene_path], "bifurcation_points": []}
        )
    )
    rows = {r.id: r for r in vp.convergence_rows(vp.convergence_evidence([f]), [str(run)], 3)}
    assert rows["path.convergence.mu3.5.rg1.w4.p"].status == status


def _fate(g, outcome, mode="anti-symmetric", waves=3.5):
    return {"g_f": g, "kind": "bifurcation", "mode": mode, "waves": waves, "outcome": outcome}


def _three_observable_points():
    """B1 sinusoidal, B2 period doubling, B3 anti-symmetric (the side band), all stable."""
    pts = [
        {"label": "B1", "mode": "sinusoidal", "waves": 4.0, "stable_branch": True},
        {"label": "B2", "mode": "period-doubling", "waves": 2.0, "stable_branch": True},
        {"label": "B3", "mode": "anti-symmetric", "waves": 3.5, "stable_branch": True},
    ]
    for p in pts:
        p.update(on_observable_path=True, kind="bifurcation", g_f=0.1)
    return pts


def _tie(gap, kept, other, decides="B3", g=0.25):
    """A member's near-tie record as ``explore`` writes it (the same mode at both points)."""
    return {
        "origin": "B2",
        "origin_mode": "period-doubling",
        "g_f": 0.2,
        "kept_loses_at": g,
        "other_loses_at": g * (1 + gap),
        "gap": gap,
        "kept": _fate(g, kept),
        "other": _fate(g * (1 + gap), other),
        "decides": decides,
        "choice": None,
    }


def test_a_ties_choice_and_the_observable_path_beyond_an_unresolved_tie():
    from wrinkle.path.patterns import TIE_RTOL, TIED_PATTERN, Tie, mark_tied

    def choice(d, rtol=TIE_RTOL):
        return Tie.from_dict(d).decide(rtol)

    assert choice(_tie(3e-2, "jump", "stable branch")) == "resolved"
    assert choice(_tie(5e-7, "jump", "jump")) == "agrees"
    assert choice(_tie(5e-7, "jump", "stable branch")) == "unresolved"
    assert choice(_tie(0.5 * TIE_RTOL, "not probed", "jump")) == "not probed"
    # two jumps at points of different modes: the same phase after (a jump), labels differ
    t = Tie.from_dict(_tie(5e-7, "jump", "jump"))
    t.other["mode"], t.other["waves"] = "period-quadrupling", 1.0
    assert t.decide() == "agrees" and t.same_mode is False
    # two stable branches of different modes: the phase after differs
    t = _tie(5e-7, "stable branch", "stable branch")
    t["other"]["mode"] = "period-quintupling"
    assert choice(t) == "unresolved"
    # the other child never loses stability: resolved, whatever the tolerance
    t = _tie(5e-7, "jump", "stable branch")
    t["other_loses_at"] = t["gap"] = None
    assert choice(t, rtol=1.0) == "resolved"
    # a larger tolerance (a family's error estimate) turns a resolved gap into a tie
    assert choice(_tie(3e-3, "jump", "stable branch"), rtol=8e-3) == "unresolved"
    assert choice(_tie(3e-3, "jump", "stable branch"), rtol=1e-3) == "resolved"
    obs = [(0.1, 0.2, "sinusoidal"), (0.2, 0.25, "period-doubling"), (0.25, 0.4, "unstable: jump")]
    t = Tie.from_dict(_tie(5e-7, "jump", "stable branch"))
    t.choice = t.decide()
    assert mark_tied(obs, [t]) == obs[:2] + [(0.25, 0.4, TIED_PATTERN)]
    # at a limit point the path ends there: the tied interval runs to the growth limit
    assert mark_tied(obs[:2], [t], g_end=0.45) == obs[:2] + [(0.25, 0.45, TIED_PATTERN)]
    t.choice = "agrees"
    assert mark_tied(obs, [t]) == obs
    # the JSON form: what explore writes, read back whole; the optional keys only where set
    d = Tie.from_dict(_tie(5e-7, "jump", "jump")).to_dict()
    assert d == {**_tie(5e-7, "jump", "jump"), "tolerance": TIE_RTOL}
    assert Tie.from_dict(t.to_dict()) == t and "choice_in_member" not in t.to_dict()


def test_a_near_tie_within_the_familys_error_leaves_the_verdict_unresolved(monkeypatch):
    """Members p = 3, 4, 5 whose two stable children of B2 lose stability 0.8 % / 0.09 %
    apart (the gaps measured at mu 5 / r_g 1), here with different fates (the kept child's B3
    branch stable, the other's not): B3 moves 0.8 % between the two finest members, so neither
    gap resolves which child is physical, and the verdicts at B3 and B4 are unresolved; with
    gaps of 3 % they stand."""
    from wrinkle.path.patterns import TIED

    members = [families.Member(f"3p{p}", LEVELS[3], p, p) for p in (3, 4, 5)]
    b3 = {"3p3": 0.2600, "3p4": 0.25795, "3p5": 0.25592}
    mode = {"3p3": "anti-symmetric", "3p4": "period-quadrupling", "3p5": "period-quadrupling"}
    table = {
        k: [_pt("B1", 0.1), _pt("B2", 0.2), _pt("B3", g, mode=mode[k]), _pt("B4", 0.3)]
        for k, g in b3.items()
    }

    def run_with(gaps):
        def run(point, member):
            g = b3[member.label]
            return {
                "dofs": 10,
                "runtime_s": 0.1,
                "stop": "test",
                "observable_path": [
                    {"g_f_from": 0.1, "g_f_to": 0.2, "pattern": "sinusoidal"},
                    {"g_f_from": 0.2, "g_f_to": g, "pattern": "period-doubling"},
                    {"g_f_from": g, "g_f_to": 0.4, "pattern": "period-quadrupling"},
                ],
                "ties": [_tie(gaps[member.label], "stable branch", "jump", g=g)],
                "points": table[member.label],
            }

        return run

    monkeypatch.setattr(cv, "run_member", run_with({"3p3": 1e-6, "3p4": 7.8e-3, "3p5": 8.6e-4}))
    res = cv.study(cv.Point(5.0, 1.0, 4.0), members=members)
    b = {x["origin"]: x for x in res["branches"]}
    assert b["B3"]["stable"] == [TIED, TIED, TIED] and b["B3"]["verdict"] == "unresolved"
    assert b["B4"]["stable"] == [TIED, TIED, TIED] and b["B4"]["verdict"] == "unresolved"
    assert b["B2"]["verdict"] == "stable"  # the tie is about what comes after B3
    tol = res["members"][2]["ties"][0]["tolerance"]
    assert tol == pytest.approx((0.25795 - 0.25592) / 0.25592)  # B3 not extrapolated (p3 mode)
    assert res["members"][2]["observable_path"][-1]["pattern"] == "unresolved: tied children"
    ds = to_dataset(res)
    assert int(ds.stable_branch.sel(point="B3").values[0]) == -2
    # the report reads the members' observable verdicts: "after doubling" is tied there
    from wrinkle.verify import path as vp
    from wrinkle.verify.report import UNRESOLVED, by_verdict, decided

    m = res["members"][2]
    assert vp.observable_verdicts({"observable_path": m["observable_path"]})["after"] == TIED
    assert by_verdict(True, {(4, 3): True, (5, 3): TIED}) == UNRESOLVED
    assert decided({(4, 3): True, (5, 3): TIED}) is None
    assert by_verdict(True, {(3, 3): TIED, (4, 3): True, (5, 3): True}) == "reproduced"
    # a member whose own exploration tied its path (gap below TIE_RTOL) but whose gap the
    # family resolves: its kept path comes back (the study re-decides on the path before ties)
    from wrinkle.path.patterns import Tie, mark_tied

    def run_tied_in_member(point, member):
        r = run_with({"3p3": 5e-3, "3p4": 5e-3, "3p5": 5e-3})(point, member)
        t = Tie.from_dict(r["ties"][0])
        t.choice = t.decide()  # 5e-3 < TIE_RTOL: unresolved in the member
        r["ties"][0] = t.to_dict()
        obs = [(o["g_f_from"], o["g_f_to"], o["pattern"]) for o in r["observable_path"]]
        r["observable_path_kept"] = r["observable_path"]
        r["observable_path"] = [
            {"g_f_from": a, "g_f_to": b, "pattern": c} for a, b, c in mark_tied(obs, [t])
        ]
        return r

    b3["3p3"], b3["3p4"], b3["3p5"] = 0.25, 0.2501, 0.25010001  # errors ~1e-4 << 5e-3
    for k in table:
        table[k][2].update(mode="period-quadrupling", g_f=b3[k])
    monkeypatch.setattr(cv, "run_member", run_tied_in_member)
    res = cv.study(cv.Point(5.0, 1.0, 4.0), members=members)
    m = res["members"][2]
    assert m["ties"][0]["choice"] == "resolved" and m["ties"][0]["choice_in_member"] == "unresolved"
    assert m["observable_path"][-1]["pattern"] == "period-quadrupling"
    b3.update({"3p3": 0.2600, "3p4": 0.25795, "3p5": 0.25592})
    for k in table:
        table[k][2].update(mode=mode[k], g_f=b3[k])
    # resolved gaps: the kept child's verdict counts
    monkeypatch.setattr(cv, "run_member", run_with({"3p3": 3e-2, "3p4": 3e-2, "3p5": 3e-2}))
    res = cv.study(cv.Point(5.0, 1.0, 4.0), members=members)
    b = {x["origin"]: x for x in res["branches"]}
    assert b["B3"]["verdict"] == "stable" and b["B4"]["verdict"] == "stable"
    # the extrapolated case: a member's error is its distance from the value plus the bar
    q = {"g_f": [1.0, 0.9, 0.85], "g_f_extrapolated": 0.8, "error_bar": 0.1875}
    q.update(mode=["a"] * 3, waves=[1.0] * 3)
    assert cv.member_error(q, 2) == pytest.approx(0.05 / 0.8 + 0.1875)
    q.update(g_f_extrapolated=None, error_bar=None, mode=["b", "a", "a"])
    assert cv.member_error(q, 0) is None  # alone with its mode: a tie there never resolves
    assert cv.member_error(q, 1) == pytest.approx(0.05 / 0.9)


def test_a_tied_verdict_reaches_every_reader_of_a_run():
    """The sequence, the loading path of Fig 9 and the phase verdicts read the run's ties."""
    from wrinkle.path.patterns import TIED
    from wrinkle.verify import multistability as vm
    from wrinkle.verify import path as vp
    from wrinkle.verify.report import UNRESOLVED, by_verdict

    assert (
        vp.phase_verdict(["sinusoidal", "period doubling", "unresolved"], "after doubling") == TIED
    )
    assert (
        vp.phase_verdict(["sinusoidal", "period doubling", "period quadrupling"], "after doubling")
        is True
    )
    assert vp.phase_verdict(["sinusoidal", "period doubling", "jump"], "after doubling") is False
    pts = _three_observable_points()
    tie = _tie(1e-9, "stable branch", "jump")
    tie["choice"] = "unresolved"
    d = {"bifurcation_points": pts, "ties": [tie]}
    assert vp.tied_points(d) == {"B3"}
    structure = vp.by_structure(pts, vp.tied_points(d))
    assert structure[2] == ("period-quadrupling", TIED)  # the side-band name, verdict tied
    assert vm.loading_path(d)[1] == TIED
    assert vm.loading_path({"bifurcation_points": pts})[1] is True
    fam = ((3, 3), (4, 3), (5, 3))  # a converged family whose members all see the tie
    by = dict.fromkeys(fam, structure)
    status, why = vp.sequence_status(by, [(m, True) for m, _ in structure], fam[0], family=fam)
    assert status == UNRESOLVED and "tied children" in why
    assert by_verdict(False, {3: TIED}) == UNRESOLVED
    # a tie that decides the doubling point itself: doubling and after are both tied
    assert vp.phase_verdict(["flat", "sinusoidal", "unresolved"], "period doubling") == TIED
    assert vp.phase_verdict(["flat", "sinusoidal", "unresolved"], "sinusoidal") is True
    # the points after the tied one are tied too (they lie on the kept child's path)
    pts.append({**pts[2], "label": "B4"})
    assert vp.tied_points(d) == {"B3", "B4"}


def test_the_sequence_beyond_an_agreed_tie_is_undecided():
    """The paper scene at mu_f/mu_s = 50, two runs differing only by the kernels' rounding: the
    children of B2 lose stability 7.8e-11 apart and both meet B3 stable ("agrees"); one run
    kept the child whose B3 branch ends at a fold (B4, anti-symmetric, unstable), the other
    the child whose B3 branch ends in self-contact. Both runs' sequence rows must say
    unresolved, not reproduced / not reproduced."""
    from wrinkle.verify import path as vp
    from wrinkle.verify.report import NOT_REPRODUCED, UNRESOLVED

    pts = _three_observable_points()
    tie = _tie(7.8e-11, "stable branch", "stable branch")
    tie["choice"] = "agrees"
    paper = [
        ("sinusoidal", True),
        ("period-doubling", True),
        ("period-quadrupling", True),
        ("anti-symmetric", False),
    ]
    crease = {"bifurcation_points": pts, "ties": [tie]}
    fold = {
        "bifurcation_points": pts + [{**pts[2], "label": "B4", "stable_branch": None}],
        "ties": [tie],
    }
    assert vp.agreed_beyond(crease) == (set(), True)
    assert vp.agreed_beyond(fold) == ({"B4"}, True)
    assert vp.agreed_beyond({"bifurcation_points": pts, "ties": []}) == (set(), False)
    for d in (crease, fold):
        beyond, agreed = vp.agreed_beyond(d)
        structure = vp.by_structure(d["bifurcation_points"], vp.tied_points(d) | beyond)
        status, why = vp.sequence_status({3: structure}, paper, 3, "self-contact", agreed)
        assert status == UNRESOLVED, why
    # without the tie the short run is not reproduced, as before
    structure = vp.by_structure(pts)
    assert vp.sequence_status({3: structure}, paper, 3, "crease")[0] == NOT_REPRODUCED


def test_tied_runs_leave_the_level_check_and_the_thresholds_unresolved(tmp_path):
    from wrinkle.path.patterns import TIED, TIED_PATTERN
    from wrinkle.verify import path as vp
    from wrinkle.verify import phase as vph
    from wrinkle.verify.report import UNRESOLVED

    pats = ["flat", "sinusoidal", "period-doubling"]
    by = {
        3: {"patterns": pats + [TIED_PATTERN], "summary": {}, "structure": []},
        4: {"patterns": pats + [TIED_PATTERN], "summary": {}, "structure": []},
    }
    for b in by.values():
        b["summary"] = {"bifurcation_points": [], "observable_path": []}
    ev = [{"point": {"mu_ratio": 10.0, "growth_ratio": 2.0}, "level": 3, "by_level": by}]
    (row,) = vp.level_check_rows(ev, {})
    assert row.status == UNRESOLVED  # both tied: not "the same sequence"
    # Fig 7's onset bracket leaves a tied point out (it is listed as unresolved)
    cases = [(3.5, 1.0, False), (5.0, 1.0, TIED), (10.0, 1.0, True)]
    points = [(m, r, "x", {(3, 3): h}, None) for m, r, h in cases]
    assert vph._decided_cases(cases, points) == [cases[0], cases[2]]
    assert vph.onset_bracket(vph._decided_cases(cases, points)) == ((3.5, 10.0), True)
    # the p family's two finest members both tied after doubling: unresolved, not "agree"
    v = {"sinusoidal": True, "doubling": True, "after": TIED}
    c = {"members": {(4, 3): dict(v), (5, 3): dict(v)}}
    scene = tmp_path / "width~4.json"
    scene.write_text(json.dumps({"observable_path": [], "bifurcation_points": []}))
    row = vp._family_verdicts_row("x", "here", c, str(scene), 3, 1.0)
    assert row.status == UNRESOLVED and "tied children" in row.ours


def test_the_other_child_of_a_tie_counts_as_a_found_fig9_state():
    """At L = 5 L_crw the half-wavelength-shifted copy of B1 loses stability 0.7 % after the
    kept one, to a quintupling whose branch is stable: a stable quintupling, found by the
    loading path's own probing (on the level it ran)."""
    from wrinkle.verify import multistability as vm

    tie = _tie(7e-3, "stable branch", "stable branch", decides="B2")
    tie["other"]["mode"] = "period-quintupling"
    d = {"ties": [tie], "observable_stable_patterns": [], "stable_off_observable_path": []}
    d["bifurcation_points"] = []
    assert vm.tie_states(d, "period-quintupling") == [
        "B2 other child: period-quintupling at 0.2517, stable branch"
    ]
    levels, notes = vm.pattern_levels("period-quintupling", d, 5.0, 4, {4: d}, ())
    assert levels == {4: True} and "other child" in notes[0]
    tie["other"]["outcome"] = "jump"
    assert vm.pattern_levels("period-quintupling", d, 5.0, 4, {4: d}, ())[0] == {4: False}


def test_the_ties_table_reads_runs_and_family_members(tmp_path):
    from wrinkle.path.ties import markdown_table, tie_rows

    t = _tie(5e-7, "jump", "stable branch")
    t["choice"] = "unresolved"
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "width~4.json").write_text("BLAS noise\n" + json.dumps({"ties": [t]}))
    (tmp_path / "family~p.json").write_text(
        json.dumps({"members": [{"label": "3p4", "ties": [{**t, "choice_in_member": "x"}]}]})
    )
    (tmp_path / "broken.json").write_text("{")
    # a member's own run (wrinkle convergence --member): listed with its family, not twice
    member = {"member": {"label": "3p4"}, "point": {}, "ties": [t]}
    (tmp_path / "member~3p4.json").write_text(json.dumps(member))
    rows = tie_rows(tmp_path)
    assert [r["run"] for r in rows] == ["a/width~4.json", "family~p.json:3p4"]
    assert rows[0]["gap"] == 5e-7 and rows[0]["other"] == "anti-symmetric 3.5 stable branch"
    assert "| a/width~4.json | B2->B3 | 5.00e-07 |" in markdown_table(rows)


def test_the_error_budget_adds_the_separated_families_corrections():
    """Film, wave and depth corrections around their shared middle member add up to a value
    with the summed bar, put beside the p family's (agree / unresolved / differs); a family
    missing, not asymptotic or naming other modes in its two finest members gives no sum;
    one whose coarsest alone differs contributes its finest with 3x the last change."""

    def fam(name, g, ext, bar, mode="period-doubling", verdict="stable", asymptotic=True):
        pt = {
            "name": "B2",
            "g_f": g,
            "mode": [mode] * 3 if isinstance(mode, str) else mode,
            "waves": [1.0] * 3,
            "g_f_extrapolated": ext,
            "error_bar": None if ext is None else bar / ext,
            "asymptotic": asymptotic,
        }
        return {"family": name, "points": [pt], "branches": [{"origin": "B2", "verdict": verdict}]}

    mid, pd = 0.2, "period-doubling"
    film = fam("film", [0.21, mid, 0.1999], 0.19989, 1e-6)
    wave = fam("wave", [0.205, mid, 0.19995], 0.19994, 2e-6)
    depth = fam("depth", [0.2000001, mid, 0.2], 0.2, 1e-9, verdict="unstable")
    g = mid + (0.19989 - mid) + (0.19994 - mid)
    p_at = lambda x, b: fam("p", [0.202, 0.1999, x], x, b)  # noqa: E731
    (row,) = budget.error_budget([film, wave, depth, p_at(g + 2e-6, 5e-6)])
    assert row["budget"][0] == pytest.approx(g) and row["budget"][1] == pytest.approx(3.001e-6)
    assert row["agree"] == "agree" and row["p_bar_holds"] is True
    assert row["verdicts"] == {
        "film": "stable",
        "wave": "stable",
        "depth": "unstable",
        "p": "stable",
    }
    table = budget.budget_table({(10.0, 2.5, 4.0): [film, wave, depth, p_at(g + 2e-6, 5e-6)]})
    assert "B2 (period-doubling)" in table and f"{g:.7f}" in table
    (row,) = budget.error_budget([film, wave, depth, p_at(g + 1e-5, 5e-6)])  # beyond both bars
    assert row["agree"] == "differs" and row["p_bar_holds"] is False
    (row,) = budget.error_budget([film, wave, depth, p_at(g + 1e-5, 5e-5)])  # bars > 1e-4 g
    assert row["agree"] == "unresolved" and row["p_bar_holds"] is True
    p = p_at(g, 5e-6)
    p["points"][0]["mode"] = ["anti-symmetric"] * 3
    assert "agree" not in budget.error_budget([film, wave, depth, p])[0]  # another instability
    assert budget.error_budget([film, depth, p])[0]["why"] == "no wave family"
    # the wave family's coarsest names another mode: its finest member, 3x the last change
    two = fam("wave", [0.205, mid, 0.19995], None, None, mode=["anti-symmetric", pd, pd])
    (row,) = budget.error_budget([film, two, depth])
    assert row["how"]["wave"] == "two finest" and row["bars"]["wave"] == pytest.approx(1.5e-4)
    assert row["budget"][0] == pytest.approx(0.19989 + 0.19995 - mid)
    other = fam("wave", [0.205, mid, 0.19995], None, None, mode=[pd, pd, "anti-symmetric"])
    assert "different modes" in budget.error_budget([film, other, depth])[0]["why"]
    slow = fam("wave", [0.205, mid, 0.19995], 0.19995, 5e-2, asymptotic=False)
    assert "not asymptotic" in budget.error_budget([film, slow, depth])[0]["why"]
    moved = fam("wave", [0.205, mid * (1 + 1e-6), 0.19995], 0.19994, 2e-6)
    assert budget.error_budget([film, moved, depth])[0]["why"] == "the middle members differ"


def test_only_a_family_of_degrees_gets_the_bar_floor(monkeypatch, capsys):
    """The same B1 values (contraction 0.05) in the p family (degrees on one mesh) and in the
    wave family (three meshes): the p family's bar is a third of the last change, the wave
    family's 3x the Aitken correction. And the --member CLI prints one member's run (JSON),
    refusing --out beside it."""
    from wrinkle.cli import main

    xs = [1.0, 0.9, 0.895]  # d1 = -0.1, d2 = -0.005
    labels = {"p": ("3p3", "3p4", "3p5"), "wave": ("wave4", "wave8", "wave16")}
    table = {lab: [_pt("B1", x)] for fam in labels.values() for lab, x in zip(fam, xs, strict=True)}
    monkeypatch.setattr(cv, "run_member", _fake_run(table))
    point = cv.Point(10.0, 1.0, 2.0, max_depth=1)
    (p,) = cv.study(point, "p")["points"]
    (w,) = cv.study(point, "wave")["points"]
    ext = 0.895 - 0.005**2 / (-0.005 + 0.1)
    assert p["g_f_extrapolated"] == pytest.approx(ext) == w["g_f_extrapolated"]
    assert w["error_bar"] * ext == pytest.approx(3 * (0.895 - ext))
    assert p["error_bar"] * ext == pytest.approx(0.005 / 3)
    argv = ["convergence", "--mu-ratio", "10", "--growth-ratio", "1", "--width-over-lcrw", "2"]
    argv += ["--max-depth", "1", "--member", "wave8", "--json"]
    assert main(argv) == 0
    run = json.loads(capsys.readouterr().out)
    assert run["member"]["label"] == "3p4" and "value" not in run["member"]
    assert run["points"][0]["g_f"] == 0.9
    with pytest.raises(SystemExit) as exc:
        main(argv + ["--out", "x.nc"])
    assert exc.value.code == 2 and "--member" in capsys.readouterr().err


def test_the_error_budget_gives_report_rows_that_can_come_out_either_way(tmp_path):
    """budget_rows: the separated families' sum against the p family's value as a row per
    observable point (agree -> reproduced, apart -> differs, no sum -> unresolved) and one
    for the branch's verdict in the four families; points without the separated families
    give no rows."""
    from wrinkle.verify import path as vp

    def fam(name, g, ext, bar, verdict="stable", mu=10.0):
        pt = {
            "name": "B2",
            "g_f": g,
            "mode": ["period-doubling"] * 3,
            "waves": [1.0] * 3,
            "g_f_extrapolated": ext,
            "error_bar": None if ext is None else bar / ext,
            "asymptotic": True,
        }
        d = {"family": name, "mu_ratio": mu, "growth_ratio": 2.5, "width_over_lcrw": 4.0}
        d["members"] = [{"label": f"{name}{k}", "runtime_s": 10.0} for k in range(3)]
        d["points"], d["branches"] = [pt], [{"origin": "B2", "verdict": verdict}]
        f = tmp_path / f"{name}-{mu:g}.json"
        f.write_text(json.dumps(d))
        return str(f)

    mid = 0.2
    sep = [
        fam("film", [0.21, mid, 0.1999], 0.19989, 1e-6),
        fam("wave", [0.205, mid, 0.19995], 0.19994, 2e-6),
        fam("depth", [0.2000001, mid, 0.2], 0.2, 1e-9),
    ]
    g = mid + (0.19989 - mid) + (0.19994 - mid)
    alone = fam("p", [0.3, 0.29, 0.289], 0.289, 1e-6, mu=5.0)  # no separated families there
    value, branch = vp.budget_rows([*sep, fam("p", [0.202, 0.1999, g], g + 2e-6, 5e-6), alone])
    assert value.id == "path.convergence.mu10.rg2.5.w4.budget.B2" and value.status == "reproduced"
    assert value.error == pytest.approx(-2e-6 / (g + 2e-6)) and value.against == "mesh"
    assert branch.status == "reproduced" and value.runtime_s == 120.0  # 12 distinct members
    value, _ = vp.budget_rows([*sep, fam("p", [0.202, 0.1999, g], g + 1e-5, 5e-6)])
    assert value.status == "differs"
    value, _ = vp.budget_rows([*sep, fam("p", [0.202, 0.1999, g], g + 1e-5, 5e-5)])
    assert value.status == "unresolved"  # within, only through bars wider than 1e-4
    sep[2] = fam("depth", [0.2000001, mid, 0.2], 0.2, 1e-9, verdict="unstable")
    value, branch = vp.budget_rows([*sep[:2], sep[2], fam("p", [0.2, 0.1999, g], g, 5e-6)])
    assert value.status == "reproduced" and branch.status == "unresolved"
    value, branch = vp.budget_rows([*sep[:2], fam("p", [0.2, 0.1999, g], g, 5e-6)])
    assert value.status == "unresolved" and "no depth family" in value.ours


def test_the_p_bar_row_checks_the_p_familys_bar_one_degree_up(tmp_path):
    """p_bar_rows: p = 4-6's value inside p = 3-5's bar -> reproduced, outside -> differs
    (the floor's assumption fails there), another mode in a member -> no row."""
    from wrinkle.verify import path as vp

    def fam(name, g, ext, bar, mode="period-doubling"):
        pt = {"name": "B2", "g_f": g, "mode": [mode] * 3, "waves": [2.0] * 3}
        pt.update(g_f_extrapolated=ext, error_bar=bar)
        d = {"family": name, "mu_ratio": 3.5, "growth_ratio": 1.0, "width_over_lcrw": 4.0}
        d["members"] = [{"label": f"{name}{k}", "runtime_s": 5.0} for k in range(3)]
        d["points"] = [pt]
        f = tmp_path / f"{name}.json"
        f.write_text(json.dumps(d))
        return str(f)

    p = fam("p", [0.293823, 0.293646, 0.29363], 0.29363, 1.3e-4)
    (row,) = vp.p_bar_rows([p, fam("p6", [0.293646, 0.29363, 0.293628], 0.2936283, 1.6e-5)])
    assert row.id == "path.convergence.mu3.5.rg1.w4.p.B2.p_bar" and row.status == "reproduced"
    assert row.error == pytest.approx(0.29363 - 0.2936283) and row.runtime_s == 15.0
    (row,) = vp.p_bar_rows([p, fam("p6", [0.293646, 0.29363, 0.2935], 0.2935, 1e-6)])
    assert row.status == "differs"  # 4.4e-4 below, the bar 1.3e-4
    assert vp.p_bar_rows([p, fam("p6", [0.3, 0.3, 0.3], 0.3, 0.0, mode="anti-symmetric")]) == []
    assert vp.p_bar_rows([p]) == []


def _state_tie(onset, ends, outcome="stable branch", mode="period-quintupling"):
    """B1's near-tie whose other child meets ``mode`` at ``onset`` and (``--tie-states``)
    the states born there lose stability at ``ends``, ``[(g_f, mode)]``."""
    tie = _tie(7e-3, "stable branch", outcome, decides="B2", g=onset / (1 + 7e-3))
    tie["origin"] = "B1"
    tie["other"].update(g_f=onset, mode=mode, waves=3.0)
    tie["other"]["states"] = [
        {
            "g_f_from": onset,
            "g_f_to": e,
            "mode": m,
            "waves": 3.5,
            "kind": "bifurcation",
            "outcome": "jump",
        }
        for e, m in ends
    ]
    return tie


def test_the_states_a_ties_other_child_meets_get_an_onset_and_ends_with_bars(monkeypatch, tmp_path):
    """Fig 9's states off the loading path (``--tie-states``): where B1's other child loses
    stability (the states' onset) and where each state born there loses it again, matched
    over the members by the eigenmode there, and the last of them (the end of the stable
    range), extrapolated like a bifurcation point; the branch's verdict from the two finest
    members; a member whose other child meets another pattern leaves the onset
    unextrapolated."""
    members = [families.Member(n, LEVELS[3], d, d) for n, d in (("a", 3), ("b", 4), ("c", 5))]
    table = {m.label: [_pt("B1", 0.1, mode="sinusoidal")] for m in members}
    # geometric with rho = 0.5: Aitken 0.18 (onset), 0.23 (state "x"), 0.26 (state "y")
    ties = {
        "a": [_state_tie(0.2, [(0.30, "y"), (0.25, "x")])],
        "b": [_state_tie(0.19, [(0.24, "x"), (0.28, "y")])],
        "c": [_state_tie(0.185, [(0.27, "y"), (0.235, "x")])],
    }
    monkeypatch.setattr(cv, "run_member", _fake_run(table, ties))
    point = cv.Point(10.0, 2.5, 5.0, tie_states=True)
    (oc,) = cv.study(point, members=members)["other_children"]
    assert oc["name"] == "B1 other child" and oc["mode_agrees"]
    assert oc["g_f_extrapolated"] == pytest.approx(0.18)
    assert oc["error_bar"] == pytest.approx(3 * 0.005 / 0.18)
    assert oc["stable"] == [True, True, True] and oc["verdict"] == "stable"
    ends = {e["end_mode"]: e["g_f_extrapolated"] for e in oc["ends"]}
    assert ends == {"x (3.5 waves)": pytest.approx(0.23), "y (3.5 waves)": pytest.approx(0.26)}
    assert oc["range_end"]["g_f_extrapolated"] == pytest.approx(0.26)
    assert oc["end_outcomes"] == [["jump", "jump"]] * 3
    ties["c"][0]["other"]["states"][0]["outcome"] = "stable branch"  # the later-ending one
    (oc,) = cv.study(point, members=members)["other_children"]
    assert oc["end_outcomes"][2] == ["jump", "stable branch"]
    ds = to_dataset(cv.study(point, members=members))
    assert float(ds["range_end_g_f_extrapolated"].sel(other_child="B1 other child")) == (
        pytest.approx(0.26)
    )
    write_dataset(ds, tmp_path / "f.nc")
    # the coarsest member's last state ends at another eigenmode: the two finest decide
    ties["a"] = [_state_tie(0.2, [(0.30, "z"), (0.25, "x")])]
    (oc,) = cv.study(point, members=members)["other_children"]
    assert oc["range_end"]["g_f_extrapolated"] == pytest.approx(0.26)
    assert oc["range_end"]["mode"] == ["z", "y", "y"]
    assert [e["g_f_extrapolated"] for e in oc["ends"]] == [pytest.approx(0.23), None, None]
    # the finest member's state is unstable at its onset: the two finest disagree
    ties["c"] = [_state_tie(0.185, [], outcome="jump")]
    (oc,) = cv.study(point, members=members)["other_children"]
    assert oc["verdict"] == "unresolved" and oc["g_f_extrapolated"] == pytest.approx(0.18)
    assert oc["range_end"]["g_f"][2] is None and oc["range_end"]["g_f_extrapolated"] is None
    # another pattern at one member: nothing to extrapolate, no verdict
    ties["b"] = [_state_tie(0.19, [(0.24, "x")], mode="period-tripling")]
    (oc,) = cv.study(point, members=members)["other_children"]
    assert not oc["mode_agrees"] and oc["g_f_extrapolated"] is None
    assert oc["verdict"] == "unresolved"


def test_a_member_run_written_before_tie_states_combines_at_its_default(monkeypatch):
    table = {m: [_pt("B1", 1.0 - 0.1 * i)] for i, m in enumerate(("3p3", "3p4", "3p5"))}
    monkeypatch.setattr(cv, "run_member", _fake_run(table))
    point = cv.Point(10.0, 1.0, 2.0, max_depth=2)
    runs = [cv.member_run(point, m) for m in ("3p3", "3p4", "3p5")]
    for r in runs:
        del r["point"]["tie_states"]
    assert cv.study(point, "p", runs=runs)["other_children"] == []
    with pytest.raises(ValueError, match="tie_states False != True"):
        cv.study(replace(point, tie_states=True), "p", runs=runs)


def test_the_p_familys_finest_members_decide_a_fig9_state(tmp_path):
    """A p family at a Fig 9 width: its rows (onset against the scene's level 4, the
    branch's verdict, the states' ends), and its members join the scene's levels, so that
    level 3 at p = 4 and 5 decide whether the paper's state is found stable."""
    from wrinkle.verify import multistability as vm

    members = [
        {"label": lab, "degree": p, "mesh_level": 3, "runtime_s": 1.0}
        for lab, p in (("3p3", 3), ("3p4", 4), ("3p5", 5))
    ]
    oc = {
        "origin": "B1",
        "name": "B1 other child",
        "mode": ["period-quintupling"] * 3,
        "waves": [3.0] * 3,
        "mode_agrees": True,
        "g_f": [0.1553, 0.15492, 0.154917],
        "g_f_extrapolated": 0.154917,
        "error_bar": 1e-5,
        "contraction": 0.015,
        "observed_order": 1.0,
        "stable": [True, True, True],
        "verdict": "stable",
        "ends": [],
        "range_end": {
            "mode": ["anti-symmetric"] * 3,
            "g_f": [0.1555, 0.1550, 0.15508],
            "g_f_extrapolated": 0.15508,
            "error_bar": 1e-5,
            "contraction": 0.16,
            "observed_order": 1.0,
        },
    }
    fam = {"family": "p", "width_over_lcrw": 5.0, "members": members, "other_children": [oc]}
    # the scene's level-4 search reached a state of this pattern and onset stable to 0.1889
    search = [
        {
            "shape": "dents every 5 at 2.5",
            "stable_pattern": "period-quintupling",
            "g_f_from": 0.15507,
            "g_f_to": 0.1889,
        }
    ]
    scene = {"ties": [_state_tie(0.15507, [])], "runtime_s": 1.0, "search": search}
    rows = {r.id: r for r in vm.family_rows(scene, 5.0, fam, 4)}
    onset = rows["multistability.L5.p.B1_other_child.onset"]
    assert onset.reference == "0.155070" and onset.status == "reproduced"  # 1e-3 < 1e-2
    assert rows["multistability.L5.p.B1_other_child.branch"].status == "reproduced"
    end = rows["multistability.L5.p.B1_other_child.range_end"]
    assert end.reference == "0.188900" and end.status == "differs"
    search[0]["g_f_to"] = 0.1551
    assert vm.family_rows(scene, 5.0, fam, 4)[-1].status == "reproduced"
    fam["other_children"][0]["range_end"]["g_f_extrapolated"] = None
    assert vm.family_rows(scene, 5.0, fam, 4)[-1].status == "unresolved"
    fam["other_children"][0]["range_end"]["g_f_extrapolated"] = 0.15508
    assert vm.family_flags(fam, "period-quintupling") == {(3, 3): True, (4, 3): True, (5, 3): True}
    assert vm.family_flags(fam, "period-septupling") == {(3, 3): None, (4, 3): None, (5, 3): None}
    levels, members = vm.with_family({(3, 4): True, (3, 3): False}, fam, "period-quintupling")
    assert levels == {(3, 3): True, (3, 4): True, (4, 3): True, (5, 3): True}
    assert members == [(3, 3), (4, 3), (5, 3)]
    oc["stable"] = [True, True, False]
    levels, _ = vm.with_family({(3, 4): True}, fam, "period-quintupling")
    from wrinkle.verify.report import by_verdict

    assert by_verdict(True, levels, can_differ=False) == "unresolved"
    oc["stable"] = [True, False, False]
    levels, _ = vm.with_family({(3, 4): True}, fam, "period-quintupling")
    assert by_verdict(True, levels, can_differ=False) == "not reproduced"
