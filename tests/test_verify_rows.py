"""Every status of every row builder of the verification report, from synthetic inputs.

The builders decide through :mod:`wrinkle.verify.report`; these tests feed each one inputs
that must give each status it can give, including the ones against us (``differs``,
``not reproduced``, ``unresolved``)."""

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from wrinkle.verify.report import (
    DIFFERS,
    NOT_REPRODUCED,
    REPRODUCED,
    UNRESOLVED,
    Printed,
    Row,
    load_paper_values,
)


def _pv(tmp_path, text):
    p = tmp_path / "pv.yaml"
    p.write_text(text)
    return load_paper_values(p)


def _status(rows, rid):
    return next(r for r in rows if r.id == rid).status


# --- linear stage ----------------------------------------------------------------------------


def test_critical_rows_reproduced_differs_not_reproduced(tmp_path):
    from wrinkle.analytic import critical as crit
    from wrinkle.verify.critical import critical_state_rows

    thr = crit.biot_threshold(2.5, 0.49)  # 2.06321...
    pv = _pv(
        tmp_path,
        f"""critical_state:
  - {{what: a, mu_ratio: 2.5, growth_ratio: {thr:.4f}, tol: 0.005}}
  - {{what: b, mu_ratio: 2.5, growth_ratio: 2.065, tol: 0.005}}
  - {{what: c, mu_ratio: 2.5, local_minimum_exists_at_growth_ratio: [2.0, 3.0],
      no_local_minimum_at_growth_ratio: [3.0]}}
""",
    )
    pv["critical_state"][1]["mu_ratio"] = Printed(2.5, "2.5")
    rows = critical_state_rows(pv, 0.49)
    # the YAML's tol 0.005 is not used: half a unit of the printed last digit
    assert [r.status for r in rows[:2]] == [REPRODUCED, DIFFERS]
    assert rows[1].tol == pytest.approx(5e-4) and rows[1].error_bar < 1e-9
    exists = [r.status for r in rows[2:]]
    assert exists == [REPRODUCED, NOT_REPRODUCED, REPRODUCED]  # none at 3: the claim fails


def test_accuracy_rows_against_the_theory():
    from wrinkle.verify.critical import ORDERS, accuracy_rows

    attrs = {name: expect for name, expect, _ in ORDERS}
    acc = xr.Dataset(
        {
            "solver_rel_err_g": (("level", "mu"), np.array([[1e-6], [1e-13]])),
            "solver_runtime": (("level", "mu"), np.array([[0.1], [0.2]])),
        },
        attrs=attrs,
    )
    assert {r.status for r in accuracy_rows(acc)} == {REPRODUCED}
    acc.attrs["order_err_kh_first"] = 1.3
    acc["solver_rel_err_g"][-1, 0] = 1e-8
    rows = accuracy_rows(acc)
    assert _status(rows, "accuracy.order_err_kh_first") == DIFFERS
    # the same solver at its tightest settings: our own setting, not a second method
    assert rows[-1].status == DIFFERS and rows[-1].against == "mesh"


def test_the_limit_rows_are_reproduced():
    """Our solver against closed forms: the Biot root of the cubic, the flat curve of a
    homogeneous half-space and the nu -> 0.5 limit of g2; the printed +3/20 differs."""
    from wrinkle.verify.critical import biot_strain_exact, limit_rows

    assert biot_strain_exact() == pytest.approx(0.456311, abs=5e-7)
    rows = limit_rows(0.49)
    assert [r.status for r in rows] == [REPRODUCED, REPRODUCED, REPRODUCED, DIFFERS]
    assert not any(r.defect for r in rows)


# --- weakly nonlinear stage --------------------------------------------------------------


def _verdicts(mus, lo, hi, rc, delta=0.02):
    n = len(mus)
    rc = np.asarray(rc, float)
    v = {
        "supercritical_lo": ("mu_ratio", np.array(lo)),
        "supercritical_hi": ("mu_ratio", np.array(hi)),
        "growth_ratio_lo": ("mu_ratio", rc * (1 - delta)),
        "growth_ratio_hi": ("mu_ratio", rc * (1 + delta)),
        "growth_ratio_c1": ("mu_ratio", rc),
        "c1_fe_lo": ("mu_ratio", np.full(n, 0.1)),
        "c1_fe_hi": ("mu_ratio", np.full(n, -0.1)),
    }
    return xr.Dataset(v, coords={"mu_ratio": np.array(mus, float)}, attrs={"delta": delta})


def test_the_meeting_point_is_decided_by_the_fe_verdicts_at_the_quoted_ratio():
    from wrinkle.analytic import critical as crit
    from wrinkle.verify.c1 import transition_rows

    rb = crit.biot_threshold(6.31, 0.49)
    quoted = Printed(6.31, "6.31")
    # our c1 = 0 ratio 3 % above the Biot threshold, the FE bracket (+-2 %) confirming it
    rows = transition_rows(
        quoted, 5.3856, 3.75, 1e-6, 0.49, _verdicts([6.31], [1], [0], [1.03 * rb])
    )
    assert [r.status for r in rows] == [DIFFERS, DIFFERS]
    # within the FE bracket: the FE cannot tell
    v = _verdicts([6.31], [1], [0], [1.01 * rb])
    assert transition_rows(quoted, 5.3856, 3.75, 1e-6, 0.49, v)[1].status == UNRESOLVED
    # the FE does not confirm the c1 = 0 boundary there
    v = _verdicts([6.31], [1], [1], [1.03 * rb])
    assert transition_rows(quoted, 5.3856, 3.75, 1e-6, 0.49, v)[1].status == UNRESOLVED
    # our meeting point at the quoted one, within the bar
    assert transition_rows(quoted, 6.3101, 3.75, 1e-5, 0.49)[0].status == REPRODUCED
    assert transition_rows(quoted, 6.3101, 3.75, 1e-2, 0.49)[0].status == UNRESOLVED


# --- FE stage ----------------------------------------------------------------------------


def _table2_ds(L, waves, g, gx, waves_p=None):
    from wrinkle.prestate import nominal_strain

    g, gx = np.array([g], float), np.array([gx], float)
    v = {"L_over_hf": (("growth_ratio",), [L]), "L_crw_exact": (("growth_ratio",), [L / 4])}
    for sfx, w in (("", waves), ("_paper_width", waves_p or waves)):
        v["g_f" + sfx] = (("growth_ratio", "point"), g)
        v["g_f_exact" + sfx] = (("growth_ratio", "point"), gx)
        v["eps_f" + sfx] = (("growth_ratio", "point"), nominal_strain(g))
        v["eps_s" + sfx] = (("growth_ratio", "point"), nominal_strain(2.065 * g))
        v["waves" + sfx] = (("growth_ratio", "point"), np.array([w], float))
        v["runtime" + sfx] = (("growth_ratio",), [1.0])
    return xr.Dataset(v, coords={"growth_ratio": [2.065]})


TABLE2 = """table2:
  - {growth_ratio: 2.065, L_over_hf: 67.4701, g_f_cr: 0.4090, eps_f_cr: 0.2555, eps_s_cr: 0.5479,
     waves: [4, 3.5, 4.5]}
"""


