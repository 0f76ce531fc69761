"""Verification rows of the Bloch reference (wrinkle.verify.bloch) on a coarse analysis: the
rows can fail (a coarse cell's B1 is outside its 1e-8 tolerance) and the FE comparison takes
the admitted Bloch numbers, the converged B2 at q = k/2 and the FE level ladder."""

from __future__ import annotations

import json

import pytest

from wrinkle.bilayer import Bilayer
from wrinkle.bloch.cell import Resolution
from wrinkle.bloch.convergence import analyse
from wrinkle.bloch.dataset import to_dataset
from wrinkle.io import write_dataset
from wrinkle.verify import bloch as vb
from wrinkle.verify.report import DIFFERS, REPRODUCED, UNRESOLVED, by_agreement, by_value

REF = Resolution(harmonics=4, degree=4, film_elements=2, substrate_elements=6, depth=16.0)
FAMILIES = {"harmonics": (2, 3, 4), "degree": (2, 3, 4), "depth": (10.0, 13.0, 16.0)}


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    a = analyse(
        Bilayer(10.0, 1.0, 0.49),
        q_points=2,
        reference=REF,
        families=FAMILIES,
        map_reference=REF,
        g_end_factor=1.8,
    )
    path = tmp_path_factory.mktemp("bloch") / "mu_ratio~10" / "growth_ratio~1.nc"
    path.parent.mkdir(parents=True)
    write_dataset(to_dataset(a), path, config={}, runtime_s=a.runtime_s)
    return a, path


def test_point_rows_decide_by_their_tolerances(coarse):
    a, path = coarse
    rows = {r.id: r for r in vb.point_rows(path, 0.49)}
    b1 = rows["bloch.mu10.rg1.b1"]
    assert b1.against == "reference"
    assert b1.error == pytest.approx(a.g_f_cr / a.g_f_cr_exact - 1, rel=1e-12)
    # this coarse cell's B1 is ~1e-5 off the exact value: the row must say so
    assert abs(b1.error) > vb.B1_TOL and b1.status == DIFFERS
    c1 = rows["bloch.mu10.rg1.c1"]
    assert c1.status == by_value(c1.reference, c1.ours, c1.tol, c1.error_bar)
    ref = rows["bloch.mu10.rg1.b2_refinement"]
    assert ref.error == pytest.approx(a.error_estimate)
    assert (ref.status == REPRODUCED) == (a.error_estimate <= vb.B2_TOL)
    half, quarter = rows["bloch.mu10.rg1.map"], rows["bloch.mu10.rg1.map.q0.25"]
    assert half.error == pytest.approx(a.map_error_at_half)
    assert quarter.error == pytest.approx(a.map_error_refined[0.25])
    assert quarter.reference == pytest.approx(a.refined_boundary[0.25])
    # away from q = k/2 the pinpointed crossing has no bar of its own: a map beyond its
    # tolerance is unresolved, never a finding against the reference
    tol_ok = abs(quarter.error) <= vb.MAP_TOL
    assert quarter.status == (REPRODUCED if tol_ok else UNRESOLVED)
    assert half.status in (REPRODUCED, DIFFERS)


def _fe(tmp_path, width, ladder):
    """FE summaries of ``(mesh, g_f)``: mesh ``L`` (16-node) or ``(L, p)``."""
    out = []
    for entry in ladder:
        mesh, g = entry[:2]
        mode = entry[2] if len(entry) > 2 else "period-doubling"
        level, degree = mesh if isinstance(mesh, tuple) else (mesh, 3)
        name = f"{level}p{degree}" if degree != 3 else f"{level}"
        p = tmp_path / "mu_ratio~10" / "growth_ratio~1" / f"width~{width}" / f"mesh~{name}.json"
        p.parent.mkdir(parents=True, exist_ok=True)
        pts = [
            {
                "label": "B1",
                "g_f": 0.119,
                "mode": "sinusoidal",
                "waves": 1.0,
                "on_observable_path": True,
            },
            {
                "label": "B2",
                "g_f": g,
                "mode": mode,
                "waves": 0.5,
                "on_observable_path": True,
            },
        ]
        doc = {"bifurcation_points": pts, "mesh_level": level, "element_degree": degree}
        p.write_text(json.dumps(doc))
        out.append(str(p))
    return out


