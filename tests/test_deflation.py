"""Deflated Newton (``wrinkle.continuation.deflation``) on closed forms."""

import math

import numpy as np
import pytest

from wrinkle.continuation.deflation import Deflation, all_solutions, deflated_newton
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
