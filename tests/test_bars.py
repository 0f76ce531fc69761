"""An exploration's own error bar (wrinkle.path.bars): the production discretisation and its
bar member, p - 1 on the same mesh, against independent values; the phases and the report's
verdicts they decide."""

import json
from pathlib import Path

import numpy as np
import pytest

from wrinkle.cli import main
from wrinkle.fe.families import CANONICAL, MEMBERS, PRODUCTION, PRODUCTION_BAR
from wrinkle.path.bars import bar_member, unresolved_from, verdict_of
from wrinkle.phase import intervals

ROOT = Path(__file__).resolve().parents[1]


def test_the_production_discretisation_is_the_recorded_study_s_choice():
    """PRODUCTION is what the recorded discretisation study chose (the cheapest within its
    target), and its bar member's bar covered the reference's error at every row of the
    study's out-of-sample check."""
    study = json.loads(
        (ROOT / "docs/results/studies/discretisation/discretisation.json").read_text()
    )
    assert study["chosen"] == PRODUCTION
    check = study["bar_check"]
    assert check["middle"] == PRODUCTION and check["rows"]
    assert all(r["cheap_covers"] for r in check["rows"])
    mid, bar = MEMBERS[PRODUCTION], MEMBERS[PRODUCTION_BAR]
    assert (bar.level, bar.degree) == (mid.level, mid.degree - 1)


def test_a_bar_member_is_named_or_refused_in_one_line():
    assert bar_member(PRODUCTION) == PRODUCTION_BAR
    assert bar_member("3p3") is None and bar_member(PRODUCTION, "none") is None
    assert bar_member("3p3", "3p4") == "3p4"
    with pytest.raises(ValueError, match="--bar: wave6p5 is the run's own"):
        bar_member(PRODUCTION, PRODUCTION)
    with pytest.raises(ValueError, match="not a catalogue member"):
        bar_member("1p3", PRODUCTION_BAR)


@pytest.fixture(scope="module")
def one_wave(tmp_path_factory):
    """``wrinkle path`` on its defaults at mu_f/mu_s = 10, r_g = 1, L = L_crw (B1 one wave,
    B2 its period doubling), and the same observable path on p + 1 (wave6p6)."""
    from wrinkle.path.convergence import Point, run_member

    out = tmp_path_factory.mktemp("bars")
    nc = out / "mu_ratio~10" / "growth_ratio~1" / "width~1.nc"
    nc.parent.mkdir(parents=True)
    args = ["path", "--mu-ratio", "10", "--growth-ratio", "1", "--width-over-lcrw", "1"]
    args += ["--max-depth", "2", "--no-crease-pathway", "--out", str(nc), "--json"]
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(args) == 0
    summary = json.loads(buf.getvalue())
    finer = run_member(Point(10.0, 1.0, 1.0, max_depth=2), MEMBERS["wave6p6"])
    return summary, finer, nc


def test_the_default_exploration_carries_bars_that_cover_independent_values(one_wave):
    """B1's bar covers its error against the exact finite-model eigenvalue (finite-depth
    Stroh, no FE); B2's covers the production's distance from p + 1 on the same mesh; both
    members name the same modes and the bar-free discretisation defaults to the production."""
    from wrinkle.analytic.finite_depth import modal_growths
    from wrinkle.bilayer import Bilayer

    summary, finer, _ = one_wave
    assert summary["discretisation"] == PRODUCTION
    bars = summary["bars"]
    assert bars["members"] == [PRODUCTION_BAR, PRODUCTION]
    b1, b2 = bars["points"][:2]
    assert b1["mode_agrees"] and b2["mode_agrees"]
    L, depth = summary["L_crw_over_hf"], 30.0 * summary["L_crw_over_hf"]
    exact = modal_growths(2, L, depth, Bilayer(10.0, 1.0, 0.49))[0]
    assert abs(b1["g_f"] / exact - 1) <= b1["error_bar"]
    assert b1["error_bar"] < 1e-5  # B1 converges with p on any mesh (the study: within 2e-5)
    g6 = next(p["g_f"] for p in finer["points"] if p["name"] == "B2")
    assert abs(b2["g_f"] / g6 - 1) <= b2["error_bar"]
    assert b2["error_bar"] < 1e-2
    assert bars["worst"] == max(b1["error_bar"], b2["error_bar"])


def test_the_exploration_s_dataset_names_its_bar_member(one_wave):
    from wrinkle.io import open_dataset

    summary, _, nc = one_wave
    ds = open_dataset(nc)
    assert ds.attrs["discretisation"] == PRODUCTION and ds.attrs["bar_member"] == PRODUCTION_BAR
    assert ds.attrs["bar_worst"] == pytest.approx(summary["bars"]["worst"], rel=1e-12)


