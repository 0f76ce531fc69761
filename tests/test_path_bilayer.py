"""The continuation engine on the FE bilayer: B1 and the weakly nonlinear amplitude."""

import math

import numpy as np
import pytest

from wrinkle.analytic.critical import local_minimum
from wrinkle.analytic.finite_depth import modal_growths
from wrinkle.analytic.weakly_nonlinear import c1_coefficient
from wrinkle.bilayer import Bilayer
from wrinkle.continuation.engine import Params, continuation, switch
from wrinkle.fe.eigen import locate
from wrinkle.fe.model import BilayerModel
from wrinkle.path.bilayer import BilayerProblem

NU = 0.49


def one_wave(mu_ratio, rg=1.0):
    loc = local_minimum(Bilayer(mu_ratio, rg, NU))
    L = 2 * math.pi / loc.kh
    return BilayerModel(Bilayer(mu_ratio, rg, NU), L, 30 * L, L), loc


@pytest.mark.parametrize("mu_ratio", [10.0, 1.5])
def test_b1_and_amplitude_against_c1(mu_ratio):
    model, loc = one_wave(mu_ratio)
    prob = BilayerProblem(model)
    g0 = 0.8 * loc.g_f
    prm = Params(ds=0.05 * loc.g_f, ds_max=0.1 * loc.g_f, p_max=1.1 * loc.g_f, max_steps=40)
    br = continuation(prob, prob.to_x(model.flat_state(g0)), g0, prm)
    b1 = next(e for e in br.events if e.kind == "bifurcation")
    g_ref = modal_growths(2, model.length, model.depth, Bilayer(mu_ratio, 1.0, NU))[0]
    g_fe, _ = locate(model, 2, g_ref)
    assert b1.p == pytest.approx(g_fe, rel=1e-6)  # engine == fe-eigen
    c1 = c1_coefficient(Bilayer(mu_ratio, 1.0, NU)).c1
    # follow the bifurcated branch a little and fit A_s^2 = (g - g_c)/c1
    # step sizes in the scaled unknowns: surface amplitude per unit of the null vector
    per = abs(prob.surface_amplitude(b1.u + b1.null_vectors[0], b1.p, 1.0))
    a0 = 0.004  # first point: A_s = 0.004 h_f, then steps of ~0.003 h_f
    kids = switch(
        prob,
        b1,
        Params(ds=0.003 / per, ds_max=0.004 / per, ds_min=1e-12, max_steps=6, detect=False),
        eps=a0 / per,
    )
    kid = kids[0]
    amps = np.array([prob.surface_amplitude(pt.u, pt.p, 1.0) for pt in kid.points])
    dg = np.array([pt.p for pt in kid.points]) - b1.p
    ok = np.abs(amps) > 1e-3
    slope = np.polyfit(amps[ok] ** 2, dg[ok], 1)[0]  # = c1 near B1
    assert np.sign(slope) == np.sign(c1)
    assert slope == pytest.approx(c1, rel=0.10)
    # stability of the bifurcated branch follows the sign of c1
    assert kid.points[-1].stable == (c1 > 0)


def test_path_command_one_wave_period_doubling(tmp_path, capsys):
    import json

    from wrinkle.cli import main
    from wrinkle.io import open_dataset

    out = tmp_path / "path.nc"
    rc = main(
        [
            "path",
            "--mu-ratio",
            "10",
            "--growth-ratio",
            "1",
            "--width-over-lcrw",
            "1",
            "--max-depth",
            "2",
            "--growth-max-factor",
            "2.2",
            "--out",
            str(out),
            "--json",
        ]
    )
    assert rc == 0
    res = json.loads(capsys.readouterr().out)
    pts = res["bifurcation_points"]
    assert [p["mode"] for p in pts] == ["sinusoidal", "period-doubling"]
    assert pts[0]["g_f"] == pytest.approx(0.11901, rel=1e-4) and pts[0]["stable_branch"]
    assert pts[1]["g_f"] > 1.5 * pts[0]["g_f"]
    ds = open_dataset(out)
    assert set(np.unique(ds.branch.values)) >= {0, 1}
    assert ds.negative_eigenvalues.values[ds.branch.values == 0][0] == 0