def test_fe_rows_compare_the_finest_level_with_the_admitted_minimum(coarse, tmp_path):
    a, path = coarse
    b2 = a.period_doubling_g_f
    close = _fe(tmp_path / "a", 1, [(3, b2 * (1 + 2e-7)), (4, b2 * (1 + 1e-7))])
    (row,) = vb.fe_rows([path], close)
    assert row.reference == pytest.approx(b2) and row.ours == pytest.approx(b2 * (1 + 1e-7))
    ref_bar = a.error_estimate * b2  # the converged B2's own bar
    assert row.error_bar == pytest.approx(ref_bar + 1e-7 * b2)
    assert row.status == by_agreement(b2, row.ours, ref_bar, 1e-7 * b2, vb.FE_TOL * b2)
    far = _fe(tmp_path / "b", 1, [(3, b2 * 1.31), (4, b2 * 1.3)])
    (row,) = vb.fe_rows([path], far)
    assert row.status == DIFFERS and row.defect  # a finding the report must show


def test_fe_rows_take_the_p_family_extrapolation_where_it_exists(coarse, tmp_path):
    """Level 3 with p = 3, 4, 5 (geometric differences 8e-3, 8e-4): the row's value is the
    Aitken limit b2 (1 + 1e-3 ... ), its bar 3x the correction; the level-4 16-node member is
    evidence, not the value."""
    a, path = coarse
    b2 = a.period_doubling_g_f
    g = [b2 * (1 + 1e-3 + 8e-3 / 0.9), b2 * (1 + 1e-3 + 8e-4 / 0.9), b2 * (1 + 1e-3 + 8e-5 / 0.9)]
    files = _fe(tmp_path, 1, [(3, g[0]), ((3, 4), g[1]), ((3, 5), g[2]), (4, b2 * 1.004)])
    (row,) = vb.fe_rows([path], files)
    assert row.ours == pytest.approx(b2 * (1 + 1e-3), rel=1e-12)
    fe_bar = 3 * (g[2] - b2 * (1 + 1e-3))
    assert row.error_bar == pytest.approx(a.error_estimate * b2 + fe_bar, rel=1e-9)
    ref_bar = a.error_estimate * b2
    assert row.status == by_agreement(b2, row.ours, ref_bar, fe_bar, vb.FE_TOL * b2)
    assert "p-family on level 3" in row.evidence[0]
    assert not any("alone" in e for e in row.evidence)  # no fourth degree


def test_fe_rows_take_the_three_highest_degrees_and_check_the_lower_triple(coarse, tmp_path):
    """p = 3..6 on level 3: the value comes from (4, 5, 6); the (3, 4, 5) extrapolation, here
    off by 1e-3 b2 (its differences contract differently), is reported as evidence."""
    a, path = coarse
    b2 = a.period_doubling_g_f
    g6 = [b2 * (1 + 8e-3 / 0.9 * 0.1**i) for i in range(3)]  # p = 4, 5, 6: Aitken limit b2
    g3 = b2 * (1 + 8e-2)
    files = _fe(tmp_path, 1, [(3, g3), ((3, 4), g6[0]), ((3, 5), g6[1]), ((3, 6), g6[2])])
    check, row = vb.fe_rows([path], files)
    assert check.id.endswith(".fe.w1.p_bar") and row.id.endswith(".fe.w1")
    assert row.ours == pytest.approx(b2, rel=1e-12)
    assert "p = 4: " in row.evidence[0] and "p = 3: " not in row.evidence[0]
    (lower,) = [e for e in row.evidence if "p = 3-5 alone" in e]
    q = vb._p_family([(g3, 0, 0, 3, 3), (g6[0], 0, 0, 3, 4), (g6[1], 0, 0, 3, 5)])
    assert f"{abs(q.extrapolated - b2):.2g} from" in lower


def test_fe_rows_refuse_a_p_family_whose_members_found_different_instabilities(coarse, tmp_path):
    a, path = coarse
    b2 = a.period_doubling_g_f
    files = _fe(
        tmp_path,
        1,
        [(3, b2 * 1.01), ((3, 4), b2 * 1.001, "period-quadrupling"), ((3, 5), b2), (4, b2 * 1.004)],
    )
    (row,) = vb.fe_rows([path], files)
    assert row.ours == pytest.approx(b2 * 1.004)  # the 16-node ladder's finest level
    assert any("different instabilities" in e for e in row.evidence)