def _point(name, g, stable, mode="period-doubling", other_mode=None, other_g=None):
    other_mode = other_mode or mode
    agree = other_mode == mode
    verdict = (
        "unresolved"
        if not agree or None in stable or stable[0] != stable[1]
        else ("stable" if stable[1] else "unstable")
    )
    return {
        "name": name,
        "g_f": g,
        "g_f_bar_member": other_g or g * (1 + 1e-5),
        "mode": mode,
        "mode_bar_member": other_mode,
        "waves": 2.0,
        "mode_agrees": agree,
        "error_bar": 1e-5 if agree else None,
        "stable": stable,
        "verdict": verdict,
    }


def _summary(points):
    obs = [(0.0, 0.1, "flat"), (0.1, 0.2, "sinusoidal"), (0.2, 0.3, "period-doubling")]
    obs += [(0.3, 0.4, "anti-symmetric")]
    path = [{"g_f_from": a, "g_f_to": b, "pattern": c} for a, b, c in obs]
    return {"observable_path": path, "bars": {"points": points, "observable_path": path}}


def test_the_phases_after_the_first_point_the_members_decide_apart_are_unresolved():
    agree = [_point("B1", 0.1, [True, True], "sinusoidal"), _point("B2", 0.2, [True, True])]
    s = _summary(agree + [_point("B3", 0.3, [True, True], "anti-symmetric")])
    assert [p for *_, p in intervals(s, 0.5)][-1] == "anti-symmetric"
    assert unresolved_from(s["bars"]) is None
    apart = _point("B3", 0.3, [False, True], "anti-symmetric")
    s = _summary(agree + [apart])
    assert [p for *_, p in intervals(s, 0.5)] == [
        "flat",
        "sinusoidal",
        "period doubling",
        "unresolved",
    ]
    assert unresolved_from(s["bars"]) == 0.3
    other = _point("B2", 0.2, [True, True], other_mode="anti-symmetric")
    s = _summary(agree[:1] + [other])
    assert [p for *_, p in intervals(s, 0.5)][2:] == ["unresolved", "unresolved"]
    # a point only the bar member found, inside the production's last interval: from there
    only = dict(_point("B3", 0.35, [None, None], "anti-symmetric"), g_f=None, mode=None)
    only.update(mode_agrees=False, error_bar=None, g_f_bar_member=0.35)
    s = _summary(agree + [only])
    assert [p for *_, p in intervals(s, 0.5)][-1] == "unresolved" and unresolved_from(
        s["bars"]
    ) == pytest.approx(0.35)
    # the last point neither member probed beyond: not probed, not a disagreement
    last = _point("B3", 0.3, [None, None], "anti-symmetric")
    s = _summary(agree + [last])
    assert unresolved_from(s["bars"]) is None and verdict_of(last) == "not probed"
    assert [p for *_, p in intervals(s, 0.5)][-1] == "anti-symmetric"


def _pair_run(tmp_path, mu, b3_stable):
    """A ``wrinkle path`` summary with bars at (mu, 1, 4): B1 sinusoid, B2 doubling, B3 whose
    branch the members call ``b3_stable`` (bar member, production)."""
    pts = [
        _point("B1", 0.12, [True, True], "sinusoidal"),
        _point("B2", 0.15, [True, True]),
        _point("B3", 0.17, list(b3_stable), "anti-symmetric"),
    ]
    after = [(0.17, 0.2, "anti-symmetric")]
    jump = [(0.17, 0.2, "unstable: jump")]

    def path(stable):
        obs = [(0.0, 0.12, "flat"), (0.12, 0.15, "sinusoidal"), (0.15, 0.17, "period-doubling")]
        return [
            {"g_f_from": a, "g_f_to": b, "pattern": c}
            for a, b, c in obs + (after if stable else jump)
        ]

    d = tmp_path / f"mu_ratio~{mu:g}" / "growth_ratio~1"
    d.mkdir(parents=True, exist_ok=True)
    f = d / "width~4.json"
    summary = {
        "observable_path": path(b3_stable[1]),
        "bifurcation_points": [
            {
                "label": p["name"],
                "g_f": p["g_f"],
                "mode": p["mode"],
                "waves": 2.0,
                "stable_branch": p["stable"][1],
                "on_observable_path": True,
            }
            for p in pts
        ],
        "stop": "parameter limit",
        "runtime_s": 1.0,
        "bars": {
            "members": [PRODUCTION_BAR, PRODUCTION],
            "points": pts,
            "folds": [],
            "ties": [],
            "observable_path": path(b3_stable[1]),
            "bar_member": {
                "observable_path": path(b3_stable[0]),
                "ties": [],
                "stop": "parameter limit",
                "points": [],
            },
        },
    }
    f.write_text(json.dumps(summary))
    return str(f)