def test_observable_path_does_not_depend_on_the_eigenvector_sign(monkeypatch):
    # +-phi at B1 (integer wave number) are the same periodic wrinkle shifted by half a
    # wavelength, but the sliding ends admit different perturbations on each: troughs at the
    # ends admit period doubling, crests at the ends do not (their first loss of stability is
    # much later). Following only the child of the solver's sign made B2 mesh dependent.
    import wrinkle.path.explore as ex_mod
    from wrinkle.analytic.critical import sinusoidal_minimum

    loc, Lc = sinusoidal_minimum(Bilayer(10.0, 1.0, NU), "test")
    model = BilayerModel(Bilayer(10.0, 1.0, NU), 2 * Lc, 30 * Lc, Lc, 1)
    prob = BilayerProblem(model)

    def run():
        ex = ex_mod.explore(
            prob, 0.8 * loc.g_f, 3 * loc.g_f, max_depth=2, log=None, crease_pathway=False
        )
        return ex, [(p.mode, p.g_f) for p in ex.points]

    ex_a, pts_a = run()
    real_switch = ex_mod.switch

    def flipped(problem, ev, *a, **k):
        ev.null_vectors = [-v for v in ev.null_vectors]
        return real_switch(problem, ev, *a, **k)

    monkeypatch.setattr(ex_mod, "switch", flipped)
    _, pts_b = run()
    assert [m for m, _ in pts_a] == ["sinusoidal", "period-doubling"]
    assert [m for m, _ in pts_b] == [m for m, _ in pts_a]
    assert pts_b[1][1] == pytest.approx(pts_a[1][1], rel=1e-6)
    copy = next(b for b in ex_a.branches if b.role == "shifted copy")
    lost = [e.p for e in copy.branch.events if e.negative_before == 0 and e.negative_after > 0]
    assert not lost or min(lost) > pts_a[1][1]  # the copy destabilises later


def test_the_child_followed_after_doubling_does_not_depend_on_the_eigenvector_sign(monkeypatch):
    # mu 10, r_g 2.5, L = 4 L_crw: the +-phi children of the period-doubling point are the
    # doubled pattern and its copy shifted by one first-pattern wavelength; the sliding ends
    # make them distinct (one loses stability at a quadrupling near 0.1566, the other ~0.1616
    # on level 3). Following the stable child of the solver's sign let the machine's rounding
    # pick B3 (0.155962 vs 0.162173 at p = 5 on two CPUs); both are followed now and the first
    # to lose stability is kept (as at B1).
    import wrinkle.path.explore as ex_mod
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.span import growth_span

    loc, _, _, prob = exploration_problem(Bilayer(10.0, 2.5, NU), 4, 30, 3, 3)
    span = growth_span(loc.g_f)

    def run():
        ex = ex_mod.explore(prob, *span, max_depth=3, log=None, crease_pathway=False)
        return ex, [(p.mode, p.g_f) for p in ex.points]

    ex_a, pts_a = run()
    real_switch = ex_mod.switch
    flips = []

    def flipped(problem, ev, *a, **k):
        if flips:  # B1 keeps the solver's sign; later points (and the probes of the other
            # children's next points) get the flipped null vector
            ev.null_vectors = [-v for v in ev.null_vectors]
        flips.append(1)
        return real_switch(problem, ev, *a, **k)

    monkeypatch.setattr(ex_mod, "switch", flipped)
    _, pts_b = run()
    assert [m for m, _ in pts_a] == ["sinusoidal", "period-doubling", "period-quadrupling"]
    assert [m for m, _ in pts_b] == [m for m, _ in pts_a]
    assert pts_b[2][1] == pytest.approx(pts_a[2][1], rel=1e-6)
    other = next(b for b in ex_a.branches if b.role == "other child" and b.origin == "B2")
    lost = [e.p for e in other.branch.events if e.negative_before == 0 and e.negative_after > 0]
    # the other child is stable beyond the kept one's B3 (by > 1 %: not a rounding tie)
    assert not lost or min(lost) > 1.01 * pts_a[2][1]
    # the two children's losses are recorded: 3.2 % apart (0.161589 vs 0.156606, measured on
    # an AMD EPYC), so the kept one's B3 decides; B1's copies are resolved as well
    tie_b1, tie = ex_a.ties
    assert (tie_b1.origin, tie_b1.decides, tie_b1.choice) == ("B1", "B2", "resolved")
    assert (tie.origin, tie.decides, tie.choice) == ("B2", "B3", "resolved")
    assert tie.gap == pytest.approx(0.161589 / 0.156606 - 1, rel=1e-3)
    assert tie.other is None  # B3 is the last point (max depth): nothing probed after it


