"""The search's states followed on a refinement family: the transfer between meshes, the ends
of a stable stretch against the exploration's own pinpointing, the study over members."""

import json

import numpy as np
import pytest
import xarray as xr

from wrinkle.bilayer import Bilayer
from wrinkle.cli import main
from wrinkle.fe.model import BilayerModel
from wrinkle.fe.transfer import lagrange_rows, transfer
from wrinkle.path.bilayer import BilayerProblem
from wrinkle.path.state_family import follow_state, study

SIZE = {"length": 20.0, "depth": 60.0, "wavelength": 10.0}


def model(level=1, degree=3):
    return BilayerModel(Bilayer(10.0, 1.0), level=level, degree=degree, **SIZE)


def grid_field(m, f):
    X = m.mesh.coords()
    return f(X[:, 0], X[:, 1]).reshape(m.mesh.y.size, m.mesh.x.size, 2)


@pytest.mark.parametrize("p", [1, 2, 3, 5])
def test_piecewise_lagrange_rows_reproduce_polynomials_of_their_degree(p):
    rng = np.random.default_rng(p)
    edges = np.sort(np.concatenate([[0.0, 3.0], rng.uniform(0, 3, 4)]))
    pairs = zip(edges[:-1], edges[1:], strict=True)
    nodes = np.concatenate([[edges[0]]] + [a + (b - a) * np.arange(1, p + 1) / p for a, b in pairs])
    at = np.concatenate([rng.uniform(0, 3, 50), edges])
    for k in range(p + 1):
        assert lagrange_rows(nodes, p, at) @ nodes**k == pytest.approx(at**k, rel=1e-12, abs=1e-12)
    with pytest.raises(ValueError, match="not elements of degree"):
        lagrange_rows(nodes[:-1], p, at) if p > 1 else lagrange_rows(nodes[:-1], 0, at)


def test_transfer_is_exact_where_the_target_space_contains_the_field():
    """A p = 3 field to p = 5 on the same mesh and back is the identity; a field of degree
    <= 2 in X1 and 1 in X2 (zero where the dofs are constrained) reaches another mesh level
    exactly; a state of another domain is refused."""
    src, hi = model(1, 3), model(1, 5)
    rng = np.random.default_rng(0)
    u = rng.standard_normal(src.ndof)
    U = src.full_displacement(u).reshape(src.mesh.y.size, src.mesh.x.size, 2)
    v = transfer(U, src.mesh.x, src.mesh.y, 3, hi)
    V = hi.full_displacement(v).reshape(hi.mesh.y.size, hi.mesh.x.size, 2)
    assert transfer(V, hi.mesh.x, hi.mesh.y, 5, src) == pytest.approx(u, abs=1e-11)

    L, D = SIZE["length"], SIZE["depth"]

    def f(x1, x2):
        return np.column_stack([x1 * (L - x1) * (x2 + 2.0), (x2 + D) * (1.0 + 0.1 * x1)])

    other = model(2, 3)
    w = transfer(grid_field(src, f), src.mesh.x, src.mesh.y, 3, other)
    exact = other.full_displacement(np.zeros(other.ndof))
    free = other.node_dof >= 0
    exact[free] = f(*other.mesh.coords().T)[free]
    assert other.full_displacement(w) == pytest.approx(exact, rel=1e-11, abs=1e-9)

    wide = BilayerModel(Bilayer(10.0, 1.0), 30.0, 60.0, 10.0, level=1)
    with pytest.raises(ValueError, match="domain"):
        transfer(U, src.mesh.x, src.mesh.y, 3, wide)


@pytest.fixture(scope="module")
def shifted_copy():
    """The 2-wavelength model's exploration to B2 (level 1): B1, and the half-wavelength-
    shifted wrinkle (B1's other child) with the growth where it loses stability, pinpointed
    by the exploration's own follow of it."""
    from wrinkle.path.explore import explore

    prob = BilayerProblem(model())
    ex = explore(prob, 0.05, 0.3, max_depth=2, log=None, crease_pathway=False)
    branch = {b.role: b.branch for b in ex.branches}["shifted copy"]
    return prob, ex, [p for p in branch.points if p.stable]