@pytest.mark.parametrize(
    "b3, status", [((True, True), "reproduced"), ((False, True), "unresolved")]
)
def test_an_exploration_s_pair_decides_a_post_critical_verdict(tmp_path, b3, status):
    """Where the exploration and its bar member agree (and the points converge, their bars
    resolving the order), the pair decides the verdict after doubling; where they disagree it
    is unresolved. Without bars the same run is unresolved (no converged family)."""
    from wrinkle.verify import pair
    from wrinkle.verify.path import observable_verdicts, run_point, verdict_levels, verdict_status

    f = _pair_run(tmp_path, 10.0, b3)
    ev = pair.evidence([f], observable_verdicts, run_point)
    key = pair.key_of(MEMBERS[PRODUCTION])
    levels, _, family = verdict_levels(ev, 10.0, 1.0, "after", key, True)
    assert family == (pair.key_of(MEMBERS[PRODUCTION_BAR]), key)
    assert verdict_status(True, levels, family) == status
    levels, _, family = verdict_levels([], 10.0, 1.0, "after", key, True)
    assert family == () and verdict_status(True, levels, family) == "unresolved"


def test_discretisation_keys_sort_coarse_to_fine():
    """Within a degree the production's mesh ranks between levels 2 and 3; a catalogue name
    for it, "level k" for a ladder key."""
    from wrinkle.verify.pair import key_name, key_of
    from wrinkle.verify.path import describe_discretisation

    keys = [key_of(MEMBERS[x]) for x in ("3p3", "wave6p4", "3p4", "wave6p5", "3p5")]
    assert keys == sorted(keys) and keys[3] == (5, 2.5, PRODUCTION)
    assert key_name(keys[3]) == PRODUCTION and key_name((3, 3)) is None
    assert describe_discretisation(keys[1]) == PRODUCTION_BAR
    assert describe_discretisation((4, 3)) == "level 3 p = 4"
    assert np.isclose(keys[1][1], 2.5)
    # two off-ladder meshes between the same levels are two keys (film1: 8 per wave, 1 row)
    assert len({key_of(m) for m in MEMBERS.values()}) == len(set(CANONICAL.values()))


def test_the_scene_s_key_is_its_explorations_production_key():
    import yaml

    from wrinkle.verify.pair import key_of, scene_key

    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    assert scene_key(cfg) == key_of(MEMBERS[cfg["path"]["discretisation"]])
    assert cfg["path"]["discretisation"] == PRODUCTION
    assert scene_key({"path": {"mesh": 3}}) == (3, 3)


def test_each_exploration_has_a_bar_row_that_fails_beyond_the_target(tmp_path):
    """The report's bar row of an exploration: reproduced where every point beyond B1 has a
    bar within 1e-3 and both members agree; unresolved, naming the point, where one does not."""
    from wrinkle.verify import pair
    from wrinkle.verify.path import observable_verdicts, run_point

    f = _pair_run(tmp_path, 10.0, (True, True))
    (row,) = pair.bar_rows(pair.evidence([f], observable_verdicts, run_point))
    assert row.id == "phase.uniform.bars.mu10" and row.status == "reproduced"
    assert row.error_bar == pytest.approx(1e-5)
    d = json.loads(Path(f).read_text())
    d["bars"]["points"][2]["error_bar"] = 2e-3
    Path(f).write_text(json.dumps(d))
    (row,) = pair.bar_rows(pair.evidence([f], observable_verdicts, run_point))
    assert row.status == "unresolved" and "B3: bar 2.0e-03" in row.note


def test_a_path_that_jumps_or_creases_is_complete_a_budget_is_not():
    """A verdict needing more points than the path has is decided only where the path is
    complete (growth limit, a jump at its last point, self-contact); not after a step budget,
    a depth or a limit point, where later points may exist."""
    from wrinkle.verify.path import path_complete, points_converged

    pts = [((0.1, 0.1 * (1 + 1e-6)), (0, 0)), ((0.2, 0.2 * (1 + 1e-6)), (0, 0))]
    assert path_complete("no stable branch at B2: the observable path jumps")
    assert path_complete("parameter limit") and path_complete("self-contact of the free surface")
    assert not path_complete("step budget") and not path_complete("limit point")
    jumps = ["no stable branch at B2: the observable path jumps"] * 2
    assert points_converged(pts, jumps, 3)
    assert not points_converged(pts, ["step budget", jumps[0]], 3)
    assert not points_converged([pts[0], ((0.2, 0.25), (0, 0))], jumps, 3)  # 20 % apart
