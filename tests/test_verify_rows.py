"""Verification rows built from exploration summaries (no FE)."""

import json

from wrinkle.verify import level_check_rows

CFG = {
    "path": {"mesh": 3},
    "accuracy_path": {
        "level_check": {
            "width_over_lcrw": 4,
            "max_depth": 4,
            "points": [
                {"mu_ratio": 10.0, "growth_ratio": 1.0, "meshes": [2, 4]},
                {"mu_ratio": 10.0, "growth_ratio": 0.5, "meshes": [4]},
            ],
        }
    },
}


def _summary(path, patterns, gs, fold=None):
    """An exploration summary: observable intervals ``patterns`` bounded by the points ``gs``
    (the first from g = 0.1); ``fold`` = (g_fold, g_stable) of the last point's child."""
    pts = [{"label": f"B{i + 1}", "g_f": g, "on_observable_path": True} for i, g in enumerate(gs)]
    if fold:
        pts[-1]["fold_g_f"], pts[-1]["restabilises_g_f"] = fold
    bounds = [0.1, *gs, 0.45]
    obs = [
        {"g_f_from": a, "g_f_to": b, "pattern": p}
        for a, b, p in zip(bounds[:-1], bounds[1:], patterns, strict=False)
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    # BLAS may print to stdout before the JSON: the reader skips to the first brace
    path.write_text(
        "warning\n"
        + json.dumps({"runtime_s": 1.0, "bifurcation_points": pts, "observable_path": obs})
    )
    return str(path)


CHK = "accuracy/level_check/mu_ratio~10/growth_ratio~1/width~4"
SEQ = ["flat", "sinusoidal", "period-doubling", "anti-symmetric"]


def test_level_check_rows_compare_the_observable_phase_sequences(tmp_path):
    base = tmp_path / "path/mu_ratio~10/growth_ratio~1/width~4.json"
    other = _summary(tmp_path / "path/mu_ratio~2/growth_ratio~1/width~4.json", ["flat"], [0.4])
    _summary(base, SEQ, [0.119, 0.233, 0.2416])
    fine = _summary(tmp_path / CHK / "mesh~4.json", SEQ, [0.119, 0.2316, 0.2571])
    # one film element: the child of B3 is subcritical, the observable path jumps to a crease
    crease = [*SEQ[:3], "crease"]
    coarse = _summary(
        tmp_path / CHK / "mesh~2.json", crease, [0.119, 0.247, 0.249], (0.2492, 0.2493)
    )
    rows = level_check_rows([coarse, fine], [other, str(base)], CFG)
    assert [r["status"] for r in rows] == ["info", "pass"]
    assert "fold at 0.249200" in rows[0]["note"] and "0.2571" in rows[1]["note"]
    # the finer level disagreeing is a failure
    _summary(tmp_path / CHK / "mesh~4.json", crease, [0.119, 0.2316, 0.2571])
    assert level_check_rows([fine], [str(base)], CFG)[0]["status"] == "fail"
    assert level_check_rows([fine], [other], CFG) == []  # the point was not explored


def test_the_mesh_evidence_explains_a_threshold_only_when_finer_levels_agree(tmp_path):
    from wrinkle.verify import _mesh_confirms, level_evidence

    base = tmp_path / "path/mu_ratio~10/growth_ratio~1/width~4.json"
    _summary(base, SEQ, [0.119, 0.233, 0.2416])
    fine = _summary(tmp_path / CHK / "mesh~4.json", SEQ, [0.119, 0.2316, 0.2571])
    coarse = _summary(tmp_path / CHK / "mesh~2.json", [*SEQ[:3], "crease"], [0.119, 0.247, 0.249])
    (ev,) = level_evidence([coarse, fine], [str(base)], CFG)  # r_g = 0.5 not explored
    # the paper: no stable pattern after doubling at mu = 10 (only above 16)
    ok, note = _mesh_confirms(ev, paper_after=False)
    assert ok and "level 2: none (jump)" in note and "level 4: stable branch" in note
    assert not _mesh_confirms(ev, paper_after=True)[0]  # we agree with the paper there
    # without a finer level nothing is confirmed
    (ev,) = level_evidence([coarse], [str(base)], CFG)
    assert not _mesh_confirms(ev, False)[0]


def test_per_ratio_rows_follow_an_explained_threshold():
    from wrinkle.verify import _follow_threshold

    def row(q, paper, ours, status):
        return {"quantity": q, "paper": paper, "ours": ours, "status": status, "note": ""}

    q = "observable path, mu_f/mu_s = {}, L = 4 L_crw: {}"
    after = "stable pattern after period doubling (paper: period quadrupling)"
    thr = row(
        "phase diagram (uniform): a stable pattern after period doubling (paper: period "
        "quadrupling) appears above mu_f/mu_s",
        16,
        "in (3.5, 5]",
        "explained",
    )
    dbl = row("phase diagram (uniform): stable period doubling appears above", 2.5, "x", "fail")
    rows = [
        thr,
        dbl,
        row(q.format(10, after), "no", "yes", "fail"),
        row(q.format(50, after), "yes", "no", "fail"),
        row(q.format(2.75, "stable period-doubling"), "yes", "no", "fail"),
    ]
    _follow_threshold(rows)
    # ours yes below the paper's threshold: the threshold's difference; the others are not
    # (the other direction; a threshold row that is not explained)
    assert [r["status"] for r in rows[2:]] == ["explained", "fail", "fail"]
    dbl["status"] = "explained"
    _follow_threshold(rows)
    assert rows[4]["status"] == "explained"
    thr["status"], rows[2]["status"] = "fail", "fail"
    _follow_threshold(rows)
    assert rows[2]["status"] == "fail"


def test_a_restabilised_stretch_on_the_observable_path_is_not_off_it():
    from wrinkle.verify import _off_path_only

    obs = [0.1218, 0.156347, 0.157559]
    d = {
        "bifurcation_points": [{"g_f": g, "on_observable_path": True} for g in obs],
        "stable_off_observable_path": [
            # unstable at g*, stable exactly between B2 and B3: the observable doubling branch
            {"shape": "a", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": False},
            # stable at g*: off the path whatever its range
            {"shape": "b", "g_f_from": 0.15636, "g_f_to": 0.15752, "stable_at_g_star": True},
            {"shape": "c", "g_f_from": 0.14942, "g_f_to": 0.14975, "stable_at_g_star": False},
        ],
    }
    assert [s["shape"] for s in _off_path_only(d)] == ["b", "c"]


def test_a_jump_the_scene_followed_to_a_crease_matches_a_check_that_stops_there(tmp_path):
    base = tmp_path / "path/mu_ratio~10/growth_ratio~1/width~4.json"
    _summary(base, ["flat", "sinusoidal", "crease"], [0.3258, 0.3417])
    fine = _summary(
        tmp_path / CHK / "mesh~4.json", ["flat", "sinusoidal", "unstable: jump"], [0.3258, 0.3412]
    )
    (row,) = level_check_rows([fine], [str(base)], CFG)
    assert row["status"] == "pass"
    _summary(
        tmp_path / CHK / "mesh~4.json", ["flat", "sinusoidal", "period-doubling"], [0.3258, 0.35]
    )
    assert level_check_rows([fine], [str(base)], CFG)[0]["status"] == "fail"


def test_the_side_band_after_doubling_takes_the_papers_name():
    from wrinkle.verify import _by_structure

    def p(mode, waves, stable):
        return {"mode": mode, "waves": waves, "stable_branch": stable}

    pts = [
        p("sinusoidal", 4, True),
        p("period-doubling", 2, True),
        p("anti-symmetric", 3.5, True),
        p("anti-symmetric", 1.5, False),
    ]
    assert [m for m, _ in _by_structure(pts)] == [
        "sinusoidal",
        "period-doubling",
        "period-quadrupling",
        "anti-symmetric",
    ]
    # not after doubling (mu = 2: the sinusoid's own side band keeps its name)
    assert _by_structure([pts[0], pts[2]])[1][0] == "anti-symmetric"


def test_multistability_row_says_why_a_pattern_is_not_stable(tmp_path):
    from wrinkle.verify import multistability_rows

    pts = [
        {
            "label": "B1",
            "g_f": 0.1217,
            "mode": "sinusoidal",
            "waves": 7.0,
            "kind": "bifurcation",
            "stable_branch": True,
            "on_observable_path": True,
        },
        {
            "label": "B2",
            "g_f": 0.1541,
            "mode": "period-doubling",
            "waves": 3.5,
            "kind": "bifurcation",
            "stable_branch": True,
            "on_observable_path": True,
        },
        {
            "label": "B3",
            "g_f": 0.1567,
            "mode": "2-wave",
            "waves": 2.0,
            "kind": "bifurcation",
            "stable_branch": False,
            "on_observable_path": True,
        },
    ]
    search = [
        {
            "shape": "dents every 7 at 3.5",
            "negative": 1,
            "new": True,
            "same_as": "",
            "pattern": "period-septupling",
            "homotopy_fold_delta": None,
            "stable_pattern": "",
            "g_f_from": float("nan"),
            "g_f_to": float("nan"),
        },
        {
            "shape": "dents every 3 at 1.5, 4.5",
            "negative": 0,
            "new": True,
            "same_as": "",
            "pattern": "blocks 9+5",
            "homotopy_fold_delta": None,
            "stable_pattern": "blocks 9+5",
            "g_f_from": 0.1547,
            "g_f_to": 0.1828,
        },
    ]
    d = {
        "g_star": 0.155,
        "runtime_s": 1.0,
        "bifurcation_points": pts,
        "search": search,
        "observable_stable_patterns": [{"label": "B1", "pattern": "sinusoidal", "g_f_from": 0.12}],
        "stable_off_observable_path": [
            {
                "shape": "dents every 3 at 1.5, 4.5",
                "g_f_from": 0.1547,
                "g_f_to": 0.1828,
                "pattern": "blocks 9+5",
                "stable_at_g_star": True,
            }
        ],
        "nudging": [],
    }
    path = tmp_path / "width~7.json"
    path.write_text(json.dumps(d))
    pv = {"multistability": {"L_5_Lcrw": "", "L_6_Lcrw": "", "L_7_Lcrw": "stable septupling"}}
    rows = multistability_rows(pv, [str(path)])
    sept = next(r for r in rows if "stable period-septupling" in r["quantity"])
    assert sept["status"] == "info" and sept["ours"] == "no"
    assert "B3 0.1567 2-wave (2 waves, branch unstable)" in sept["note"]
    assert "dents every 7 at 3.5 (neg 1 at g*)" in sept["note"]
    search_row = next(r for r in rows if r["quantity"].startswith("multistability search"))
    assert "blocks 9+5 (stable 0.1547-0.1828)" in search_row["ours"]
    # the paper's "adjacent quadrupling + tripling blocks" is one dent at 4 / 3 wavelengths
    blocks = next(r for r in rows if "stable blocks 4+3 (adjacent" in r["quantity"])
    assert blocks["status"] == "info" and blocks["ours"] == "no"
    for f in (d["search"][1], d["stable_off_observable_path"][0]):
        f.update(pattern="blocks 4+3", shape="dents every 7 at 3.5")
    d["search"][1]["stable_pattern"] = "blocks 4+3"
    path.write_text(json.dumps(d))
    rows = multistability_rows(pv, [str(path)])
    blocks = next(r for r in rows if "stable blocks 4+3 (adjacent" in r["quantity"])
    assert blocks["status"] == "pass" and blocks["ours"] == "yes"


def _observable_point(label, g, mode, stable, waves):
    """A bifurcation point on the observable path, as in a multistability run's summary."""
    return {
        "label": label,
        "g_f": g,
        "mode": mode,
        "waves": waves,
        "kind": "bifurcation",
        "stable_branch": stable,
        "on_observable_path": True,
    }


def test_multistability_loading_path_checked_on_a_finer_mesh(tmp_path):
    from wrinkle.verify import multistability_rows

    def point(label, g, mode, stable):
        return _observable_point(label, g, mode, stable, waves=1.0)

    run = {
        "g_star": 0.155,
        "runtime_s": 1.0,
        "search": [],
        "nudging": [],
        "bifurcation_points": [
            point("B1", 0.12, "sinusoidal", True),
            point("B2", 0.154, "period-doubling", True),
            point("B3", 0.157, "anti-symmetric", False),
        ],
        "observable_stable_patterns": [],
        "stable_off_observable_path": [],
    }
    (tmp_path / "width~5.json").write_text(json.dumps(run))
    pv = {"multistability": {"L_5_Lcrw": "stable quintupling", "L_6_Lcrw": "", "L_7_Lcrw": ""}}

    def check(level, after_stable):
        d = tmp_path / f"c{level}{after_stable}" / "width~5"
        d.mkdir(parents=True)
        pts = run["bifurcation_points"][:2] + [point("B3", 0.158, "anti-symmetric", after_stable)]
        (d / f"mesh~{level}.json").write_text(
            json.dumps({"runtime_s": 2.0, "bifurcation_points": pts})
        )
        return str(d / f"mesh~{level}.json")

    ms = [str(tmp_path / "width~5.json")]
    # level 4 confirms level 3 (no stable pattern after doubling): noted on the quintupling row
    rows = multistability_rows(pv, ms, [check(4, False)], mesh=3)
    chk = next(r for r in rows if "mesh level 4 vs the scene's 3" in r["quantity"])
    assert chk["status"] == "pass" and chk["ours"] == "no"
    quint = next(r for r in rows if "stable period-quintupling" in r["quantity"])
    assert quint["status"] == "info" and "mesh level 4 confirms" in quint["note"]
    # level 4 disagrees: the check fails and the row stays info
    rows = multistability_rows(pv, ms, [check(4, True)], mesh=3)
    assert next(r for r in rows if "mesh level 4" in r["quantity"])["status"] == "fail"
    assert next(r for r in rows if "quintupling" in r["quantity"])["status"] == "info"
    # a coarser level is shown only
    rows = multistability_rows(pv, ms, [check(2, True)], mesh=3)
    assert next(r for r in rows if "mesh level 2" in r["quantity"])["status"] == "info"


def test_multistability_search_repeated_on_a_finer_mesh(tmp_path):
    from wrinkle.verify import multistability_rows

    def state(neg, stable=""):
        return {
            "shape": "dents every 3 at 1.5, 4.5",
            "negative": neg,
            "new": True,
            "same_as": "",
            "pattern": "period-tripling",
            "homotopy_fold_delta": None,
            "stable_pattern": stable,
            "g_f_from": 0.15,
            "g_f_to": 0.16,
        }

    pts = [
        {
            "label": "B1",
            "g_f": 0.12,
            "mode": "sinusoidal",
            "waves": 6.0,
            "kind": "bifurcation",
            "stable_branch": True,
            "on_observable_path": True,
        }
    ]
    run = {
        "g_star": 0.159,
        "runtime_s": 1.0,
        "bifurcation_points": pts,
        "nudging": [],
        "search": [state(2)],
        "observable_stable_patterns": [],
        "stable_off_observable_path": [],
    }
    (tmp_path / "width~6.json").write_text(json.dumps(run))
    pv = {"multistability": {"L_5_Lcrw": "", "L_6_Lcrw": "tripling", "L_7_Lcrw": ""}}

    def check(tag, mesh, st):
        d = tmp_path / tag / "width~6" / f"mesh~{mesh}"
        d.mkdir(parents=True)
        (d / "blocks~3.json").write_text(json.dumps({"runtime_s": 1.0, "search": [st]}))
        return str(d / "blocks~3.json")

    ms = [str(tmp_path / "width~6.json")]

    def tripling(checks):
        rows = multistability_rows(pv, ms, mesh=3, search_checks=checks)
        return next(r for r in rows if "stable period-tripling" in r["quantity"])

    assert tripling([])["status"] == "info"
    r = tripling([check("a", 4, state(1))])
    assert r["status"] == "explained"
    assert "dents every 3 at 1.5, 4.5 neg 1 at g* on level 4" in r["note"]
    r = tripling([check("b", 4, state(0, "period-tripling"))])  # the finer mesh finds it
    assert r["status"] == "pass" and r["ours"] == "yes (finer mesh)"
    assert "not at mesh level 3, so mesh-dependent" in r["note"]
    assert tripling([check("c", 2, state(1))])["status"] == "info"  # coarser: no evidence


def test_dent_layout_aims_at_the_pattern_of_its_blocks():
    from wrinkle.verify import _aimed_at

    assert _aimed_at("dents every 5 at 2.5", 5) == "period-quintupling"
    assert _aimed_at("dents every 7 at 3.5", 7) == "period-septupling"
    # a dent's distance to a sliding end counts twice: blocks 3, 3, 5
    assert _aimed_at("dents every 3 at 1.5, 4.5", 7) == "blocks 5+3"


def test_multistability_row_explained_when_a_coarser_mesh_agrees(tmp_path):
    """Fig 9 on the finest level: a paper n-tupling not found stable is explained when the
    next coarser level repeats the dent layout aimed at it, does not find it stable either and
    has the same loading path; a coarser level finding it stable leaves it "info"."""
    from wrinkle.verify import multistability_rows

    def point(label, g, mode, stable):
        return _observable_point(label, g, mode, stable, waves=1.5)

    def rec(pattern, negative, same_as="", stable=""):
        return {
            "shape": "dents every 5 at 2.5",
            "negative": negative,
            "new": not same_as,
            "same_as": same_as,
            "pattern": pattern,
            "homotopy_fold_delta": None,
            "stable_pattern": stable,
            "g_f_from": 0.155 if stable else float("nan"),
            "g_f_to": 0.16 if stable else float("nan"),
        }

    pts = [
        point("B1", 0.1217, "sinusoidal", True),
        point("B2", 0.1539, "period-doubling", True),
        point("B3", 0.1565, "anti-symmetric", False),
    ]
    run = {
        "g_star": 0.1548,
        "runtime_s": 1.0,
        "nudging": [],
        "bifurcation_points": pts,
        "search": [rec("sinusoidal", 0, "shifted sinusoid")],
        "observable_stable_patterns": [],
        "stable_off_observable_path": [],
    }
    (tmp_path / "width~5.json").write_text(json.dumps(run))
    ms = [str(tmp_path / "width~5.json")]
    pv = {"multistability": {"L_5_Lcrw": "stable quintupling", "L_6_Lcrw": "", "L_7_Lcrw": ""}}

    def files(tag, b3_stable, search):
        d = tmp_path / tag / "width~5"
        (d / "mesh~3").mkdir(parents=True)
        p3 = pts[:2] + [point("B3", 0.1569, "anti-symmetric", b3_stable)]
        (d / "mesh~3.json").write_text(json.dumps({"runtime_s": 2.0, "bifurcation_points": p3}))
        (d / "mesh~3" / "blocks~5.json").write_text(json.dumps({"search": search}))
        return [str(d / "mesh~3.json")], [str(d / "mesh~3" / "blocks~5.json")]

    def quint(tag, b3_stable, search):
        path, srch = files(tag, b3_stable, search)
        rows = multistability_rows(pv, ms, path, mesh=4, search_checks=srch)
        chk = next(r for r in rows if "mesh level 3 vs the scene's 4" in r["quantity"])
        assert chk["status"] == "info"
        return next(r for r in rows if "stable period-quintupling" in r["quantity"])

    q = quint("agree", False, [rec("sinusoidal", 0, "shifted sinusoid")])
    assert q["status"] == "explained" and q["ours"] == "no"
    assert "levels 3 and 4 agree, not found stable" in q["note"]
    assert "aimed at it: dents every 5 at 2.5 -> sinusoidal" in q["note"]
    # level 3's loading path has a stable one-hump branch after doubling: no agreement
    assert quint("path", True, [rec("sinusoidal", 0, "shifted sinusoid")])["status"] == "info"
    # level 3 finds the quintupling stable: mesh-dependent, noted, still "info"
    q = quint("stable", False, [rec("period-quintupling", 0, stable="period-quintupling")])
    assert q["status"] == "info" and "level 3 finds it stable" in q["note"]


def test_the_c1_explanation_of_the_sinusoidal_onset_is_two_sided():
    """The onset bracket must reach within 2 % of the computed c1 sign change from either
    side (before: any bracket with hi >= 1.7785 / 1.02, e.g. (18, 30], was explained)."""
    from wrinkle.verify import C1_NEAR, _near_c1, onset_gap

    mu_c1 = 1.7785
    assert onset_gap(1.75, 1.8, mu_c1) == 0.0
    assert onset_gap(None, 1.76, mu_c1) <= C1_NEAR  # 1.0 % below
    assert onset_gap(1.5, 1.7, mu_c1) > C1_NEAR  # 4.4 % below
    assert onset_gap(18.0, 30.0, mu_c1) > C1_NEAR  # far above: not explained
    assert onset_gap(1.8, 2.0, mu_c1) <= C1_NEAR  # 1.2 % above
    assert _near_c1(1.75, mu_c1) <= C1_NEAR < _near_c1(2.0, mu_c1)
    assert _near_c1(1.75, None) is None  # no c1 stage in the scene: no explanation


def _verdicts(mus, lo, hi):
    import numpy as np
    import xarray as xr

    n = len(mus)
    v = {
        "supercritical_lo": ("mu_ratio", np.array(lo)),
        "supercritical_hi": ("mu_ratio", np.array(hi)),
        "growth_ratio_lo": ("mu_ratio", np.full(n, 1.0)),
        "growth_ratio_hi": ("mu_ratio", np.full(n, 1.1)),
        "growth_ratio_c1": ("mu_ratio", np.full(n, 1.05)),
        "c1_fe_lo": ("mu_ratio", np.full(n, 0.1)),
        "c1_fe_hi": ("mu_ratio", np.full(n, -0.1)),
    }
    return xr.Dataset(v, coords={"mu_ratio": np.array(mus, float)})


def test_the_aggregate_fe_verdict_row_can_fail():
    """Every computed ratio must bracket the boundary, with one on each side of the
    transition; no transition point, a ratio that disagrees or an empty side fails (before,
    the bar shrank to what the data had and 0 / 0 passed)."""
    import xarray as xr

    from wrinkle.verify import verdict_rows

    boundary = xr.Dataset({"transition_mu_ratio": 5.0})
    agg = [verdict_rows(_verdicts([2.5, 8.0], [1, 1], [0, 0]), boundary)[-1]]
    agg.append(verdict_rows(_verdicts([2.5, 8.0], [1, 1], [0, 0]), None)[-1])
    agg.append(verdict_rows(_verdicts([2.5, 8.0], [1, 0], [0, 0]), boundary)[-1])
    agg.append(verdict_rows(_verdicts([2.5, 3.0], [1, 1], [0, 0]), boundary)[-1])
    assert [r["status"] for r in agg] == ["pass", "fail", "fail", "fail"]
    assert "no c1 = 0 / Biot transition" in agg[1]["note"]


def test_a_sequence_with_another_stability_structure_fails():
    """Bifurcation sequences: a structural difference (another branch stable at a point both
    have) fails; a naming difference, or paper points beyond our exploration's end, is info
    (before: any mismatch was info)."""
    from wrinkle.verify import sequence_status

    paper = [("sinusoidal", True), ("period-doubling", True), ("period-quadrupling", False)]
    assert sequence_status(list(paper), paper)[0] == "pass"
    renamed = [("sinusoidal", True), ("period-doubling", True), ("anti-symmetric", False)]
    assert sequence_status(renamed, paper)[0] == "info"
    restab = [("sinusoidal", True), ("period-doubling", True), ("period-quadrupling", True)]
    status, why, k = sequence_status(restab, paper)
    assert (status, k) == ("fail", 2) and "B3 is stable (paper: unstable)" in why
    status, why, _ = sequence_status(paper[:2], paper, stop="crease")
    assert status == "info" and "beyond our exploration (stop: crease)" in why
    early = [("sinusoidal", False)]
    assert sequence_status(early, paper)[0] == "fail"


def test_the_report_opens_with_every_row_that_is_not_a_plain_pass():
    from wrinkle.verify import reviewer_summary

    rows = [
        {"quantity": "a", "paper": 1.0, "ours": 1.0, "status": "pass", "note": ""},
        {"quantity": "b", "paper": 2.0, "ours": 3.0, "status": "info", "note": "quoted; more"},
        {"quantity": "c", "paper": 2.0, "ours": 3.0, "status": "fail", "note": "x" * 300},
        {"quantity": "d", "paper": "yes", "ours": "no", "status": "explained", "note": "ev; z"},
    ]
    body = [line for line in reviewer_summary(rows) if line.startswith("| ") and "---" not in line]
    assert [line.split(" | ")[0] for line in body[1:]] == ["| 3", "| 4", "| 2"]  # fail first
    assert "| explained | d | yes | no | ev |" in body[2]
    assert body[1].endswith("... |") and len(body[1]) < 220


def _phases(cases):
    """A phase dataset of FE cases at r_g = 1: ``[(mu_ratio, [phase, ...]), ...]``."""
    import numpy as np
    import xarray as xr

    n = max(len(p) for _, p in cases)
    ph = np.array([p + [""] * (n - len(p)) for _, p in cases], dtype=object)
    return xr.Dataset(
        {
            "source": ("case", np.array(["FE"] * len(cases), dtype=object)),
            "growth_ratio": ("case", np.ones(len(cases))),
            "mu_ratio": ("case", np.array([m for m, _ in cases], float)),
            "phase": (("case", "interval"), ph),
        }
    )


def test_a_threshold_that_comes_and_goes_above_its_onset_fails(paper_values):
    """ "Stable period doubling above 2.5" also claims every larger ratio: onset bracket (2, 3]
    contains 2.5, yet the phase is absent at 10: fail, not pass (before, the flag was printed
    and ignored)."""
    from wrinkle.verify import phase_uniform_rows

    pd = ["flat", "sinusoidal", "period doubling", "crease"]
    sin = ["flat", "sinusoidal", "crease"]
    keep = [(2.0, sin), (3.0, pd), (10.0, pd), (14.0, pd)]
    gone = [(2.0, sin), (3.0, pd), (10.0, sin), (14.0, pd)]

    def doubling(ds):
        return next(
            r for r in phase_uniform_rows(paper_values, ds) if "period doubling ap" in r["quantity"]
        )

    assert doubling(_phases(keep))["status"] == "pass"
    r = doubling(_phases(gone))
    assert r["status"] == "fail" and r["note"].startswith("not monotone")
