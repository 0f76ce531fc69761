"""Continuation engine on problems with closed-form answers (no FE)."""

import math

import numpy as np
import pytest

from wrinkle.continuation.engine import Params, continuation, switch
from wrinkle.continuation.problem import FunctionProblem

ALPHA, BETA, K = 0.5, 1.0, 2.0
SLOPE = BETA - 2 * ALPHA**2 / K  # post-buckling p = 1 + SLOPE x^2


def pitchfork(alpha=ALPHA, beta=BETA):
    # E = 1/2 (1-p) x^2 + 1/2 K y^2 + alpha x^2 y + 1/4 beta x^4
    def R(u, p):
        x, y = u
        return [(1 - p) * x + 2 * alpha * x * y + beta * x**3, K * y + alpha * x**2]

    def J(u, p):
        x, y = u
        return np.array(
            [[1 - p + 2 * alpha * y + 3 * beta * x**2, 2 * alpha * x], [2 * alpha * x, K]]
        )

    return FunctionProblem(R, J, lambda u, p: [-u[0], 0.0])


def test_pitchfork_point_and_post_buckling_slope():
    prob = pitchfork()
    br = continuation(prob, [0.0, 0.0], 0.0, Params(ds=0.05, p_max=2.0))
    bif = [e for e in br.events if e.kind == "bifurcation"]
    assert len(bif) == 1
    ev = bif[0]
    assert ev.p == pytest.approx(1.0, rel=1e-8)
    assert abs(ev.null_vectors[0][0]) == pytest.approx(1.0, abs=1e-6)  # mode along x
    assert br.points[0].stable and not br.points[-1].stable
    kids = switch(prob, ev, Params(ds=0.01), max_steps=20)
    assert len(kids) == 2  # +x and -x
    for kid in kids:
        for pt in kid.points[1:]:
            x, y = pt.u
            assert pt.p == pytest.approx(1 + SLOPE * x**2, abs=1e-8)
            assert y == pytest.approx(-ALPHA * x**2 / K, abs=1e-9)
        assert all(pt.stable for pt in kid.points[1:])  # SLOPE > 0: supercritical


def test_subcritical_pitchfork_is_unstable():
    prob = pitchfork(alpha=1.0, beta=0.5)  # slope 0.5 - 1 = -0.5
    br = continuation(prob, [0.0, 0.0], 0.0, Params(ds=0.05, p_max=2.0))
    ev = br.events[0]
    kids = switch(prob, ev, Params(ds=0.01), max_steps=15)
    for kid in kids:
        assert kid.points[-1].p < 1.0
        assert not any(pt.stable for pt in kid.points[1:])


def test_transcritical():
    gam = 0.8
    prob = FunctionProblem(
        lambda u, p: [(1 - p) * u[0] + gam * u[0] ** 2, 3 * u[1]],
        lambda u, p: np.array([[1 - p + 2 * gam * u[0], 0], [0, 3.0]]),
        lambda u, p: [-u[0], 0.0],
    )
    br = continuation(prob, [0.0, 0.0], 0.0, Params(ds=0.05, p_max=2.0))
    ev = br.events[0]
    assert ev.kind == "bifurcation" and ev.p == pytest.approx(1.0, rel=1e-8)
    kids = switch(prob, ev, Params(ds=0.01), max_steps=15)
    assert len(kids) == 2
    for kid in kids:
        for pt in kid.points[1:]:
            assert pt.p == pytest.approx(1 + gam * pt.u[0], abs=1e-8)  # p = 1 + gamma x


def test_fold_is_a_limit_point():
    # R = u^3 - u - p: folds at u = -+1/sqrt(3), p = +-2/(3 sqrt 3)
    prob = FunctionProblem(
        lambda u, p: [u[0] ** 3 - u[0] - p],
        lambda u, p: np.array([[3 * u[0] ** 2 - 1]]),
        lambda u, p: [-1.0],
    )
    br = continuation(prob, [-1.5], -1.875, Params(ds=0.05, max_steps=200, p_max=1.0))
    folds = [e for e in br.events if e.kind == "limit"]
    assert len(folds) == 2 and not [e for e in br.events if e.kind == "bifurcation"]
    pf = 2 / (3 * math.sqrt(3))
    assert folds[0].p == pytest.approx(pf, rel=1e-8)
    assert folds[0].u[0] == pytest.approx(-1 / math.sqrt(3), rel=1e-4)
    assert folds[1].p == pytest.approx(-pf, rel=1e-8)


