"""Deflated Newton (``wrinkle.continuation.deflation``) on closed forms."""

import math

import numpy as np
import pytest

from wrinkle.continuation.deflation import (
    Deflation,
    all_solutions,
    deflated_continuation,
    deflated_newton,
    soft_mode_guesses,
)
from wrinkle.continuation.problem import FunctionProblem


def _quadrics(weights=None):
    """``R = (x^2 - 1, y^2 - 4, z - x y / 2)``, the four roots ``(+-1, +-2, x y / 2)`` (the
    deflated step needs solves with ``J`` only, not its symmetry)."""

    def R(u, p):
        x, y, z = u
        return np.array([x * x - 1.0, y * y - 4.0, z - 0.5 * x * y]) * (1.0 + 0 * p)

    def J(u, p):
        x, y, _ = u
        return np.array([[2 * x, 0, 0], [0, 2 * y, 0], [-0.5 * y, -0.5 * x, 1.0]])

    prob = FunctionProblem(R, J, lambda u, p: np.zeros(3))
    prob.weights = weights
    return prob


def _roots():
    return {(sx, sy, sx * sy // 2) for sx in (-1, 1) for sy in (-2, 2)}


def _key(u):
    return tuple(int(round(v)) for v in u)


@pytest.mark.parametrize("weights", [None, np.array([0.5, 2.0, 1.0])])
def test_all_four_roots_from_one_guess(weights):
    prob = _quadrics(weights)
    # shift ~ d^-2 at the roots' distances (2-4): sigma = 1 would leave one root unfound
    dfl = Deflation(prob, shift=0.1)
    found = all_solutions(prob, [np.array([0.3, 0.7, 0.0])], 0.0, dfl)
    assert {_key(r.u) for r in found} == {(x, y, z) for x, y, z in _roots()}
    for r in found:
        assert np.linalg.norm(prob.residual(r.u, 0.0)) <= 1e-10
        assert r.iterations == r.factorisations  # one factorisation per iteration
    # with all four deflated, the next search fails (no root left)
    dfl = Deflation(prob, known=[r.u for r in found], shift=0.1)
    assert not deflated_newton(prob, np.array([0.3, 0.7, 0.0]), 0.0, dfl).converged


def test_deflating_a_root_leaves_the_others_convergence_unchanged():
    """From a guess near (1, 2, 1): the same root, to rounding, and about the same number of
    iterations, with a far root deflated as without."""
    prob = _quadrics()
    g = np.array([1.2, 1.7, 0.8])
    plain = deflated_newton(prob, g, 0.0, Deflation(prob))
    far = deflated_newton(prob, g, 0.0, Deflation(prob, known=[np.array([-1.0, -2.0, 1.0])]))
    assert plain.converged and far.converged
    assert np.allclose(far.u, plain.u, atol=1e-12) and _key(far.u) == (1, 2, 1)
    assert abs(far.iterations - plain.iterations) <= 1


def test_the_step_is_newtons_on_the_deflated_residual():
    """Sherman-Morrison against the dense Newton step on ``G = M R`` with ``J_G`` by central
    differences (weighted metric, two known solutions, one with a mirror copy)."""
    prob = _quadrics(np.array([0.5, 2.0, 1.0]))
    dfl = Deflation(
        prob,
        known=[np.array([1.0, 2.0, 1.0]), np.array([-1.0, 2.0, -1.0])],
        images=lambda v: [v, v * np.array([1.0, -1.0, -1.0])],
    )
    u = np.array([0.4, -0.9, 0.3])

    def G(v):
        return dfl.factor(v) * prob.residual(v, 0.0)

    h = 1e-6
    JG = np.column_stack([(G(u + h * e) - G(u - h * e)) / (2 * h) for e in np.eye(3)])
    dense = -np.linalg.solve(JG, G(u))
    a = np.linalg.solve(prob.jacobian(u, 0.0), prob.residual(u, 0.0))
    sm = -a / (1.0 + dfl.log_gradient(u) @ a)
    assert np.allclose(sm, dense, rtol=1e-6, atol=1e-9)


def test_symmetric_copies_count_as_known():
    """``R = x^3 - x`` (roots -1, 0, 1) with the mirror ``x -> -x``: deflating 1 deflates -1
    too, so from one guess only 0 is new; without the copies -1 is found."""
    prob = FunctionProblem(
        lambda u, p: u**3 - u, lambda u, p: np.diag(3 * u**2 - 1), lambda u, p: 0 * u
    )
    g = [np.array([0.6])]
    mirrored = Deflation(prob, known=[np.array([1.0])], images=lambda v: [v, -v])
    assert [round(float(r.u[0]), 12) for r in all_solutions(prob, g, 0.0, mirrored)] == [0.0]
    plain = Deflation(prob, known=[np.array([1.0])])
    assert sorted(round(float(r.u[0]), 12) for r in all_solutions(prob, g, 0.0, plain)) == [
        -1.0,
        0.0,
    ]


def test_a_search_that_would_return_to_a_known_root_fails():
    prob = _quadrics()
    root = np.array([1.0, 2.0, 1.0])
    res = deflated_newton(prob, root + 1e-9, 0.0, Deflation(prob, known=[root]), maxit=3)
    assert not res.converged and res.u is None
    assert math.isfinite(res.residual)


def _isola():
    """``R = (u - p) ((u - 3)^2 + (p - 1)^2 - 1/4)``: the line ``u = p`` (stable) and,
    disconnected from it, the circle ``u = 3 +- sqrt(1/4 - (p - 1)^2)`` for ``|p - 1| <=
    1/2``, its upper half stable (``dR/du > 0``), its lower half unstable."""

    def R(u, p):
        return [(u[0] - p) * ((u[0] - 3) ** 2 + (p - 1) ** 2 - 0.25)]

    def J(u, p):
        x = u[0]
        return np.array([[((x - 3) ** 2 + (p - 1) ** 2 - 0.25) + (x - p) * 2 * (x - 3)]])

    return FunctionProblem(R, J)


@pytest.mark.parametrize("shift", [1.0, 0.1])
def test_deflated_continuation_finds_the_disconnected_branch(shift):
    """From the line alone: the isola's two halves found by deflated searches from the
    line's states, each continued over its whole range, with the right inertia; the stable
    half's stretch is (0.5, 1.5) to within one step of the grid."""
    prob = _isola()
    ps = np.linspace(0.0, 2.0, 41)
    out = deflated_continuation(prob, ps, [np.array([0.3])], shift=shift, max_norm=50.0)
    branches = out.branches
    assert len(branches) == 3
    line = branches[0]
    assert [s.method for s in line] == ["start"] + ["continued"] * 40
    assert all(abs(s.u[0] - s.p) <= 1e-9 and s.negative == 0 for s in line)
    halves = [b for b in branches.values() if b is not line]
    assert {b[0].method for b in halves} == {"deflation"}
    for b in halves:
        assert all(s.method == "continued" for s in b[1:])
        ps_b = [s.p for s in b]
        assert min(ps_b) <= 0.55 + 1e-12 and max(ps_b) >= 1.45 - 1e-12  # the whole isola
        assert np.allclose(np.diff(ps_b), 0.05)  # found once, then continued every step
        for s in b:
            r = math.sqrt(max(0.25 - (s.p - 1) ** 2, 0.0))
            upper = s.u[0] >= 3.0
            if r > 0.05:  # away from the folds (double roots: Newton converges linearly)
                assert s.u[0] == pytest.approx(3.0 + (r if upper else -r), abs=1e-9)
                assert s.negative == (0 if upper else 1)
            else:
                assert s.u[0] == pytest.approx(3.0 + (r if upper else -r), abs=1e-4)
    stretches = out.stable_stretches()
    (upper,) = [b for b in halves if b[len(b) // 2].u[0] > 3.0]
    lo, hi = stretches[upper[0].branch]
    assert 0.5 - 1e-12 <= lo <= 0.55 + 1e-12 and 1.45 - 1e-12 <= hi <= 1.5 + 1e-12


def _pitchfork():
    """``E = (1 - p) x^2 / 2 + y^2 + x^2 y / 2 + x^4 / 4``: the trivial state and, for
    ``p > 1``, the buckled pair ``x = +-sqrt((p - 1) / 0.75)``, ``y = -x^2 / 4``,
    mirror images under ``x -> -x``."""

    def R(u, p):
        x, y = u
        return [(1 - p) * x + x * y + x**3, 2.0 * y + 0.5 * x * x]

    def J(u, p):
        x, y = u
        return np.array([[1 - p + y + 3 * x * x, x], [x, 2.0]])

    return FunctionProblem(R, J)


@pytest.mark.parametrize(("images", "n_buckled"), [(None, 2), ("mirror", 1)])
def test_mirror_copies_count_as_one_state(images, n_buckled):
    prob = _pitchfork()

    def mirror(u):
        return [u, np.array([-u[0], u[1]])]

    out = deflated_continuation(
        prob,
        np.linspace(0.8, 1.6, 17),
        [np.array([0.01, 0.0])],
        images=mirror if images else None,
        guesses=soft_mode_guesses(prob, 0.2),  # the trivial state cannot break the symmetry
        shift=0.1,
        max_norm=20.0,
    )
    branches = list(out.branches.values())
    buckled = [b for b in branches if abs(b[-1].u[0]) > 1e-6]
    assert len(branches) == 1 + n_buckled and len(buckled) == n_buckled
    for b in buckled:
        assert b[0].method == "deflation" and b[0].p > 1.0
        for s in b:
            x, y = s.u
            assert s.p == pytest.approx(1 + 0.75 * x * x, abs=1e-9)  # slope 1 - 1/4
            assert y == pytest.approx(-x * x / 4, abs=1e-9)
            assert s.negative == 0  # supercritical: the buckled states are stable
    trivial = branches[0]
    assert all(s.negative == (1 if s.p > 1 + 1e-9 else 0) for s in trivial)


def test_a_search_that_leaves_max_distance_stops_there():
    """From (0.3, 0.7, 0) the undeflated Newton ends on (1, 2, 1), 1.8 away, its first iterate
    (1.82, 3.21, ...) overshooting beyond 3: a search allowed only 0.5 (or 3) from its guess
    stops there with "left max_distance" and no state; allowed 10, it converges."""
    prob = _quadrics()
    guess = np.array([0.3, 0.7, 0.0])
    free = deflated_newton(prob, guess, 0.0, Deflation(prob))
    assert free.converged and _key(free.u) == (1, 2, 1)
    near = deflated_newton(prob, guess, 0.0, Deflation(prob), max_distance=0.5)
    assert not near.converged and near.reason == "left max_distance" and near.u is None
    assert not deflated_newton(prob, guess, 0.0, Deflation(prob), max_distance=3.0).converged
    assert deflated_newton(prob, guess, 0.0, Deflation(prob), max_distance=10.0).converged