def test_a_near_tie_of_the_two_children_leaves_the_path_after_b3_unresolved():
    # mu 10, r_g 2, L = 4 L_crw, level 3, p = 3: the doubled pattern and its shifted copy lose
    # stability at the same anti-symmetric point to 1e-5 relative or closer, but the one's
    # pitchfork there is supercritical (a stable branch) and the other's subcritical; which is
    # kept was the CPU's rounding. Now neither: the verdict is unresolved.
    # The gap itself is not resolved. Measured on one Xeon: 1.1e-7 and 1.2e-7 (steps x 1 and
    # x 0.6); before a rounding-level change of dR/dg 8.6e-6 and 1.2e-6, on another machine
    # 1.8e-5, earlier on other CPUs 1e-10 .. 1e-6. The other child's loss point moved 7.7e-6
    # with the steps there (the pinpointing resolves 1e-10; which equilibrium the followed
    # child is on, less). So the test bounds the gap by 1e-4: a near-tie (B1's children are
    # 2.5e-2 apart; the tie tolerance is 1e-2), not a rounding-level one.
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.explore import explore
    from wrinkle.path.patterns import TIED_PATTERN
    from wrinkle.path.span import growth_span

    loc, _, _, prob = exploration_problem(Bilayer(10.0, 2.0, NU), 4, 30, 3, 3)
    ex = explore(prob, *growth_span(loc.g_f), max_depth=4, log=None, crease_pathway=False)
    assert [p.mode for p in ex.points[:3]] == ["sinusoidal", "period-doubling", "anti-symmetric"]
    tie_b1, tie = ex.ties
    assert tie_b1.decides == "B2" and tie_b1.choice == "resolved"  # 2.5 % apart
    assert tie.decides == "B3" and abs(tie.gap) < 1e-4
    assert tie.other["g_f"] == pytest.approx(ex.points[2].g_f, rel=1e-4)
    assert {tie.kept["outcome"], tie.other["outcome"]} == {"stable branch", "jump"}
    assert tie.choice == "unresolved"
    assert ex.observable[-1][0] == ex.points[2].g_f and ex.observable[-1][2] == TIED_PATTERN


def test_the_states_b1s_other_child_meets_are_followed_to_their_loss_of_stability():
    # Fig 9 at L = 5 L_crw, level 3, p = 3 (the p family's 3p3 member, --tie-states): B1's
    # half-wavelength-shifted copy loses stability 0.7 % after the kept child, into a
    # quintupling whose +-phi children are stable and distinct. A second method reached the
    # same state: the dent homotopy of the level-3 search (dents every 5 at 2.5, then traced
    # both ways; rule multistability_search_check) found it stable over 0.1552587-0.1556468.
    from wrinkle.path.bilayer import exploration_problem
    from wrinkle.path.explore import explore
    from wrinkle.path.span import growth_span

    loc, _, _, prob = exploration_problem(Bilayer(10.0, 2.5, NU), 5, 30, 3, 3)
    ex = explore(
        prob, *growth_span(loc.g_f), max_depth=4, log=None, crease_pathway=False, tie_states=True
    )
    (tie,) = ex.ties
    other = tie.other
    assert tie.origin == "B1" and tie.decides == "B2"
    assert (other["mode"], other["outcome"]) == ("period-quintupling", "stable branch")
    assert other["g_f"] == pytest.approx(0.1552587, rel=1e-5)  # the search's onset
    ends = sorted(s["g_f_to"] for s in other["states"])
    assert len(ends) == 2 and all(s["stop"] == "stability lost" for s in other["states"])
    assert other["g_f"] < ends[0] < ends[1]
    # the search's state is the later one: measured 0.1556537 here, 4.4e-5 from the
    # search's, whose steps (from g* both ways) differ; the tolerance is 2x that
    assert ends[1] == pytest.approx(0.1556468, rel=1e-4)