def test_double_eigenvalue():
    # O(2)-symmetric: every direction bifurcates, p = 1 + r^2
    def R(u, p):
        r2 = u @ u
        return (1 - p) * u + r2 * u

    def J(u, p):
        return (1 - p + u @ u) * np.eye(2) + 2 * np.outer(u, u)

    prob = FunctionProblem(R, J, lambda u, p: -np.asarray(u))
    br = continuation(prob, [0.0, 0.0], 0.0, Params(ds=0.07, p_max=2.0))
    ev = br.events[0]
    assert ev.negative_after - ev.negative_before == 2  # two eigenvalues in one step
    assert ev.p == pytest.approx(1.0, rel=1e-8) and len(ev.null_vectors) == 2
    kids = switch(prob, ev, Params(ds=0.01), max_steps=10)
    assert len(kids) >= 4
    for kid in kids:
        for pt in kid.points[1:]:
            assert pt.p == pytest.approx(1 + pt.u @ pt.u, abs=1e-8)


def test_crossings_in_one_step_are_separate_events_unless_closer_than_1e_6():
    # R = diag(c - p) u: eigenvalue c_i - p crosses at p = c_i; the first two are 5e-7 apart
    # (one event with two null vectors), the next 1e-4 and 0.2 further (separate events)
    c = np.array([1.0, 1.0 + 5e-7, 1.0001, 1.2, 3.0])

    prob = FunctionProblem(
        lambda u, p: (c - p) * u, lambda u, p: np.diag(c - p), lambda u, p: -np.asarray(u)
    )
    br = continuation(prob, np.zeros(5), 0.5, Params(ds=1.0, ds_max=1.0, p_max=1.5))
    got = [(e.p, e.negative_before, e.negative_after, len(e.null_vectors)) for e in br.events]
    assert [g[1:] for g in got] == [(0, 2, 2), (2, 3, 1), (3, 4, 1)]
    for (p, *_), ref in zip(got, [1.0, 1.0001, 1.2], strict=True):
        assert p == pytest.approx(ref, abs=1e-10)
    # the null vectors of the double event span the two crossing directions
    X = np.column_stack(br.events[0].null_vectors)
    assert np.linalg.norm(X[2:]) < 1e-6


def test_crossing_at_the_end_of_a_step():
    # the first step (p 0.5 -> 1.5) ends 1e-8 after a crossing: within the 1e-6 |p| that
    # would join later crossings, at the step's end
    c = np.array([1.5 - 1e-8, 1.5 + 1e-7, 3.0])
    prob = FunctionProblem(
        lambda u, p: (c - p) * u, lambda u, p: np.diag(c - p), lambda u, p: -np.asarray(u)
    )
    br = continuation(prob, np.zeros(3), 0.5, Params(ds=1.0, ds_max=1.0, p_max=1.6))
    assert br.points[1].p == pytest.approx(1.5, abs=1e-12)
    ev = br.events[0]
    assert ev.p == pytest.approx(1.5 - 1e-8, abs=1e-11)
    assert (ev.negative_before, ev.negative_after) == (0, 1)  # the end's inertia
    assert sum(e.negative_after - e.negative_before for e in br.events) == 2


def _stiffening_mode_problem(n=20, k=0.05, beta=4.0, gam=0.5, seed=3):
    """``E = 1/2 u.A u + 1/2 beta x^2 y^2 + gam x^2 y - p x`` with ``x = phi.u``, ``y =
    psi.u`` and ``A = diag(1, k, 1..3)`` in a random orthonormal basis ``(phi, psi, ...)``:
    the branch is ``y = -gam x^2 / (k + beta x^2)``, ``p = x + beta x y^2 + 2 gam x y``, the
    others zero. Along it ``J_yy = k + beta x^2`` grows from the soft ``k`` by a factor ~80,
    so chord iterations on the previous point's factorisation contract poorly (the change is
    nearly of rank one, which Broyden's updates learn)."""
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    phi, psi = Q[:, 0], Q[:, 1]
    A = Q @ np.diag(np.r_[1.0, k, np.linspace(1.0, 3.0, n - 2)]) @ Q.T

    def R(u, p):
        x, y = phi @ u, psi @ u
        fx = beta * x * y**2 + 2 * gam * x * y - p
        return A @ u + fx * phi + (beta * x**2 * y + gam * x**2) * psi

    def J(u, p):
        x, y = phi @ u, psi @ u
        pp, ps = np.outer(phi, phi), np.outer(phi, psi)
        return (
            A
            + (beta * y**2 + 2 * gam * y) * pp
            + (2 * beta * x * y + 2 * gam * x) * (ps + ps.T)
            + beta * x**2 * np.outer(psi, psi)
        )

    prob = FunctionProblem(R, J, lambda u, p: -phi)
    count = [0]
    base = prob.factorise

    def factorise(M):
        count[0] += 1
        return base(M)

    prob.factorise = factorise
    branch = {"k": k, "beta": beta, "gam": gam}
    return prob, phi, psi, branch, count


