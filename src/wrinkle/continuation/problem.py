"""The problem interface of the continuation engine (after BifurcationKit's split of problem
and algorithm): ``R(u, p) = 0`` with Jacobian ``J = dR/du`` (dense or scipy sparse,
symmetric for the inertia to mean stability) and ``dR/dp``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


class SolveError(RuntimeError):
    """A Jacobian the problem cannot factorise, or a state it cannot evaluate (the engine
    rejects the step). A problem's adapter raises it for its own failures (the FE model's:
    :mod:`wrinkle.path.bilayer`)."""


@dataclass(frozen=True)
class Stop:
    """A stop criterion met (what :meth:`Problem.check` returns to stop): its ``kind``, which
    the caller tests (e.g. ``"crease"``), and the ``message`` the branch's ``stop`` gives."""

    kind: str
    message: str


class Problem:
    """Subclass and implement :meth:`residual` and :meth:`jacobian`; :meth:`dp` defaults to a
    central difference, :meth:`factorise` to the dense symmetric eigen-decomposition (a
    problem with a sparse Jacobian supplies its own ``L D L^T`` with inertia)."""

    dp_step = 1e-7
    #: diagonal weights of the arclength metric ``<a, b> = sum_i w_i a_i b_i`` (None: 1)
    weights = None
    #: optional hook: ``mirror(u)``, the state's image under the problem's reflection symmetry
    #: (None: no symmetry; :func:`~wrinkle.continuation.engine.same_state` then compares
    #: states directly only); a problem with a symmetry defines it as a method
    mirror = None

    def inner(self, a, b):
        """The arclength inner product of two displacement-like vectors."""
        w = self.weights
        return float(a @ b) if w is None else float((w * a) @ b)

    def residual(self, u, p):  # pragma: no cover - interface
        raise NotImplementedError

    def jacobian(self, u, p):  # pragma: no cover - interface
        raise NotImplementedError

    def dp(self, u, p):
        h = self.dp_step * max(1.0, abs(p))
        return (self.residual(u, p + h) - self.residual(u, p - h)) / (2 * h)

    def residual_floor(self, u, p):
        """The rounding level of ``|R(u, p)|``: the corrector never asks for less (0: none
        known; the tolerance alone decides)."""
        return 0.0

    def residual_bound(self, u, p):
        """A worst-case bound on the rounding of ``|R(u, p)|`` (None: none known), above
        :meth:`residual_floor`: the corrector accepts a residual below it only once Newton has
        stalled there (an estimate of the level, the floor, may be too low; the bound, too
        high to stop at unconditionally)."""
        return None

    def check(self, u, p):
        """Hook for stop criteria (e.g. element inversion): a :class:`Stop` (or a message) to
        stop, None to go on."""
        return None

    def factorise(self, J) -> Factorised:
        """``J`` factorised with its inertia (:class:`Factorised`); raise :class:`SolveError`
        where that fails."""
        return factorise(J)


@dataclass
class Factorised:
    """A factorised Jacobian: ``solve(b)``, the number of negative eigenvalues."""

    solve: object
    negative: int
    singular: bool = False
    null_space: object = None  # k -> (n, k) approximate null vectors

    def nulls(self, k, n, seed=1):
        """``k`` orthonormal vectors spanning the near-null space (inverse iteration)."""
        if self.null_space is not None:
            return self.null_space(k)
        rng = np.random.default_rng(seed)
        X = rng.standard_normal((n, k))
        for _ in range(6):
            X = np.column_stack([self.solve(X[:, j]) for j in range(k)])
            X, _ = np.linalg.qr(X)
        return X


def factorise(J) -> Factorised:
    """A dense symmetric ``J`` by its eigen-decomposition (inertia, near-null vectors, a
    pseudo-inverse at an exactly singular point)."""
    if sp.issparse(J):
        raise SolveError(
            "a sparse Jacobian needs the problem's own factorise() (an L D L^T with inertia)"
        )
    J = np.asarray(J, float)
    w, V = np.linalg.eigh(0.5 * (J + J.T))
    neg = int(np.sum(w < 0))
    order = np.argsort(np.abs(w))

    def null_space(k):
        return V[:, order[:k]]

    singular = bool(np.min(np.abs(w)) <= 1e-14 * max(1.0, np.max(np.abs(w))))
    if singular:  # exactly at a singular point: pseudo-inverse (callers check the flag)
        big = np.abs(w) > 1e-14 * max(1.0, np.max(np.abs(w)))
        winv = np.divide(1.0, w, out=np.zeros_like(w), where=big)
        return Factorised(
            solve=lambda b: V @ (winv * (V.T @ b)),
            negative=neg,
            singular=True,
            null_space=null_space,
        )
    return Factorised(solve=lambda b: np.linalg.solve(J, b), negative=neg, null_space=null_space)


class FunctionProblem(Problem):
    """A problem from plain functions ``R(u, p)``, ``J(u, p)`` and optionally ``Rp(u, p)``."""

    def __init__(self, R, J, Rp=None):
        self._R, self._J, self._Rp = R, J, Rp

    def residual(self, u, p):
        return np.asarray(self._R(u, p), float)

    def jacobian(self, u, p):
        return self._J(u, p)

    def dp(self, u, p):
        return super().dp(u, p) if self._Rp is None else np.asarray(self._Rp(u, p), float)