def test_a_followed_state_ends_where_the_exploration_pinpoints_it(shifted_copy):
    """Second method: the shifted wrinkle followed from the middle of its stretch starts at B1
    (a turn: its branch passes the pitchfork onto the observable wrinkle, stable on both
    sides) and loses stability at a bifurcation where the exploration's tie says. B1 is the
    flat path's pinpointed point; the turn's vertex is located to the corrector's resolution
    at a nearly singular tangent stiffness, which the CPU's rounding sets: the points' growth
    scatters by 1e-6 to 2e-5 of g_f there, and the vertex is within 5e-7 (AVX-512 Xeon) to
    7.5e-6 (AMD EPYC) of B1. Bound: 5e-6, or three standard errors of the vertex's fit where
    the scatter makes that wider (measured 4.8e-6 relative on the EPYC); the error bar is not
    vacuous (below 2e-5 of g_f, the largest scatter of the points). The same loss of
    stability pinpointed from other steps lands within 5.4e-7 here (1e-9 at p = 4): near the
    point the tangent is nearly singular too (bound 1e-6)."""
    prob, ex, stable = shifted_copy
    b1 = next(p for p in ex.points if p.label == "B1").g_f
    tie = next(t for t in ex.ties if t.origin == "B1")
    mid = stable[len(stable) // 2]
    r = follow_state(prob, mid.u, mid.p, (0.05, 0.3))
    assert r["found"] and r["negative_at_g"] == 0 and r["pattern"] == "sinusoidal"
    assert (r["from_kind"], r["to_kind"]) == ("turn", "bifurcation")
    resolution = r["g_f_from_resolution"]
    assert resolution is not None and 0 < resolution < 2e-5 * b1
    assert abs(r["g_f_from"] - b1) <= max(5e-6 * b1, 3 * resolution)
    assert r["g_f_to"] == pytest.approx(tie.other_loses_at, rel=1e-6)


def test_a_state_met_by_a_ties_other_child_ends_at_the_fold_fine_steps_find(shifted_copy):
    """The exploration's follow of a state off the path (``tie_states``: the stable child
    where the shifted wrinkle loses stability, followed by wrinkle.path.follow) ends at a
    fold: against the largest growth of a fine walk through it (steps 1e-4 and 1e-5, no
    detection). At the fold the tangent stiffness is singular along the branch, so the
    points' growth scatters by 1.4e-7 relative between step sizes (measured, AMD EPYC):
    bound 1e-6."""
    from wrinkle.continuation.engine import Params, continuation
    from wrinkle.path.explore import BifurcationRecord, explore, probe_children
    from wrinkle.path.follow import Steps, follow_stable_stretch

    prob, ex, _ = shifted_copy
    ex = explore(prob, 0.05, 0.3, max_depth=3, log=None, crease_pathway=False, tie_states=True)
    state = ex.ties[0].other["states"][0]
    assert (state["kind"], state["stop"]) == ("limit", "stability lost")
    other = next(b for b in ex.branches if b.role == "shifted copy").branch
    ev = next(e for e in other.events if e.destabilising)
    assert state["g_f_from"] == pytest.approx(ev.p, rel=1e-3)
    steps = Steps(0.05, 0.3)
    waves = BifurcationRecord.from_event(prob, ev, "", -1, 2.0, True).waves
    kid = next(k for k in probe_children(prob, ev, waves, steps, True)[0] if k.points[-1].stable)
    last = kid.points[-1]
    end = follow_stable_stretch(prob, last.u, last.p, steps, t0=last.tangent)
    assert end.g_f == state["g_f_to"]
    a = end.branch.points[-2]
    for h in (1e-4, 1e-5):
        n = int(3 * (end.g_f - a.p + 0.003) / h) + 50
        prm = Params(ds=h, ds_max=h, ds_min=1e-3 * h, detect=False, max_steps=n)
        prm.corrector_ratio = prm.max_corrector_ratio = 1e9  # fixed steps
        fine = max(q.p for q in continuation(prob, a.u, a.p, prm, t0=a.tangent).points)
        assert state["g_f_to"] == pytest.approx(fine, rel=1e-6)


def test_a_state_transferred_to_another_mesh_is_followed_there(shifted_copy):
    """The level-1 state on level 2 (interpolated, then corrected): its ends are level 2's,
    as level 2's exploration pinpoints them, not level 1's."""
    from wrinkle.path.explore import explore

    prob, ex, stable = shifted_copy
    mid = stable[len(stable) // 2]
    m1, m2 = prob.model, model(2, 3)
    p2 = BilayerProblem(m2)
    U = m1.full_displacement(prob.to_u(mid.u)).reshape(m1.mesh.y.size, m1.mesh.x.size, 2)
    x = p2.to_x(transfer(U, m1.mesh.x, m1.mesh.y, 3, m2))
    r = follow_state(p2, x, mid.p, (0.05, 0.3))
    ex2 = explore(p2, 0.05, 0.3, max_depth=2, log=None, crease_pathway=False)
    tie1 = next(t for t in ex.ties if t.origin == "B1").other_loses_at
    tie2 = next(t for t in ex2.ties if t.origin == "B1").other_loses_at
    assert abs(tie2 - tie1) > 1e-4 * tie1  # the levels differ beyond the tolerances below
    assert r["found"] and r["pattern"] == "sinusoidal"
    assert r["g_f_to"] == pytest.approx(tie2, rel=1e-6)
    assert r["g_f_from"] == pytest.approx(next(p.g_f for p in ex2.points if p.label == "B1"), 5e-6)


def test_a_member_seeds_the_next_one_degree_up(shifted_copy, tmp_path):
    """The chain p -> p + 1: the point a member keeps (where its follow started: here the
    given stable state) is a stable equilibrium inside its stretch, stored on the member's
    node grid and read back as a seed exactly (the same model: identity to 1e-11). One degree
    up on the same mesh, followed from
    that seed, the state ends where p = 4's own exploration pinpoints its loss of stability
    (the tie's other child), not where p = 3's does; a seed of other states is refused."""
    from wrinkle.path.explore import explore
    from wrinkle.path.family_dataset import member_dataset
    from wrinkle.path.state_family import seed_states

    prob, ex, stable = shifted_copy
    mid = stable[len(stable) // 2]
    r = follow_state(prob, mid.u, mid.p, (0.05, 0.3), keep=True)
    g, x = r["kept"]
    assert r["g_f_from"] < g < r["g_f_to"] and g == pytest.approx(mid.p, rel=1e-12)
    assert prob.factorise(prob.jacobian(x, g)).negative == 0
    assert np.linalg.norm(prob.residual(x, g)) < 1e-8 * np.linalg.norm(prob.residual(x, 1.1 * g))

    states = [{"find": 3, "pattern": "sinusoidal"}]
    run = {"member": {"label": "1p3"}, "source": {"path": "s.nc"}, "states": states}
    member_dataset(run, {3: (g, x)}, prob.model, prob).to_netcdf(tmp_path / "m.nc")
    ds = xr.open_dataset(tmp_path / "m.nc")
    seeds, grid = seed_states(ds, states)
    m3 = prob.model
    back = transfer(seeds[3][1], grid["node_x"], grid["node_y"], grid["degree"], m3)
    assert seeds[3][0] == g and back == pytest.approx(prob.to_u(x), abs=1e-11)
    with pytest.raises(ValueError, match="--seed: its states are not the search's"):
        seed_states(ds, [{"find": 3, "pattern": "blocks 3+2"}])

    p4 = BilayerProblem(model(1, 4))
    y = p4.to_x(transfer(seeds[3][1], grid["node_x"], grid["node_y"], 3, p4.model))
    r4 = follow_state(p4, y, g, (0.05, 0.3))
    ex4 = explore(p4, 0.05, 0.3, max_depth=2, log=None, crease_pathway=False)
    tie3 = next(t for t in ex.ties if t.origin == "B1").other_loses_at
    tie4 = next(t for t in ex4.ties if t.origin == "B1").other_loses_at
    assert abs(tie4 - tie3) > 1e-5 * tie3  # the degrees differ beyond the tolerance below
    assert r4["found"] and r4["pattern"] == "sinusoidal" and r4["to_kind"] == "bifurcation"
    assert r4["g_f_to"] == pytest.approx(tie4, rel=1e-6)


def _run(label, ends, found=True, pattern="period-quintupling", kinds=("turn", "bifurcation")):
    member = {
        "found": found,
        "pattern": pattern if found else None,
        "negative_at_g": 0,
        "g_f_from": ends[0],
        "g_f_to": ends[1],
        "from_kind": kinds[0],
        "to_kind": kinds[1],
    }
    state = {
        "find": 2,
        "shape": "dents every 5 at 2.5",
        "method": "homotopy",
        "pattern": "period-quintupling",
        "g": 0.1552,
        "g_f_from": 0.1551,
        "g_f_to": 0.1889,
    }
    return {
        "member": {"label": label},
        "source": {"path": "width~5.nc"},
        "dofs": 1000,
        "runtime_s": 1.0,
        "states": [state | {"member": member}],
    }


def _study(*members):
    from wrinkle.path.convergence import Point

    return study(Point(10.0, 2.5, 5.0), "p", list(members))["states"][0]


def test_the_study_extrapolates_both_ends_and_decides_on_the_two_finest():
    """Members converging geometrically (contraction 0.1): Aitken's value and the bar of
    wrinkle.refinement.study_family; a finest pair that disagrees on the state leaves it
    unresolved and its ends without a value; ends of different kinds are not extrapolated."""
    lo, hi = 0.15490, 0.15510
    r = _study(
        _run("3p3", (lo + 1e-3, hi - 1e-3)),
        _run("3p4", (lo + 1e-4, hi - 1e-4)),
        _run("3p5", (lo + 1e-5, hi - 1e-5)),
    )
    assert r["verdict"] == "stable"
    assert r["from"]["g_f_extrapolated"] == pytest.approx(lo, abs=1e-12)
    assert r["to"]["g_f_extrapolated"] == pytest.approx(hi, abs=1e-12)
    assert r["from"]["contraction"] == pytest.approx(0.1)
    # 3x the finest member's distance (above the floor, a third of the last change 9e-5)
    assert r["from"]["error_bar"] * lo == pytest.approx(3e-5, rel=1e-6)

    r = _study(
        _run("3p3", (lo, hi)),
        _run("3p4", (lo, hi)),
        _run("3p5", (None, None), found=False),
    )
    assert r["verdict"] == "unresolved" and r["to"]["g_f_extrapolated"] is None
    r = _study(
        _run("3p3", (lo, hi), found=False),
        _run("3p4", (lo, hi), pattern="blocks 3+2"),
        _run("3p5", (lo, hi), pattern="blocks 3+2"),
    )
    assert r["verdict"] == "unresolved"  # not found with the search's pattern: not absent
    r = _study(
        _run("3p3", (lo + 1e-3, hi)),
        _run("3p4", (lo + 1e-4, hi), kinds=("bifurcation", "bifurcation")),
        _run("3p5", (lo + 1e-5, hi)),
    )
    assert r["from"]["g_f_extrapolated"] is None and not r["from"]["kinds_agree"]
    with pytest.raises(ValueError, match="members are 3p3, 3p4, 3p5"):
        _study(_run("3p4", (lo, hi)), _run("3p3", (lo, hi)), _run("3p5", (lo, hi)))


def test_bad_states_input_is_one_line(tmp_path, capsys):
    base = ["search-states", "--mu-ratio", "10", "--growth-ratio", "2.5", "--width-over-lcrw"]
    with pytest.raises(SystemExit) as e:  # checked with the arguments, before any work
        main([*base, "5", "--states", str(tmp_path / "none.nc"), "--member", "3p4"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.count("\n") == 1 and "none.nc': no such file" in err
    xr.Dataset({"find_g": ("find", [0.1])}).to_netcdf(tmp_path / "old.nc")
    rc = main([*base, "5", "--states", str(tmp_path / "old.nc"), "--member", "3p4"])
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "keeps no states" in err
    rc = main([*base, "5", "--states", str(tmp_path / "old.nc")])
    err = capsys.readouterr().err
    assert rc == 1 and "one of --member" in err
    with pytest.raises(SystemExit) as e:
        main([*base, "5", "--states", str(tmp_path / "old.nc"), "--seed", "x.nc"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.count("\n") == 1 and "--seed: only with --member" in err
    with pytest.raises(SystemExit) as e:
        main([*base, "5", "--states", str(tmp_path / "old.nc"), "--member", "3p4", "--seed", "x"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.count("\n") == 1 and "--seed 'x': no such file" in err
    rc = main(
        [
            *base,
            "5",
            "--states",
            str(tmp_path / "old.nc"),
            "--member",
            "3p4",
            "--seed",
            str(tmp_path / "old.nc"),
        ]
    )
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "keeps no states" in err
    (tmp_path / "a.json").write_text(json.dumps(_run("3p3", (0.1, 0.2))))
    rc = main(
        [*base, "5", "--states", str(tmp_path / "old.nc"), "--members", str(tmp_path / "a.json")]
    )
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "members are 3p3, 3p4, 3p5" in err


def test_a_search_states_rows_can_come_out_against_the_search():
    """The report's rows of a followed state: stable (the two finest decide), both ends
    against the level-4 search's, tolerance 1 % or the search's step there (the larger):
    a range end 22 % off differs, one within the step is reproduced, one the members end
    differently is unresolved, one where the search's follow stopped is checked one-sided
    (the family's end beyond the stop); the search's row carries the family's range."""
    from wrinkle.path.convergence import Point
    from wrinkle.verify import multistability as vm

    lo, hi = 0.15490, 0.15510
    runs = [_run(lab, (lo + d, hi - d)) for lab, d in (("3p3", 1e-3), ("3p4", 1e-4), ("3p5", 1e-5))]
    st = study(Point(10.0, 2.5, 5.0), "p", runs)
    st["states"][0]["search_step_to"] = 1.8e-5
    rows = {r.id: r for r in vm.state_rows(5.0, st, 4)}
    rid = "multistability.L5.states.period-quintupling.find2"
    assert rows[f"{rid}.stable"].status == "reproduced"
    assert rows[f"{rid}.from"].status == "reproduced"  # 0.1551 against 0.1549 +- 2e-5: < 1 %
    assert rows[f"{rid}.to"].status == "differs"  # 0.1889 against 0.1551
    st["states"][0]["search_g_f_to"] = 0.15512
    st["states"][0]["search_g_f_from"] = 0.1530  # 1.2 % below: differs at 1 % ...
    rows = {r.id: r for r in vm.state_rows(5.0, st, 4)}
    assert rows[f"{rid}.to"].status == "reproduced" and rows[f"{rid}.from"].status == "differs"
    st["states"][0]["search_step_from"] = 3e-3  # ... but not within the search's step
    assert {r.id: r for r in vm.state_rows(5.0, st, 4)}[f"{rid}.from"].status == "reproduced"
    st["states"][0]["search_ends"] = ["restabilised", ""]  # its follow ran out of steps
    to = {r.id: r for r in vm.state_rows(5.0, st, 4)}[f"{rid}.to"]
    # one-sided: the family's end (0.1551) must lie at or above where the search stopped
    assert to.status == "reproduced" and "not at an end" in to.note and to.error_bar is not None
    st["states"][0]["search_g_f_to"] = 0.1600  # the search saw it stable 3 % beyond
    to = {r.id: r for r in vm.state_rows(5.0, st, 4)}[f"{rid}.to"]
    assert to.status == "differs" and to.reference == "beyond 0.160000"
    st["states"][0]["search_g_f_to"] = 0.15512
    runs[2]["states"][0]["member"]["to_kind"] = "limit"
    st = study(Point(10.0, 2.5, 5.0), "p", runs)
    rows = {r.id: r for r in vm.state_rows(5.0, st, 4)}
    assert rows[f"{rid}.to"].status == "unresolved" and rows[f"{rid}.stable"].status == "reproduced"
    find = {"shape": "dents every 5 at 2.5", "stable_pattern": "period-quintupling"}
    assert vm._family_range([st], find) == "; p family: 0.154900 +- 2e-04 to no value"


def test_the_bar_pair_gives_each_end_the_productions_value_and_their_difference():
    """The production and its bar member (family ``bar``): each end is the production's own
    value with ``|g_5 - g_4| / |g_5|`` as its bar (no extrapolation from two members); a bar
    member that does not find the state leaves it unresolved; a bar above 1e-3 makes an end
    that agrees with the search unresolved, and the pattern row of the report is decided by
    the pair (the two members' flags, not one discretisation)."""
    from wrinkle.path.convergence import Point
    from wrinkle.verify import multistability as vm

    lo, hi = 0.15510, 0.18890
    runs = [_run("wave6p4", (lo + 2e-5, hi - 2.8e-4)), _run("wave6p5", (lo, hi))]
    st = study(Point(10.0, 2.5, 5.0), "bar", runs)
    s = st["states"][0]
    assert s["verdict"] == "stable"
    assert s["from"]["g_f_value"] == lo and s["from"]["g_f_extrapolated"] is None
    assert s["from"]["error_bar"] == pytest.approx(2e-5 / lo)
    assert s["to"]["error_bar"] == pytest.approx(2.8e-4 / hi)
    s["search_g_f_from"], s["search_g_f_to"] = lo, hi
    rows = {r.id: r for r in vm.state_rows(5.0, st, (5, 2.5, "wave6p5"))}
    rid = "multistability.L5.bar.period-quintupling.find2"
    assert rows[f"{rid}.stable"].status == "reproduced"
    assert rows[f"{rid}.from"].status == "reproduced"  # bar 1.3e-4
    to = rows[f"{rid}.to"]  # bar 1.5e-3: within the row's 1 %, not within the target
    assert to.status == "unresolved" and "exceeds the target" in to.note
    assert vm.state_flags([st], "period-quintupling") == {
        (4, 2.5, "wave6p4"): True,
        (5, 2.5, "wave6p5"): True,
    }
    levels, members = vm.with_family({(5, 2.5, "wave6p5"): True}, None, "period-quintupling", [st])
    assert sorted(members) == [(4, 2.5, "wave6p4"), (5, 2.5, "wave6p5")]
    assert vm._family_status(None, "period-quintupling", [st]) == "reproduced"
    runs[0]["states"][0]["member"].update(found=False, pattern=None)
    st = study(Point(10.0, 2.5, 5.0), "bar", runs)
    assert st["states"][0]["verdict"] == "unresolved"
    assert st["states"][0]["from"]["g_f_value"] is None
    assert vm._family_status(None, "period-quintupling", [st]) == "unresolved"


def test_the_search_takes_the_sheet_past_a_turn_as_another_state(shifted_copy):
    """The search follows its states with wrinkle.path.follow: the shifted wrinkle followed
    from the middle of its stretch ends at its turn at B1 (its branch passes the pitchfork
    onto the observable wrinkle) instead of joining the two. ``past_turns`` takes the sheet
    beyond the turn as a candidate: against the observable state it is that state; with
    nothing known it is a new state whose own stretch starts at the same turn (not followed
    back through it: stretch_past_turn) and ends where the exploration pinpoints the
    observable path's loss of stability (B2). Bounds: B1 as in
    the test above (the turn's vertex at a nearly singular tangent); B2 1e-6 (pinpointed
    both times, from other steps)."""
    from wrinkle.path.search import Found, classify, corrected_nearest, past_turns

    prob, ex, stable = shifted_copy
    b1, b2 = (next(p for p in ex.points if p.label == lab).g_f for lab in ("B1", "B2"))
    mid = stable[len(stable) // 2]
    f = classify(prob, Found(shape="shifted", g=mid.p, x=mid.u), mid.u, [], (0.05, 0.3))
    assert f.new and f.ends == ("turn", "bifurcation") and len(f.turns) == 1
    tol = max(5e-6 * b1, 3 * f.turns[0].resolution)
    assert abs(f.g_from - b1) <= tol
    obs = {b.role: b.branch for b in ex.branches}["observable"]
    path = [(p.p, p.u) for p in obs.points if p.stable]

    def observable(g):
        return [("observable", corrected_nearest(prob, path, g))]

    (c,) = past_turns(prob, [f], observable, (0.05, 0.3))
    assert c.g > f.g_from and not c.new and c.same_as == "observable"
    (c,) = past_turns(prob, [f], lambda g: [], (0.05, 0.3))
    assert c.new and c.negative == 0 and c.name == "sinusoidal" and c.method == "homotopy"
    assert c.ends == ("turn", "bifurcation") and c.g_from == f.g_from  # the one turn
    assert c.g_to == pytest.approx(b2, rel=1e-6)