def test_the_p_bar_row_checks_a_p_familys_bar_against_one_degree_more(coarse, tmp_path):
    """The FE first loss at mu_f/mu_s = 50, r_g = 1, L = 2 L_crw of the paper scene (p = 3..6
    on level 3; contractions 0.018 for p = 3-5, 0.15 for p = 4-6): with the Aitken bar alone
    (3x the correction, 9.3e-7) the p = 3-5 interval misses the p = 4-6 value (2.8e-6 away);
    with a p family's floor |d2| / 3 (wrinkle.refinement) it holds it, and the row says
    reproduced. A p = 6 member whose contraction exceeds 1/4 makes it differ."""
    from wrinkle.refinement import study_family

    _, path = coarse
    g = [0.2258140721977039, 0.22482648902722005, 0.22480912178582968, 0.2248064871258598]

    def aitken(xs, floor):
        f = study_family("degree", [0, 1, 2], xs, [0] * 3, [0] * 3, last_change_floor=floor)
        return f.extrapolated, f.error_bar

    (lo, lo_bar), (hi, _) = aitken(g[:3], False), aitken(g[1:], False)
    assert abs(lo - hi) > lo_bar  # the Aitken bar alone is too small here
    (lo, lo_bar), (hi, _) = aitken(g[:3], True), aitken(g[1:], True)
    assert abs(lo - hi) <= lo_bar
    assert lo_bar == pytest.approx(abs(g[2] - g[1]) / 3)  # the floor decides at p = 3-5

    files = _fe(tmp_path / "a", 1, [(3, g[0]), ((3, 4), g[1]), ((3, 5), g[2]), ((3, 6), g[3])])
    check, _ = vb.fe_rows([path], files)
    assert check.status == REPRODUCED and check.against == "mesh"
    assert check.ours == pytest.approx(lo) and check.reference == pytest.approx(hi)
    assert check.error_bar == pytest.approx(lo_bar)
    slow = g[:3] + [g[2] + 0.4 * (g[2] - g[1])]  # p = 4-6 contract by 0.4 > 1/4
    files = _fe(
        tmp_path / "b", 1, [(3, slow[0]), ((3, 4), slow[1]), ((3, 5), slow[2]), ((3, 6), slow[3])]
    )
    check, _ = vb.fe_rows([path], files)
    assert check.status == DIFFERS and not check.defect


def test_a_failed_bar_check_leaves_the_fe_row_unresolved(coarse, tmp_path, monkeypatch):
    """p = 3-5 contract by 0.02, p = 4-6 by 0.4: the lower triple's bar misses the upper's
    value (p_bar differs), so the FE row, within its bars of the Bloch value (the coarse
    reference's wide bar admitted by a wide tolerance), is unresolved instead of reproduced:
    its bar rests on the rule that just failed."""
    a, path = coarse
    b2 = a.period_doubling_g_f
    monkeypatch.setattr(vb, "FE_TOL", 1.0)
    g = [b2 * (1 + x) for x in (1e-5 + 6e-6 / 0.02, 1e-5, 4e-6, 1.6e-6)]  # p = 3, 4, 5, 6
    files = _fe(tmp_path, 1, [(3, g[0]), ((3, 4), g[1]), ((3, 5), g[2]), ((3, 6), g[3])])
    check, row = vb.fe_rows([path], files)
    assert check.status == DIFFERS
    assert row.ours == pytest.approx(b2, rel=1e-9)
    assert by_agreement(b2, row.ours, a.error_estimate * b2, 4.8e-6 * b2, b2) == REPRODUCED
    assert row.status == "unresolved" and "p_bar" in row.evidence[-1]
    g[0] = b2 * (1 + 1e-5 + 6e-6 / 0.4)  # the lower triple contracting like the upper: holds
    files = _fe(tmp_path / "b", 1, [(3, g[0]), ((3, 4), g[1]), ((3, 5), g[2]), ((3, 6), g[3])])
    check, row = vb.fe_rows([path], files)
    assert check.status == REPRODUCED and row.status == REPRODUCED