@pytest.mark.parametrize(
    "update, maxit", [("broyden", 14), ("none", 14), ("broyden", 2)], ids=["broyden", "none", "2"]
)
def test_broyden_updates_the_chord_along_a_stiffening_mode(update, maxit):
    """The same branch (closed form) with the Broyden-updated chord, the plain chord, and
    Broyden cut off after 2 iterations (full Newton then); in a weighted arclength metric (the
    updates' inner product)."""
    prob, phi, psi, b, count = _stiffening_mode_problem()
    prob.weights = np.random.default_rng(7).uniform(0.5, 2.0, len(phi))
    prm = Params(
        ds=0.1, ds_max=0.1, max_steps=15, detect=False, chord_update=update, broyden_maxit=maxit
    )
    br = continuation(prob, np.zeros(len(phi)), 0.0, prm)
    assert len(br.points) - 1 == 15
    # through the stiffening (J_yy doubles at x = sqrt(k / beta)), whatever the weights
    assert float(phi @ br.points[-1].u) > 4 * np.sqrt(b["k"] / b["beta"])
    for pt in br.points:
        x, y = float(phi @ pt.u), float(psi @ pt.u)
        assert np.linalg.norm(pt.u - x * phi - y * psi) <= 1e-9
        assert y == pytest.approx(-b["gam"] * x**2 / (b["k"] + b["beta"] * x**2), abs=1e-8)
        p = x + b["beta"] * x * y**2 + 2 * b["gam"] * x * y
        assert pt.p == pytest.approx(p, abs=1e-8)
    per_step = (count[0] - 1) / 15  # (one factorisation at the start point)
    if update == "broyden" and maxit > 2:  # one factorisation per step, at the point, mostly
        assert per_step <= 1.2
    else:  # the plain chord stalls, or Broyden is cut off: full Newton takes over
        assert per_step >= 1.8


def test_chord_update_is_checked():
    with pytest.raises(ValueError, match="chord_update must be 'broyden' or 'none'"):
        Params(chord_update="bfgs")


class _NoisyLine(FunctionProblem):
    """``R = u - p`` plus a rounding-like perturbation of size 1e-7 that no Newton step
    removes, with that level declared as the problem's residual floor."""

    LEVEL = 1e-7

    def __init__(self):
        def R(u, p):
            x = u[0]
            return [x - p + self.LEVEL * math.sin(1e9 * x)]

        super().__init__(R, lambda u, p: np.array([[1.0]]), lambda u, p: [-1.0])

    def residual_floor(self, u, p):
        return self.LEVEL


def test_a_tolerance_far_below_the_rounding_level_stops_at_the_level():
    """newton_tol 1e-15 lies 1e8 below what R resolves (more than the 1e4 window in which
    the floor is asked before Newton stalls): the corrector stops at the declared level
    instead of failing, on every step."""
    prob = _NoisyLine()
    br = continuation(prob, [0.0], 0.0, Params(ds=0.1, p_max=1.0, newton_tol=1e-15))
    assert br.points[-1].p >= 1.0 - 1e-9  # reached the end, not stopped at the start
    for pt in br.points:
        assert abs(pt.u[0] - pt.p) <= 4 * _NoisyLine.LEVEL