def test_table2_rows_on_our_width(tmp_path):
    from wrinkle.prestate import nominal_strain
    from wrinkle.verify.fe import table2_rows

    pv = _pv(tmp_path, TABLE2)
    e = pv["table2"][0]
    e["eps_f_cr"] = Printed(round(float(nominal_strain(0.40902)), 4), "0.2555")
    e["eps_s_cr"] = Printed(round(float(nominal_strain(2.065 * 0.40902)), 4), "0.5479")
    # FE 0.40902 (exact 0.40901): the paper's 0.4090 within half a unit
    rows = table2_rows(
        pv, _table2_ds(67.4701, [4, 3.5, 4.5], [0.40902, 0.41, 0.42], [0.40901, 0.409995, 0.41998])
    )
    assert _status(rows, "fe.table2.rg2.065.width") == REPRODUCED
    assert _status(rows, "fe.table2.rg2.065.waves") == REPRODUCED
    assert _status(rows, "fe.table2.rg2.065.g_f_cr") == REPRODUCED
    assert not any(".paper_width" in r.id for r in rows)  # one row per quantity
    assert (
        "on our width L/h_f = 67.4701"
        in next(r for r in rows if r.id == "fe.table2.rg2.065.g_f_cr").note
    )
    # our width 67.5393 (0.1 % wider), FE 0.40850: both differ from the paper's numbers
    ds = _table2_ds(67.5393, [4, 4.5, 3.5], [0.40850, 0.41, 0.42], [0.40849, 0.409995, 0.41998])
    rows = table2_rows(pv, ds)
    assert _status(rows, "fe.table2.rg2.065.width") == DIFFERS
    assert _status(rows, "fe.table2.rg2.065.g_f_cr") == DIFFERS
    # our order is the exact finite-model order, the paper's is not: differs
    assert _status(rows, "fe.table2.rg2.065.waves") == DIFFERS
    # the FE's own error larger than the gap between two modes: the exact order of the same
    # modes decides, whichever order the FE found (here the FE's points come 4, 3.5, 4.5)
    g = [0.40850, 0.41012, 0.40998]
    ds = _table2_ds(67.5393, [4, 4.5, 3.5], g, [0.40849, 0.41, 0.4101])
    r = next(r for r in table2_rows(pv, ds) if r.id == "fe.table2.rg2.065.waves")
    assert r.status == DIFFERS and r.ours == "4 4.5 3.5 (exact: the FE does not resolve it)"
    ds = _table2_ds(67.5393, [4, 4.5, 3.5], g, [0.40849, 0.4101, 0.41])
    assert _status(table2_rows(pv, ds), "fe.table2.rg2.065.waves") == REPRODUCED
    # two modes closer than the paper's printed g_f (5e-5) are one point at its precision:
    # either order reproduces it
    g = [0.40850, 0.41001, 0.41]
    ds = _table2_ds(67.5393, [4, 4.5, 3.5], g, [0.40849, 0.410004, 0.410006])
    assert _status(table2_rows(pv, ds), "fe.table2.rg2.065.waves") == REPRODUCED
    # a large FE error straddles the printed tolerance
    ds = _table2_ds(67.4701, [4, 3.5, 4.5], [0.40904, 0.41, 0.42], [0.40895, 0.409995, 0.41998])
    assert _status(table2_rows(pv, ds), "fe.table2.rg2.065.g_f_cr") == UNRESOLVED
    assert _status(rows, "fe.table2.vs_exact") == REPRODUCED


def test_table2_strains_are_one_finding_with_their_growth(tmp_path):
    """The paper's eps_f, eps_s are checked once, against the strains of its own g_f (no FE
    involved): no rows of their own per width."""
    from wrinkle.verify.fe import table2_rows

    pv = _pv(tmp_path, TABLE2)
    e = pv["table2"][0]
    ds = _table2_ds(67.4701, [4, 3.5, 4.5], [0.40902, 0.41, 0.42], [0.40901, 0.409995, 0.41998])
    e["eps_f_cr"], e["eps_s_cr"] = Printed(0.2903, "0.2903"), Printed(0.4579, "0.4579")
    rows = {r.id: r for r in table2_rows(pv, ds)}
    assert not any("eps" in i for i in rows)
    # 0.4090 / 1.4090 = 0.290277 and 2.065 x 0.4090 = 0.844585 -> 0.457895: both printed right
    assert rows["fe.table2.rg2.065.strains"].status == REPRODUCED
    assert "eps_f = 0.290" in rows["fe.table2.rg2.065.g_f_cr"].note
    e["eps_s_cr"] = Printed(0.4590, "0.4590")  # 1.1e-3 off the strain of its g_f
    rows = {r.id: r for r in table2_rows(pv, ds)}
    assert rows["fe.table2.rg2.065.strains"].status == DIFFERS


def test_fe_verdict_rows_can_fail():
    """Every computed ratio must bracket the boundary, with one on each side of the meeting
    point; no meeting point, a ratio that disagrees or an empty side is a defect."""
    from wrinkle.verify.fe import verdict_rows

    boundary = xr.Dataset({"transition_mu_ratio": 5.0})
    rc = [1.0, 1.1]
    agg = [verdict_rows(_verdicts([2.5, 8.0], [1, 1], [0, 0], rc), boundary)[-1]]
    agg.append(verdict_rows(_verdicts([2.5, 8.0], [1, 1], [0, 0], rc), None)[-1])
    agg.append(verdict_rows(_verdicts([2.5, 8.0], [1, 0], [0, 0], rc), boundary)[-1])
    agg.append(verdict_rows(_verdicts([2.5, 3.0], [1, 1], [0, 0], rc), boundary)[-1])
    assert [r.status for r in agg] == [REPRODUCED] + 3 * [NOT_REPRODUCED]
    assert all(r.defect for r in agg[1:]) and "no meeting point" in agg[1].note
    rows = verdict_rows(_verdicts([2.5, 8.0], [1, 0], [0, 0], rc), boundary)
    assert [r.status for r in rows[:2]] == [REPRODUCED, NOT_REPRODUCED]


# --- path stage --------------------------------------------------------------------------


def _point(label, mode, waves, stable, g=0.1):
    return {
        "label": label,
        "g_f": g,
        "mode": mode,
        "waves": waves,
        "kind": "bifurcation",
        "stable_branch": stable,
        "on_observable_path": True,
    }


SEQ10 = [
    ("sinusoidal", 4.0, True),
    ("period-doubling", 2.0, True),
    ("anti-symmetric", 3.5, True),
    ("anti-symmetric", 1.5, False),
]
PHASES10 = ["flat", "sinusoidal", "period-doubling", "anti-symmetric", "crease"]