class _UnderestimatedCubic(FunctionProblem):
    """``R = u + u^3 - p`` plus a rounding-like perturbation of size 1e-7 that no Newton step
    removes, whose declared floor (1e-10) is too low, as an estimate can be, and whose
    declared worst-case bound (1e-5) is 100 times too high."""

    LEVEL = 1e-7

    def __init__(self, bound):
        self.bound = bound

        def R(u, p):
            x = u[0]
            return [x + x**3 - p + self.LEVEL * math.sin(1e9 * x)]

        super().__init__(R, lambda u, p: np.array([[1.0 + 3 * u[0] ** 2]]), lambda u, p: [-1.0])

    def residual_floor(self, u, p):
        return 1e-10

    def residual_bound(self, u, p):
        return self.bound


def test_a_stall_below_the_worst_case_bound_stops_there_not_at_the_bound():
    """With the floor underestimated, Newton stalls at |R| ~ 1e-7, above twice the floor: the
    corrector fails once the noise is felt and the branch ends early (step size underflow at
    p = 0.26). With a worst-case bound declared, a stall below it is accepted: the branch
    reaches the end, every point as accurate as the arithmetic allows (|R| <= 4e-7), not
    merely within the bound (1e-5)."""
    tol = Params(ds=0.1, p_max=1.0, newton_tol=1e-12)
    short = continuation(_UnderestimatedCubic(None), [0.0], 0.0, tol)
    assert short.points[-1].p < 0.5 and short.stop == "step size underflow"
    br = continuation(_UnderestimatedCubic(1e-5), [0.0], 0.0, tol)
    assert br.points[-1].p >= 1.0 - 1e-9
    for pt in br.points:
        x = pt.u[0]
        assert abs(x + x**3 - pt.p) <= 4 * _UnderestimatedCubic.LEVEL


def _counting(prob):
    """``prob`` whose factorisations are counted while alive: ``(prob, alive, peak)``."""
    import weakref

    alive, peak = set(), [0]
    base = prob.factorise

    def factorise(J):
        f = base(J)
        alive.add(id(f))
        weakref.finalize(f, alive.discard, id(f))
        peak[0] = max(peak[0], len(alive))
        return f

    prob.factorise = factorise
    return prob, alive, peak


def _four_crossings():
    """Four uncoupled modes whose eigenvalues ``d_i - p - 0.3 sin 3p`` cross zero at growths
    with a closed form (the roots), nonlinear in ``p``: Brent takes several iterates."""
    d = np.array([1.0, 2.0, 3.0, 4.0])

    def shift(p):
        return d - p - 0.3 * math.sin(3 * p)

    return FunctionProblem(
        lambda u, p: shift(p) * np.asarray(u) + np.asarray(u) ** 3,
        lambda u, p: np.diag(shift(p) + 3 * np.asarray(u) ** 2),
        lambda u, p: -(1 + 0.9 * math.cos(3 * p)) * np.asarray(u),
    ), d


@pytest.mark.parametrize("keep", [1, 3, 1000])
def test_pinpointing_holds_few_factorisations_and_finds_the_same_points(monkeypatch, keep):
    """Each factorisation of the FE tangent holds a PARDISO handle, pooled with its memory
    (~0.2 GB at 60k dofs, p = 5), so how many are alive at once sets a run's peak memory.
    Brent's iterates keep theirs only while among the nearest to the latest one, and none
    outlives its pinpointing: scipy's wrapper of the test function is a self-referencing
    closure, so without the cyclic GC (disabled here) they lived on (measured before: 19
    alive after the four crossings, 23 at the peak; now 0 and 7). Keeping fewer changes
    nothing but the cost: an event at a reduced iterate is solved again."""
    import gc

    from scipy.optimize import brentq

    from wrinkle.continuation import engine

    monkeypatch.setattr(engine, "KEEP_FACTORISATIONS", keep)
    base, d = _four_crossings()
    prob, alive, peak = _counting(base)
    gc.disable()
    try:
        br = continuation(prob, np.zeros(4), 0.0, Params(ds=0.3, p_max=4.5, pin_tol=1e-12))
        left = len(alive)
    finally:
        gc.enable()
    roots = [brentq(lambda p, di=di: di - p - 0.3 * math.sin(3 * p), di - 1, di + 1) for di in d]
    assert [e.p for e in br.events] == pytest.approx(roots, rel=1e-10)
    assert left == 0
    assert peak[0] <= (8 if keep <= 3 else 12)  # measured 5, 7, 10