def _run(path, points, patterns, stop="crease", crease=True):
    """An exploration summary: bifurcation points ``(mode, waves, stable)`` and the observable
    intervals ``patterns``."""
    pts = [_point(f"B{i + 1}", m, w, s, g=0.1 + 0.01 * i) for i, (m, w, s) in enumerate(points)]
    bounds = [0.0] + [p["g_f"] for p in pts] + [0.5]
    obs = [
        {"g_f_from": a, "g_f_to": b, "pattern": p}
        for a, b, p in zip(bounds[:-1], bounds[1:], patterns, strict=False)
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    d = {
        "runtime_s": 1.0,
        "bifurcation_points": pts,
        "observable_path": obs,
        "stop": stop,
        "crease": crease,
    }
    path.write_text("BLAS warning\n" + json.dumps(d))  # the reader skips to the first brace
    return str(path)


def _run_at(tmp_path, mu, points=SEQ10, patterns=PHASES10, rg=1, **kw):
    return _run(
        tmp_path / f"path/mu_ratio~{mu:g}/growth_ratio~{rg:g}/width~4.json", points, patterns, **kw
    )


CFG = {
    "path": {"mesh": 3},
    "accuracy_path": {
        "level_check": {
            "width_over_lcrw": 4,
            "points": [
                {"mu_ratio": 10.0, "growth_ratio": 1.0, "meshes": [2, 4]},
                {"mu_ratio": 2.75, "growth_ratio": 1.0, "meshes": [4]},
            ],
        }
    },
}


def _check(tmp_path, mu, level, points=SEQ10, patterns=PHASES10, rg=1, tag=""):
    d = tmp_path / f"check{tag}/mu_ratio~{mu:g}/growth_ratio~{rg:g}/width~4/mesh~{level}.json"
    return _run(d, points, patterns)


PV_PATH = {
    "phase_uniform_growth": {
        "stable_sinusoidal_for_mu_ratio_above": Printed(1.753, "1.753"),
        "stable_period_doubling_for_mu_ratio_above": Printed(2.5, "2.5"),
        "stable_period_quadrupling_for_mu_ratio_above": Printed(16, "16"),
        "crease": "always via an unstable path from an anti-symmetric point",
    }
}


def _path_rows(tmp_path, base, checks, mu_c1=None, c1_res=None):
    from wrinkle.verify.path import level_evidence, path_rows

    ev = level_evidence(checks, [base], CFG)
    return path_rows(PV_PATH, [base], 3, ev, mu_c1, c1_res), ev


def test_a_post_critical_verdict_without_a_converged_family_is_unresolved(tmp_path):
    """One discretisation, or the 16-node levels 3 and 4 agreeing, decide nothing on the
    post-critical path: the rows say unresolved and what would decide them, whatever the
    verdict (the p family's tests: tests/test_path_convergence.py)."""
    from wrinkle.verify.path import NO_FAMILY

    base = _run_at(tmp_path, 10)
    # one level: a stable pattern after doubling at 10 (paper: only above 16)
    rows, _ = _path_rows(tmp_path, base, [])
    for kind in ("after", "doubling"):
        r = next(r for r in rows if r.id == f"path.mu10.{kind}")
        assert r.status == UNRESOLVED and NO_FAMILY in r.note
    # the sinusoid's verdict is decided at B1, converged on every discretisation
    assert _status(rows, "path.mu10.sinusoidal") == REPRODUCED
    # level 4 agrees with level 3 (level 2 does not): still unresolved, the levels named
    jump = ["flat", "sinusoidal", "period-doubling", "unstable: jump"]
    coarse = _check(tmp_path, 10, 2, patterns=jump)
    fine = _check(tmp_path, 10, 4)
    rows, _ = _path_rows(tmp_path, base, [coarse, fine])
    r = next(r for r in rows if r.id == "path.mu10.after")
    assert r.status == UNRESOLVED and "#path.level_check.mu10.rg1.mesh4" in r.evidence
    assert "level 2: none (jump), level 3: stable branch" in r.note
    assert r.ours == "unresolved"  # the levels agree, but they decide nothing
    # level 4 disagrees: unresolved
    fine = _check(tmp_path, 10, 4, patterns=jump, tag="b")
    rows, _ = _path_rows(tmp_path, base, [fine])
    assert _status(rows, "path.mu10.after") == UNRESOLVED


def test_a_sinusoidal_verdict_near_the_c1_sign_change_is_unresolved(tmp_path):
    base = _run_at(tmp_path, 1.8, [("sinusoidal", 4.0, False)], ["flat", "unstable: jump"])
    rows, _ = _path_rows(tmp_path, base, [])
    assert _status(rows, "path.mu1.8.sinusoidal") == NOT_REPRODUCED
    rows, _ = _path_rows(tmp_path, base, [], mu_c1=1.7785, c1_res=0.02)
    assert _status(rows, "path.mu1.8.sinusoidal") == UNRESOLVED
    rows, _ = _path_rows(tmp_path, base, [], mu_c1=1.7785, c1_res=0.001)
    assert _status(rows, "path.mu1.8.sinusoidal") == NOT_REPRODUCED


def test_the_sequence_row_decides_the_stability_structure(tmp_path):
    from wrinkle.verify.path import sequence_status

    paper = [("sinusoidal", True), ("period-doubling", True), ("period-quadrupling", False)]
    fam = ((3, 3), (4, 3), (5, 3))

    def members(*structures):  # the scene's run is the p = 3 member
        return dict(zip(fam, structures, strict=True))

    # without a converged family nothing is decided, agreeing or not
    assert sequence_status({3: list(paper)}, paper, 3)[0] == UNRESOLVED
    restab = [("sinusoidal", True), ("period-doubling", True), ("period-quadrupling", True)]
    status, why = sequence_status({3: restab, 4: restab}, paper, 3)
    assert status == UNRESOLVED and "B3 is stable on the scene's run (paper: unstable)" in why
    assert "no refinement family" in why
    # with one: its two finest decide
    assert sequence_status(members(paper, paper, paper), paper, fam[0], family=fam)[0] == (
        REPRODUCED
    )
    renamed = [("sinusoidal", True), ("period-doubling", True), ("anti-symmetric", False)]
    status, why = sequence_status(members(renamed, paper, paper), paper, fam[0], family=fam)
    assert status == REPRODUCED and "mode labels differ: B3 anti-symmetric" in why
    assert sequence_status(members(restab, restab, restab), paper, fam[0], family=fam)[0] == (
        DIFFERS
    )
    # p = 3 alone differs, the finer two are the paper's: reproduced (the family overturns it)
    assert sequence_status(members(restab, paper, paper), paper, fam[0], family=fam)[0] == (
        REPRODUCED
    )
    assert sequence_status(members(paper, restab, paper), paper, fam[0], family=fam)[0] == (
        UNRESOLVED
    )
    # the family overturns the scene at B2 and then differs itself at B3: differs, not a
    # reproduction stopped at the first disagreement
    b2_off = [("sinusoidal", True), ("period-doubling", False), ("period-quadrupling", False)]
    status, why = sequence_status(members(b2_off, restab, restab), paper, fam[0], family=fam)
    assert status == DIFFERS and "branch at B3" in why and "level 3 p = 5: stable" in why
    status, why = sequence_status({3: paper[:2]}, paper, 3, stop="crease")
    assert status == NOT_REPRODUCED and "beyond our exploration's end (stop: crease)" in why
    # from the files: mu = 10, our B3 branch stable on levels 3 and 4
    base = _run_at(tmp_path, 10)
    rows, _ = _path_rows(tmp_path, base, [_check(tmp_path, 10, 4)])
    r = next(r for r in rows if r.id == "path.mu10.sequence")
    assert r.status == UNRESOLVED and "level 4: stable" in r.note  # 16-node levels only


def test_the_side_band_after_doubling_takes_the_papers_name():
    from wrinkle.verify.path import by_structure

    pts = [_point(f"B{i}", m, w, s) for i, (m, w, s) in enumerate(SEQ10)]
    assert [m for m, _ in by_structure(pts)] == [
        "sinusoidal",
        "period-doubling",
        "period-quadrupling",
        "anti-symmetric",
    ]
    assert by_structure([pts[0], pts[2]])[1][0] == "anti-symmetric"  # not after doubling


def test_the_crease_row_can_fail(tmp_path):
    rows, _ = _path_rows(tmp_path, _run_at(tmp_path, 10), [])
    assert _status(rows, "path.mu10.crease") == REPRODUCED
    base = _run_at(tmp_path, 50, stop="budget", crease=False)
    assert _status(_path_rows(tmp_path, base, [])[0], "path.mu50.crease") == NOT_REPRODUCED
    base = _run_at(tmp_path, 14, SEQ10[:2], PHASES10)  # a crease after a doubling point
    assert _status(_path_rows(tmp_path, base, [])[0], "path.mu14.crease") == NOT_REPRODUCED


def test_level_check_rows(tmp_path):
    from wrinkle.verify.path import level_check_rows

    base = _run_at(tmp_path, 10)
    jump = ["flat", "sinusoidal", "period-doubling", "unstable: jump"]
    coarse = _check(tmp_path, 10, 2, patterns=jump)
    fine = _check(tmp_path, 10, 4)
    _, ev = _path_rows(tmp_path, base, [coarse, fine])
    assert [r.status for r in level_check_rows(ev, CFG)] == [DIFFERS, REPRODUCED]
    _, ev = _path_rows(tmp_path, base, [coarse])
    assert [r.status for r in level_check_rows(ev, CFG)] == [UNRESOLVED]
    other = ["flat", "sinusoidal", "period-doubling", "period-quadrupling"]
    _, ev = _path_rows(tmp_path, base, [_check(tmp_path, 10, 4, patterns=other, tag="c")])
    assert [r.status for r in level_check_rows(ev, CFG)] == [UNRESOLVED]
    # a jump the scene's run followed to a crease is the check's jump
    crease = ["flat", "sinusoidal", "crease"]
    base = _run_at(tmp_path, 2.75, SEQ10[:1], crease)
    _, ev = _path_rows(
        tmp_path,
        base,
        [_check(tmp_path, 2.75, 4, SEQ10[:1], ["flat", "sinusoidal", "unstable: jump"])],
    )
    assert [r.status for r in level_check_rows(ev, CFG)] == [REPRODUCED]


def test_the_level_check_compares_the_growths_not_only_the_names(tmp_path):
    """The same phases and modes with B3 6 % away on the finer level: not a reproduction."""
    from wrinkle.verify.path import level_check_rows

    base = _run_at(tmp_path, 10)
    fine = Path(_check(tmp_path, 10, 4))
    text = fine.read_text()
    d = json.loads(text[text.index("{") :])
    d["bifurcation_points"][2]["g_f"] *= 1.06
    fine.write_text(json.dumps(d))
    _, ev = _path_rows(tmp_path, base, [str(fine)])
    (row,) = level_check_rows(ev, CFG)
    assert row.status == UNRESOLVED and "apart: B3 5.7%" in row.note
    d["bifurcation_points"][2]["g_f"] /= 1.06 * 1.005  # 0.5 %: within the 1 %
    fine.write_text(json.dumps(d))
    _, ev = _path_rows(tmp_path, base, [str(fine)])
    assert [r.status for r in level_check_rows(ev, CFG)] == [REPRODUCED]


def test_level_evidence_needs_the_scene_run_and_a_check(tmp_path):
    from wrinkle.verify.path import level_evidence

    base = _run_at(tmp_path, 10)
    assert level_evidence([_check(tmp_path, 10, 4)], [base], CFG)[0]["by_level"][4]["after"]
    assert level_evidence([], [base], CFG) == []
    other = _run_at(tmp_path, 2)
    assert level_evidence([_check(tmp_path, 10, 4)], [other], CFG) == []


# --- phase diagrams ----------------------------------------------------------------------


def _phases(cases, rg=1.0):
    """A phase dataset of FE cases ``[(mu_ratio, [phase, ...]), ...]`` at one r_g, or
    ``[(mu_ratio, r_g, [phase, ...])]``."""
    cases = [c if len(c) == 3 else (c[0], rg, c[1]) for c in cases]
    n = max(len(p) for *_, p in cases)
    ph = np.array([p + [""] * (n - len(p)) for *_, p in cases], dtype=object)
    return xr.Dataset(
        {
            "source": ("case", np.array(["FE"] * len(cases), dtype=object)),
            "growth_ratio": ("case", np.array([r for _, r, _ in cases], float)),
            "mu_ratio": ("case", np.array([m for m, _, _ in cases], float)),
            "phase": (("case", "interval"), ph),
        }
    )


PD = ["flat", "sinusoidal", "period doubling", "crease"]
SIN = ["flat", "sinusoidal", "crease"]
FLAT = ["flat", "crease"]


def _ev(mu, rg, levels, scene=3):
    """Level-check evidence at one point: ``levels = {level: (sinusoidal, doubling, after)}``."""
    by = {
        k: {"sinusoidal": s, "doubling": d, "after": a, "patterns": [], "structure": []}
        for k, (s, d, a) in levels.items()
    }
    return {"point": {"mu_ratio": mu, "growth_ratio": rg}, "level": scene, "by_level": by}


def _family(mu, rg, verdicts, converged=True):
    """A p family's evidence at one point (:func:`wrinkle.verify.path.convergence_evidence`):
    members p = 3, 4, 5 on level 3 with ``verdicts = [(sinusoidal, doubling, after)]`` (one
    for all, or one per member), their B1-B3 growths within 0.1 % (``converged``) or 5 %."""
    keys = [(3, 3), (4, 3), (5, 3)]
    verdicts = verdicts if len(verdicts) == 3 else verdicts * 3
    spread = 1e-3 if converged else 5e-2
    points = [
        {"name": f"B{k + 1}", "mode": [m] * 3, "g_f": [g * (1 + 2 * spread), g * (1 + spread), g]}
        for k, (m, g) in enumerate(
            (("sinusoidal", 0.12), ("period-doubling", 0.2), ("anti-symmetric", 0.25))
        )
    ]
    return {
        "point": {"mu_ratio": mu, "growth_ratio": rg},
        "width": 4.0,
        "members": {
            k: {"sinusoidal": bool(a), "doubling": bool(b), "after": bool(c)}
            for k, (a, b, c) in zip(keys, verdicts, strict=True)
        },
        "summary": {"points": points},
    }


def _families(cases, **kw):
    """A converged family at every case of ``cases`` that agrees with the scene's phases."""
    from wrinkle.verify.path import phase_verdict

    out = []
    for m, r, phases in cases:
        pv = [p.replace("-", " ") for p in phases]
        v = tuple(phase_verdict(pv, k) for k in ("sinusoidal", "period doubling", "after doubling"))
        out.append(_family(m, r, [v], **kw))
    return out


def _uniform(ds, ev=(), c1=None, kind="doubling"):
    from wrinkle.verify.phase import phase_uniform_rows

    return next(r for r in phase_uniform_rows(PV_PATH, ds, 3, ev, {}, c1) if r.id.endswith(kind))


def test_a_threshold_is_decided_at_every_computed_ratio():
    cases = [(2.0, 1.0, SIN), (3.0, 1.0, PD), (10.0, 1.0, PD)]
    ok = _phases([(m, p) for m, _, p in cases])
    # one discretisation per point: post-critical, nothing decided
    r = _uniform(ok)
    assert r.status == UNRESOLVED and "; unresolved at 2, 3, 10" in r.ours
    assert _uniform(ok, _families(cases)).status == REPRODUCED
    assert _uniform(ok, _families(cases, converged=False)).status == UNRESOLVED
    late_cases = [(2.0, 1.0, SIN), (2.75, 1.0, SIN), (3.5, 1.0, PD), (10.0, 1.0, PD)]
    late = _phases([(m, p) for m, _, p in late_cases])
    fams = _families(late_cases)
    r = _uniform(late, fams)
    assert r.status == DIFFERS and r.ours == "in (2.75, 3.5]"
    # the family's finest two disagree at 2.75: unresolved
    fams[1] = _family(2.75, 1.0, [(1, 0, 0), (1, 0, 0), (1, 1, 0)])
    assert _uniform(late, fams).status == UNRESOLVED
    # the 16-node levels 3 and 4 agreeing decide nothing
    assert _uniform(late, [_ev(2.75, 1.0, {3: (1, 0, 0), 4: (1, 0, 0)})]).status == UNRESOLVED
    # "stable above X" claims every larger ratio: a phase that comes and goes fails
    gone_cases = [(2.0, 1.0, SIN), (3.0, 1.0, PD), (10.0, 1.0, SIN), (14.0, 1.0, PD)]
    gone = _uniform(_phases([(m, p) for m, _, p in gone_cases]), _families(gone_cases))
    assert gone.status == DIFFERS and "not at every larger ratio" in gone.ours
    # no stable doubling anywhere: "never" where a converged family decides each ratio, "not
    # decided" on one discretisation (the scene's own verdicts are not a finding)
    none = [(2.0, 1.0, SIN), (3.0, 1.0, SIN)]
    flat = _phases([(m, p) for m, _, p in none])
    assert _uniform(flat).ours.startswith("not decided")
    assert _uniform(flat, _families(none)).ours.startswith("never")


def test_the_sinusoidal_onset_is_evidence_of_the_c1_sign_change():
    """The same threshold by two routes is one finding (row c1.sign_change_scene_nu): where
    the FE points agree with the sign change, the FE bracket goes into that row and the
    phase diagram adds no row; where they disagree, the phase row is unresolved."""
    from wrinkle.verify.phase import phase_uniform_rows

    ds = _phases([(1.5, FLAT), (1.75, FLAT), (1.8, SIN), (2.0, SIN)])

    def rows(d, c1):
        c1_row = Row("c1.sign_change_scene_nu", "c1 sign change", 1.753, c1[0], DIFFERS)
        out = phase_uniform_rows(PV_PATH, d, 3, (), {c1_row.id: c1_row}, c1)
        return {r.id: r for r in out}, c1_row

    got, c1_row = rows(ds, (1.7785, 1e-8, 0.02))
    assert "phase.uniform.sinusoidal" not in got
    assert "onset of the stable sinusoid in (1.75, 1.8]" in c1_row.note
    assert c1_row.status == DIFFERS  # the finding is the sign change's own
    # an FE point outside the resolution that contradicts c1: the routes disagree
    bad = _phases([(1.5, SIN), (1.75, FLAT), (1.8, SIN), (2.0, SIN)])
    got, _ = rows(bad, (1.7785, 1e-8, 0.02))
    assert got["phase.uniform.sinusoidal"].status == UNRESOLVED
    # without the c1 stage the FE points alone: 1.75 and 1.8 sit either side of 1.753
    assert _uniform(ds, kind="sinusoidal").status == REPRODUCED


PV_DIFF = {
    "phase_differential_growth": {
        "mu_10_biot_kink_growth_ratio": Printed(6.055, "6.055"),
        "mu_2p5_biot_kink_growth_ratio": Printed(2.065, "2.065"),
        "mu_10_stable_quadrupling_growth_ratio_range": [1.5, 2.625],
        "period_doubling_disappears_as_growth_ratio_to": 0,
    }
}
AFTER = ["flat", "sinusoidal", "period doubling", "anti-symmetric", "crease"]


def _diff(cases, kinks=(6.0591, 2.0632), ev=(), known=None):
    from wrinkle.verify.phase import phase_differential_rows

    ds = _phases(cases)
    ds["kink_mu_ratio"] = ("kink", [10.0, 2.5])
    ds["kink_growth_ratio"] = ("kink", list(kinks))
    return {r.id: r for r in phase_differential_rows(PV_DIFF, ds, 3, ev, known)}


def test_differential_rows():
    from wrinkle.verify.report import Row

    cases = [(10.0, 0.0, SIN), (10.0, 1.0, PD), (10.0, 1.5, AFTER), (10.0, 2.5, AFTER)]
    cases += [(2.5, 0.0, SIN), (2.5, 1.0, PD)]
    assert _diff(cases)["phase.differential.after.mu10"].status == UNRESOLVED  # no family
    rows = _diff(cases, ev=_families(cases))
    assert rows["phase.differential.after.mu10"].status == REPRODUCED
    assert rows["phase.differential.after.mu2.5"].status == REPRODUCED
    assert rows["phase.differential.no_doubling_rg0.mu10"].status == REPRODUCED
    # the kinks: without the critical-state row there is no error bar
    assert rows["phase.differential.kink.mu10"].status == NOT_REPRODUCED
    # the same threshold as the critical-state row: that row's finding, noted there
    biot = Row("critical.biot_threshold.mu10", "q", 6.055, 6.0591, DIFFERS, error_bar=1e-12)
    rows = _diff(cases, known={biot.id: biot})
    assert "phase.differential.kink.mu10" not in rows and "Biot kink" in biot.note
    # a kink that is not that threshold: its own row, which differs from the paper
    biot = Row("critical.biot_threshold.mu10", "q", 6.055, 6.0585, DIFFERS, error_bar=1e-12)
    assert _diff(cases, known={biot.id: biot})["phase.differential.kink.mu10"].status == DIFFERS
    # after doubling at r_g = 1 (paper: from 1.5), confirmed by the family
    more = cases[:1] + [(10.0, 1.0, AFTER)] + cases[2:]
    assert _diff(more, ev=_families(more))["phase.differential.after.mu10"].status == DIFFERS
    ev = [_ev(10.0, 1.0, {3: (1, 1, 1), 4: (1, 1, 1)})]  # the 16-node levels: not decided
    assert _diff(more, ev=ev)["phase.differential.after.mu10"].status == UNRESOLVED
    ev = _families(more)
    ev[1] = _family(10.0, 1.0, [(1, 1, 1), (1, 1, 1), (1, 1, 0)])
    assert _diff(more, ev=ev)["phase.differential.after.mu10"].status == UNRESOLVED
    # stable period doubling at r_g = 0
    pd0 = [(10.0, 0.0, PD)] + cases[1:]
    rows = _diff(pd0, ev=_families(pd0))
    assert rows["phase.differential.no_doubling_rg0.mu10"].status == DIFFERS
    more = cases + [(2.5, 2.0, AFTER)]
    assert _diff(more, ev=_families(more))["phase.differential.after.mu2.5"].status == DIFFERS


# --- Fig 9 -------------------------------------------------------------------------------


def _state(shape, pattern, neg, stable="", same_as="", g=(float("nan"), float("nan"))):
    return {
        "shape": shape,
        "negative": neg,
        "new": not same_as,
        "same_as": same_as,
        "pattern": pattern,
        "homotopy_fold_delta": None,
        "stable_pattern": stable,
        "g_f_from": g[0],
        "g_f_to": g[1],
    }


def _fig9_run(tmp_path, w, points, search=(), stable_off=(), nudging=()):
    d = {
        "g_star": 0.155,
        "runtime_s": 1.0,
        "bifurcation_points": points,
        "search": list(search),
        "observable_stable_patterns": [{"label": "B1", "pattern": "sinusoidal", "g_f_from": 0.12}],
        "stable_off_observable_path": list(stable_off),
        "nudging": list(nudging),
    }
    p = tmp_path / f"width~{w}.json"
    p.write_text(json.dumps(d))
    return str(p)


PV9 = {"multistability": {"L_5_Lcrw": "quintupling", "L_6_Lcrw": "tripling", "L_7_Lcrw": "sept"}}
PTS = [
    _point("B1", "sinusoidal", 7.0, True, 0.1217),
    _point("B2", "period-doubling", 3.5, True, 0.1541),
    _point("B3", "2-wave", 2.0, False, 0.1567),
]


def test_fig9_pattern_found_or_not_on_the_scene_level(tmp_path):
    from wrinkle.verify.multistability import multistability_rows

    s1 = _state("dents every 7 at 3.5", "period-septupling", 1)
    s2 = _state("dents every 3 at 1.5, 4.5", "blocks 9+5", 0, "blocks 9+5", g=(0.1547, 0.1828))
    off = [{**s2, "stable_at_g_star": True}]
    rows = {
        r.id: r
        for r in multistability_rows(PV9, [_fig9_run(tmp_path, 7, PTS, [s1, s2], off)], scene=4)
    }
    sept = rows["multistability.L7.period-septupling"]
    # the 16-node level alone decides nothing: a refinement family would
    assert sept.status == UNRESOLVED and sept.ours == "no (level 4 only)"
    assert "decided only by a converged refinement family" in sept.note
    assert "B3 0.1567 2-wave (2 waves, branch unstable)" in sept.note
    assert "dents every 7 at 3.5 (neg 1 at g*)" in sept.note
    assert "blocks 9+5 (homotopy, stable 0.1547-0.1828)" in rows["multistability.L7.search"].ours
    # a state found on one discretisation: the p family's states would decide
    assert rows["multistability.L7.search"].status == UNRESOLVED
    # the paper's "adjacent quadrupling + tripling blocks": one dent at 4 / 3 wavelengths
    s2.update(pattern="blocks 4+3", stable_pattern="blocks 4+3", shape="dents every 7 at 3.5")
    off = [{**s2, "stable_at_g_star": True}]
    rows = multistability_rows(PV9, [_fig9_run(tmp_path, 7, PTS, [s2], off)], scene=4)
    assert _status(rows, "multistability.L7.blocks_4+3") == UNRESOLVED
    # a state past the turn of a layout's stretch is a state of the search, aimed at nothing
    past = _state("past the turn at g_f = 0.154955 of dents every 7 at 3.5", "blocks 3+2", 0)
    past.update(stable_pattern="blocks 3+2", g_f_from=0.154955, g_f_to=0.1604)
    off = [{**past, "stable_at_g_star": False}]
    rows = {
        r.id: r
        for r in multistability_rows(PV9, [_fig9_run(tmp_path, 7, PTS, [s1, past], off)], scene=4)
    }
    assert "(1 dent patterns, 1 past a turn of their stretches)" in (
        rows["multistability.L7.search"].quantity
    )
    assert "blocks 3+2 (homotopy, stable 0.1550-0.1604)" in rows["multistability.L7.search"].ours


def test_fig9_a_search_repeated_on_another_level(tmp_path):
    from wrinkle.verify.multistability import multistability_rows

    shape = "dents every 3 at 1.5, 4.5"
    run = _fig9_run(tmp_path, 6, PTS[:1], [_state(shape, "period-tripling", 2)])

    def check(tag, level, st):
        d = tmp_path / tag / "width~6" / f"mesh~{level}"
        d.mkdir(parents=True)
        (d / "blocks~3.json").write_text(json.dumps({"runtime_s": 1.0, "search": [st]}))
        return str(d / "blocks~3.json")

    def tripling(checks, mesh=3):
        rows = multistability_rows(PV9, [run], scene=mesh, search_checks=checks)
        return next(r for r in rows if r.id == "multistability.L6.period-tripling")

    # the 16-node levels are not a refinement family: whatever they find is unresolved, and
    # the note says what each level found
    assert tripling([]).status == UNRESOLVED
    r = tripling([check("a", 4, _state(shape, "period-tripling", 1))])
    assert r.status == UNRESOLVED and "level 4 search: dents every 3 at 1.5, 4.5: neg 1" in r.note
    found = _state(shape, "period-tripling", 0, "period-tripling", g=(0.15, 0.16))
    r = tripling([check("b", 4, found)])
    assert r.status == UNRESOLVED and "level 4: found stable" in r.note
    assert "level 3: not found" in r.note
    # found on both levels 3 and 4: their agreement is still not a finding
    run = _fig9_run(tmp_path, 6, PTS[:1], [found], [{**found, "stable_at_g_star": True}])
    r = tripling([check("d", 3, found)], mesh=4)
    assert r.status == UNRESOLVED and r.ours == "yes (level 4 only)"


def test_fig9_loading_path_on_other_levels(tmp_path):
    from wrinkle.verify.multistability import multistability_rows

    run = _fig9_run(tmp_path, 5, PTS)

    def check(tag, level, b3_stable):
        d = tmp_path / tag / "width~5"
        d.mkdir(parents=True)
        pts = PTS[:2] + [_point("B3", "anti-symmetric", 4.5, b3_stable, 0.158)]
        (d / f"mesh~{level}.json").write_text(
            json.dumps({"runtime_s": 2.0, "bifurcation_points": pts})
        )
        return str(d / f"mesh~{level}.json")

    def rows(checks, mesh=4):
        return {r.id: r for r in multistability_rows(PV9, [run], checks, scene=mesh)}

    assert rows([check("a", 3, False)])["multistability.L5.loading_path.mesh3"].status == REPRODUCED
    r = rows([check("b", 3, True)])
    assert r["multistability.L5.loading_path.mesh3"].status == UNRESOLVED
    # level 3 has the one-hump quintupling (4.5 waves) stable on its loading path, 4 not
    assert r["multistability.L5.period-quintupling"].status == UNRESOLVED
    r = rows([check("c", 2, True), check("d", 5, False)], mesh=4)
    assert r["multistability.L5.loading_path.mesh2"].status == DIFFERS
    assert r["multistability.L5.loading_path.mesh5"].status == REPRODUCED


def test_fig9_nudging_can_fail(tmp_path):
    """Through multistability_rows: the p family at the width decides whether the target
    state is stable; then the tractions decide the row."""
    from wrinkle.verify.multistability import multistability_rows

    def nud(delta, lands):
        return {
            "shape": "dents every 5 at 2.5",
            "target": "period-quintupling",
            "delta": delta,
            "lands": lands,
            "corr_target": 0.9,
            "corr_natural": 0.1,
        }

    fam = _fig9_family(tmp_path, [True, True, True])

    def status(nudging, families=(fam,)):
        run = _fig9_run(tmp_path, 5, PTS, nudging=nudging)
        rows = multistability_rows(PV9, [run], scene=4, families=list(families))
        return next(r for r in rows if ".nudging." in r.id).status

    assert status([nud(0.002, False), nud(0.005, True)]) == REPRODUCED
    assert status([nud(0.002, False), nud(0.005, False)]) == NOT_REPRODUCED
    assert status([nud(0.002, False), nud(0.005, True)], families=()) == UNRESOLVED


def _fig9_family(tmp_path, stable, mode="period-quintupling"):
    """A p family (p = 3, 4, 5 on level 3) at L = 5 whose tie's other child meets ``mode``
    with the members' verdicts ``stable``."""
    members = [
        {"label": f"3p{p}", "degree": p, "mesh_level": 3, "runtime_s": 1.0} for p in (3, 4, 5)
    ]
    oc = {
        "origin": "B1",
        "mode": [mode] * 3,
        "mode_agrees": True,
        "g_f": [0.1553, 0.15492, 0.154917],
        "g_f_extrapolated": 0.154917,
        "error_bar": 1e-5,
        "contraction": 0.015,
        "observed_order": 1.0,
        "stable": list(stable),
        "verdict": "stable" if all(stable[-2:]) else UNRESOLVED,
        "ends": [],
    }
    fam = {"family": "p", "width_over_lcrw": 5.0, "members": members, "other_children": [oc]}
    f = tmp_path / f"family{len(list(tmp_path.glob('family*')))}.json"
    f.write_text(json.dumps(fam))
    return str(f)


def test_fig9_patterns_are_decided_by_the_p_family_only(tmp_path):
    """Item 1 of the converged-evidence rule on Fig 9: the scene's level alone is
    unresolved; the p family's two finest members decide, found (reproduced) or not found
    by either (not reproduced: a search cannot prove absence), split (unresolved)."""
    from wrinkle.verify.multistability import multistability_rows

    run = _fig9_run(tmp_path, 5, PTS)

    def quint(stable):
        fam = _fig9_family(tmp_path, stable)
        rows = multistability_rows(PV9, [run], scene=4, families=[fam])
        return next(r for r in rows if r.id == "multistability.L5.period-quintupling")

    alone = {r.id: r for r in multistability_rows(PV9, [run], scene=4)}
    assert alone["multistability.L5.period-quintupling"].status == UNRESOLVED
    r = quint([False, True, True])
    assert r.status == REPRODUCED and r.ours == "yes"
    r = quint([True, False, False])
    assert r.status == NOT_REPRODUCED and r.ours == "no"
    assert quint([True, True, False]).status == UNRESOLVED


def test_fig9_search_rows_reach_every_status(tmp_path):
    """The search row is computed, not a claim: found and confirmed by the p family's
    followed states (reproduced), found on one discretisation or not confirmed
    (unresolved), none found by both methods (not reproduced), by one (unresolved)."""
    from wrinkle.verify.multistability import search_status

    homotopy = _state("dents every 5 at 2.5", "period-quintupling", 0, "period-quintupling")
    deflated = {**homotopy, "shape": "deflation, ...", "method": "deflation"}
    d = {"search": [homotopy, deflated], "deflation_searches": 3}

    def st(verdict, shape="dents every 5 at 2.5", members=3):
        return {
            "family": "p" if members == 3 else "bar",
            "members": [{"label": "3p3"}] * members,
            "states": [{"shape": shape, "pattern": "period-quintupling", "verdict": verdict}],
        }

    assert search_status(d, [homotopy], [st("stable")], 4)[0] == REPRODUCED
    status, why = search_status(d, [homotopy], [st("stable", members=2)], 4)
    assert status == REPRODUCED and "the FE bar pair find a state of the search stable (rows" in why
    assert search_status(d, [homotopy], [], 4)[0] == UNRESOLVED
    assert search_status(d, [homotopy], [st(UNRESOLVED)], 4)[0] == UNRESOLVED
    # a followed state of another find does not confirm this one
    assert search_status(d, [homotopy], [st("stable", "other")], 4)[0] == UNRESOLVED
    status, why = search_status(d, [], [], 4)
    assert status == NOT_REPRODUCED and "none found by homotopy and deflation" in why
    status, why = search_status({"search": [homotopy]}, [], [], 4)
    assert status == UNRESOLVED and "only homotopy search ran" in why


def test_fig9_nudging_is_decided_per_traction():
    """Per traction: lands, does not land, undecided; the row decides only where a
    refinement family shows the target state stable, else unresolved."""
    from wrinkle.verify.multistability import nudging_row

    def nud(delta, lands, corr=0.9):
        return {
            "shape": "s",
            "target": "t",
            "delta": delta,
            "lands": lands,
            "corr_target": corr,
            "corr_natural": 0.1,
        }

    def row(*n, target=REPRODUCED):
        return nudging_row(5.0, "s", {"nudging": list(n), "runtime_s": 1.0}, 4, target)

    r = row(nud(0.002, False), nud(0.005, True))
    assert r.status == REPRODUCED and r.ours == "lands from traction 0.005 mu_s"
    assert "0.002 mu_s: does not land" in r.note and "0.005 mu_s: lands" in r.note
    assert row(nud(0.002, False), nud(0.005, False)).status == NOT_REPRODUCED
    # the imperfect loading at 0.005 did not reach the target's growth: undecided
    r = row(nud(0.002, False), nud(0.005, False, float("nan")))
    assert r.status == UNRESOLVED and "0.005 mu_s: undecided" in r.note
    # the target state on one discretisation only: landing on it decides nothing
    r = row(nud(0.002, True), target=None)
    assert r.status == UNRESOLVED and "not shown stable by a refinement family" in r.note
    assert row(nud(0.002, True), target=UNRESOLVED).status == UNRESOLVED


def test_fig9_search_states_on_the_family_and_a_stopped_stretch():
    """A search state is reproduced where the p family's two finest find it stable; a follow
    stopped by its budget is checked one-sided against where the search stopped, and can
    differ."""
    from wrinkle.verify.multistability import _past_the_stop, _state_status
    from wrinkle.verify.report import Row as R

    assert _state_status({"verdict": "stable"}) == REPRODUCED
    # a member that does not find it stable shows it neither absent nor unstable
    assert _state_status({"verdict": UNRESOLVED}) == UNRESOLVED

    def stop(end, ext, at):
        row = R("x", "q", "-", "-", UNRESOLVED, "mesh", tol=1e-2)
        q = {"g_f_extrapolated": ext, "error_bar": 1e-5}
        _past_the_stop(row, end, at, q, "its step budget")
        return row.status

    assert stop("to", 0.190, 0.189) == REPRODUCED  # the family's end beyond the stop
    assert stop("to", 0.170, 0.189) == DIFFERS  # it ends where the search saw it stable
    assert stop("to", 0.18713, 0.189) == UNRESOLVED  # on the tolerance's edge
    assert stop("from", 0.150, 0.155) == REPRODUCED
    assert stop("from", 0.170, 0.155) == DIFFERS


def test_fig9_helpers():
    from wrinkle.verify.multistability import aimed_at, off_path_only

    assert aimed_at("dents every 5 at 2.5", 5) == "period-quintupling"
    assert aimed_at("dents every 7 at 3.5", 7) == "period-septupling"
    assert aimed_at("dents every 3 at 1.5, 4.5", 7) == "blocks 5+3"
    obs = [0.1218, 0.156347, 0.157559]
    d = {
        "bifurcation_points": [{"g_f": g, "on_observable_path": True} for g in obs],
        "stable_off_observable_path": [
            {"shape": "a", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": False},
            {"shape": "b", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": True},
            {"shape": "c", "g_f_from": 0.14942, "g_f_to": 0.14975, "stable_at_g_star": False},
        ],
    }
    assert [s["shape"] for s in off_path_only(d)] == ["b", "c"]


# --- the report's inputs -----------------------------------------------------------------


def test_a_bad_report_input_names_the_file_and_its_rule(tmp_path):
    from wrinkle import verify

    pv = "reference/paper_values.yaml"
    with pytest.raises(ValueError, match="key=path"):
        verify.build(pv, ["nokey=a.nc"], {})
    bad = tmp_path / "t2.nc"
    bad.write_text("not netCDF")
    with pytest.raises(ValueError, match=r"table2=.*t2.nc.*rule table2"):
        verify.build(pv, [f"table2={bad}"], {})
    with pytest.raises(ValueError, match="not a readable run summary"):
        bad_json = tmp_path / "path/mu_ratio~10/growth_ratio~1/width~4.json"
        bad_json.parent.mkdir(parents=True)
        bad_json.write_text("{oops")
        verify.build(pv, [f"paths={bad_json}"], {})


def test_the_literature_sign_change_is_checked_by_two_methods():
    from wrinkle.verify.c1 import literature_sign_row

    # the measured case: C4 = +6.2e-5 (Koiter) and +6.4e-5 (finite amplitude) at 1.75300
    assert literature_sign_row(1.753, 0.49999, 6.22e-5, 6.45e-5, 1.75175).status == DIFFERS
    # the two methods disagree by more than C4 itself, or on its sign: unresolved
    assert literature_sign_row(1.753, 0.49999, 1e-6, 4e-6, 1.75175).status == UNRESOLVED
    assert literature_sign_row(1.753, 0.49999, 1e-5, -1e-5, 1.75175).status == UNRESOLVED


def test_fig9_rows_take_the_union_of_both_searches_with_each_states_method(tmp_path):
    """A state found by deflation (no dent layout) counts for the pattern rows like a
    homotopy find, says its method in the search row, and is not read as a dent layout."""
    from wrinkle.verify.multistability import multistability_rows

    s1 = _state("dents every 7 at 3.5", "period-septupling", 1)
    s2 = {
        **_state(
            "deflation, g_f = 0.15500, from the observable state + mode 2",
            "blocks 4+3",
            0,
            "blocks 4+3",
            g=(0.1540, 0.1700),
        ),
        "method": "deflation",
    }
    off = [{**s2, "stable_at_g_star": True}]
    rows = {
        r.id: r
        for r in multistability_rows(PV9, [_fig9_run(tmp_path, 7, PTS, [s1, s2], off)], scene=4)
    }
    assert rows["multistability.L7.blocks_4+3"].ours == "yes (level 4 only)"
    search = rows["multistability.L7.search"]
    assert "blocks 4+3 (deflation, stable 0.1540-0.1700)" in search.ours
    assert "1 dent patterns, 1 states found by deflation" in search.quantity


def test_fig9_search_row_names_both_methods_and_the_coarser_deflated_search(tmp_path):
    """A state both searches found says so; a deflation state is looked up in the deflated
    search repeated on level 3 (found there, or not), and the row carries both searches'
    costs."""
    from wrinkle.verify.multistability import multistability_rows

    both = {
        **_state("dents at 0, 4, 7", "blocks 4+3", 0, "blocks 4+3", g=(0.1540, 0.1700)),
        "method": "homotopy",
        "also_found_by": "deflation",
    }
    d14 = {
        **_state("deflation, g_f = 0.15447, ...", "period-14-tupling", 0, "period-14-tupling"),
        "g_f_from": 0.1537,
        "g_f_to": 0.1554,
        "method": "deflation",
    }
    d9 = {**d14, "stable_pattern": "blocks 9+5", "pattern": "blocks 9+5", "g_f_from": 0.1545}
    off = [{**s, "stable_at_g_star": True} for s in (both, d14, d9)]
    run = _fig9_run(tmp_path, 7, PTS, [both, d14, d9], off)
    d = json.loads(open(run).read())
    d.update(homotopy_runtime_s=1200.0, deflation_runtime_s=400.0, deflation_searches=33)
    d["deflation_factorisations"] = 1965
    open(run, "w").write(json.dumps(d))
    chk = tmp_path / "width~7" / "mesh~3"
    chk.mkdir(parents=True)
    (chk / "deflation.json").write_text(
        json.dumps({**d, "search": [d14], "stable_off_observable_path": [off[1]]})
    )
    rows = multistability_rows(PV9, [run], scene=4, search_checks=[str(chk / "deflation.json")])
    search = {r.id: r for r in rows}["multistability.L7.search"]
    assert "blocks 4+3 (homotopy + deflation, stable 0.1540-0.1700)" in search.ours
    assert "period-14-tupling (deflation, stable 0.1537-0.1554; level 3: also found)" in search.ours
    assert "blocks 9+5 (deflation, stable 0.1545-0.1554; level 3: not found)" in search.ours
    assert "homotopy 1200 s, deflation 400 s (33 deflated searches, 1965 factorisations)" in (
        search.note
    )


def test_a_family_converges_only_where_its_bars_resolve_the_order_of_the_points():
    """The bar excludes the other outcome: the two finest members within 1 % of each other
    at every point up to the verdict's, and the neighbouring points' bars smaller than the
    gap between them (the stretch between B2 and B3 that a doubling verdict is about)."""
    from wrinkle.verify.path import family_converged

    c = _family(10.0, 1.0, [(1, 1, 0)])
    assert family_converged(c, 2) and family_converged(c, 3)
    pts = c["summary"]["points"]
    # B3 0.2 % above B2, each with a 0.3 % bar: the order of B2 and B3 is not resolved
    pts[2]["g_f"] = [0.2004 * 1.006, 0.2004 * 1.003, 0.2004]
    assert family_converged(c, 1) and not family_converged(c, 2)
    # a larger gap resolves it
    pts[2]["g_f"] = [0.21 * 1.006, 0.21 * 1.003, 0.21]
    assert family_converged(c, 2)
    # the two finest find different modes, or 2 % apart: not converged
    pts[1]["mode"] = ["period-doubling"] * 2 + ["anti-symmetric"]
    assert not family_converged(c, 2)
    pts[1]["mode"] = ["period-doubling"] * 3
    pts[1]["g_f"] = [0.2, 0.204, 0.2]
    assert not family_converged(c, 2)
    # no member reaches a second point (no doubling in the span): B1 decides
    del pts[1:]
    assert family_converged(c, 2)
    # a point the finest member does not reach: not converged
    pts.append({"name": "B2", "mode": ["period-doubling"] * 3, "g_f": [0.2, 0.2, None]})
    assert not family_converged(c, 2)


def _path_accuracy_ds():
    """The path accuracy study at one point: levels 3 and 4 (the finest, ds factor 0.5)."""
    g_b2 = np.array([[0.1199, 0.23305], [0.1199, 0.23160]])
    return xr.Dataset(
        {
            "level": (("setting",), [3, 4]),
            "ds_factor": (("setting",), [1.0, 0.5]),
            "runtime": (("setting",), [6.4, 30.0]),
            "g_f": (("setting", "point"), g_b2),
            "rel_err": (("setting", "point"), g_b2 / g_b2[1] - 1.0),
            "rel_err_b1_exact": (("setting",), [2.4e-5, 1e-6]),
        },
        attrs={
            "mu_ratio": 10.0,
            "growth_ratio": 1.0,
            "width_over_lcrw": 2.0,
            "reference": "level 4, ds factor 0.5",
        },
    )


def _bloch_point(path):
    """A Bloch point's file with its period doubling 0.2288 +- 3e-5 relative (mu 10, r_g 1)."""
    info = {"mu_ratio": 10.0, "growth_ratio": 1.0, "period_doubling_g_f": 0.2288}
    xr.Dataset(attrs={"bloch": json.dumps({**info, "error_estimate": 3e-5})}).to_netcdf(path)


def test_the_path_accuracy_b2_row_is_against_the_converged_value_where_one_exists(tmp_path):
    """Against the ladder's finest member the level-3 B2 error is understated (0.63 %); the
    infinite bilayer's converged B2 shows the whole error (1.86 %, over the 1 % tolerance)."""
    from wrinkle.verify.bloch import converged_b2
    from wrinkle.verify.path import path_accuracy_rows

    ds, cfg = _path_accuracy_ds(), {"path": {"mesh": 3}}
    alone = next(r for r in path_accuracy_rows(ds, cfg) if r.id == "path.accuracy.b2")
    assert alone.status == REPRODUCED and "understates" in alone.note
    conv = (0.22880, 7e-6, "the infinite bilayer's B2 (Bloch)")
    r = next(r for r in path_accuracy_rows(ds, cfg, conv) if r.id == "path.accuracy.b2")
    assert r.status == DIFFERS and "relative error +1.86e-02" in r.note
    near = (0.2320, 7e-6, "x")
    assert next(r for r in path_accuracy_rows(ds, cfg, near) if r.id.endswith("b2")).status == (
        REPRODUCED
    )
    # the Bloch point's period doubling and bar, found by its point
    _bloch_point(tmp_path / "b.nc")
    g, bar, _ = converged_b2([str(tmp_path / "b.nc")], 10.0, 1.0)
    assert g == 0.2288 and bar == pytest.approx(3e-5 * 0.2288)
    assert converged_b2([str(tmp_path / "b.nc")], 2.5, 1.0) is None


def test_the_summary_gives_b2_against_the_converged_value_where_one_exists(tmp_path):
    from wrinkle.summary import stage_rows

    ds = _path_accuracy_ds()
    _bloch_point(tmp_path / "b.nc")
    (b2,) = [s for s in stage_rows(path=ds, mesh=3) if s[0].startswith("path: B2")]
    assert b2[3] == "vs the finest mesh" and b2[2] == pytest.approx(0.23305 / 0.2316 - 1)
    (b2,) = [
        s
        for s in stage_rows(path=ds, mesh=3, bloch=[str(tmp_path / "b.nc")])
        if s[0].startswith("path: B2")
    ]
    assert "converged" in b2[3] and b2[2] == pytest.approx(0.23305 / 0.2288 - 1)


def test_the_from_above_row_reads_the_accuracy_ladder():
    """FE buckling loads from above is checked on the 16-node accuracy ladder (errors far above
    the roots' resolution), not on Table 2's production values, which sit at it: a ladder
    point below the exact value fails the row."""
    import xarray as xr

    from wrinkle.verify.fe import from_above_row

    acc = xr.Dataset(
        {"rel_err": (("level", "point"), [[7e-3, 2e-3], [3e-6, 1e-6]])},
        coords={"level": [0, 3]},
    )
    row = from_above_row(acc)
    assert row.id == "fe.accuracy.from_above" and row.status == "reproduced"
    assert "levels 0, 3" in row.quantity and row.ours == "min 1.00e-06"
    acc["rel_err"][1, 1] = -1e-7
    assert from_above_row(acc).status == "not reproduced"
