r"""Deflated Newton: further solutions of ``R(u, p) = 0`` at fixed ``p`` from one initial guess.

After Farrell, Birkisson & Funke (SIAM J. Sci. Comput. 37, 2015), the method of ``defcon``:
known solutions ``u_k`` are made repellent by Newton's method on the deflated residual

    G(u) = M(u) R(u),    M(u) = prod_k (d_k(u)^-q + sigma),

``d_k(u) = min_S |u - S u_k|`` in the arclength metric (:meth:`Problem.inner`) over the
symmetry images ``S u_k`` of each known solution (the identity, the mirror map, the
half-period shift, ...: symmetric copies count as known). ``G`` has the roots of ``R`` except
the known ones (``M -> inf`` there, faster than ``R -> 0`` for ``q >= 1``), and ``sigma > 0``
keeps ``G ~ sigma^n R`` far from them, so that Newton does not converge to infinity. The
shift sets the range of the repulsion: ``sigma`` about ``d^-q`` at the typical distance
between solutions (a larger one leaves solutions unfound: the closed-form tests).

Newton's step on ``G`` needs ``J_G = M (J + R g^T)`` with ``g = grad log M``; by the
Sherman-Morrison formula on the one factorisation of ``J`` per iteration (no dense matrix),
with ``a = J^-1 R``,

    delta = -(J + R g^T)^-1 R = -a / (1 + g.a),

the undeflated Newton step scaled by ``1 / (1 + g.a)``, and (metric weights ``W``)

    g = sum_k -q d_k^(-q-2) W (u - S u_k) / (d_k^-q + sigma).

Safeguards: a step is limited to ``max_step`` (arclength metric) and halved until the new
state is one the problem can evaluate (a finite residual that ``Problem.check`` accepts: no
inverted element); no monotone line search on ``|G|`` (it blocks the escape from a deflated
root: the closed-form tests then miss roots); the iteration stops, converged,
when ``|R|`` (the undeflated residual: ``G`` also vanishes at infinity) meets the corrector's
stop (:func:`~wrinkle.continuation.engine.stop_tolerances`: the tolerance floored at the
problem's rounding level) away from the known solutions (within ``1e-6 |u|`` of one: a
failure), and fails when it leaves ``max_norm``, moves more than ``max_distance`` from its
guess, or the budget is spent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wrinkle.continuation.engine import stop_tolerances
from wrinkle.continuation.problem import Problem, SolveError


@dataclass
class Deflation:
    """The deflation operator of the known solutions ``known`` (see the module docstring):
    ``power`` is ``q``, ``shift`` is ``sigma``, ``images(u)`` the symmetric copies of a
    known solution (its own first; default: itself only)."""

    problem: Problem
    known: list = field(default_factory=list)
    power: float = 2.0
    shift: float = 1.0
    images: object = None

    def add(self, u):
        self.known.append(np.array(u, float))

    def _copies(self, v):
        return [v] if self.images is None else list(self.images(v))

    def _nearest(self, u):
        """Per known solution: ``(d_k, u - S u_k)`` of its nearest symmetric copy."""
        out = []
        for v in self.known:
            best = None
            for c in self._copies(v):
                e = u - c
                d = math.sqrt(max(self.problem.inner(e, e), 0.0))
                if best is None or d < best[0]:
                    best = (d, e)
            out.append(best)
        return out

    def distance(self, u) -> float:
        """The metric distance of ``u`` to the nearest known solution or copy (inf if none)."""
        return min((d for d, _ in self._nearest(u)), default=math.inf)

    def factor(self, u) -> float:
        """``M(u)``."""
        m = 1.0
        for d, _ in self._nearest(u):
            m *= (d**-self.power if d > 0 else math.inf) + self.shift
        return m

    def log_gradient(self, u) -> np.ndarray:
        """``g = grad log M(u)`` (Euclidean gradient; the metric weights inside)."""
        q, s = self.power, self.shift
        w = self.problem.weights
        g = np.zeros_like(u, dtype=float)
        for d, e in self._nearest(u):
            if d == 0:
                raise SolveError("deflated Newton at a known solution (M is infinite there)")
            we = e if w is None else w * e
            g -= q * d ** (-q - 2) / (d**-q + s) * we
        return g


@dataclass
class DeflatedResult:
    u: np.ndarray | None  # the solution, or None
    converged: bool
    iterations: int
    factorisations: int
    reason: str  # why it stopped
    residual: float = math.nan  # |R| at the last iterate
    distance: float = math.nan  # metric distance to the nearest known solution


def deflated_newton(
    problem: Problem,
    u0,
    p: float,
    deflation: Deflation,
    tol: float = 1e-10,
    maxit: int = 60,
    max_step: float = math.inf,
    max_norm: float = math.inf,
    max_distance: float = math.inf,
) -> DeflatedResult:
    """Newton on the deflated residual at fixed ``p`` from ``u0`` (module docstring): one
    factorisation of ``J`` and one solve per iteration. ``tol``: ``|R|`` relative to
    ``max(1, |R_p|)`` at ``u0`` (as the corrector's), floored at the problem's rounding level."""
    u0 = np.asarray(u0, float)
    u = u0.copy()
    floor = None
    scale = max(1.0, float(np.linalg.norm(problem.dp(u, p))))
    n_fact = 0
    nr = prev = math.nan
    for it in range(maxit + 1):
        try:
            R = problem.residual(u, p)
        except SolveError as exc:
            return DeflatedResult(None, False, it, n_fact, f"cannot evaluate: {exc}", nr)
        nr = float(np.linalg.norm(R))
        if not math.isfinite(nr):
            return DeflatedResult(None, False, it, n_fact, "non-finite residual", nr)
        r_tol, _, floor = stop_tolerances(problem, u, p, tol * scale, nr, floor, nr > 0.5 * prev)
        prev = nr
        if nr <= r_tol:
            dist = deflation.distance(u)
            if dist <= 1e-6 * max(1.0, math.sqrt(max(problem.inner(u, u), 0.0))):
                return DeflatedResult(None, False, it, n_fact, "a known solution", nr, dist)
            return DeflatedResult(u, True, it, n_fact, "converged", nr, dist)
        if it == maxit:
            break
        try:
            fac = problem.factorise(problem.jacobian(u, p))
        except SolveError as exc:
            return DeflatedResult(None, False, it, n_fact, f"cannot factorise: {exc}", nr)
        n_fact += 1
        a = fac.solve(R)
        den = 1.0 + float(deflation.log_gradient(u) @ a) if deflation.known else 1.0
        if den == 0 or not math.isfinite(den):
            return DeflatedResult(None, False, it, n_fact, "singular deflated Jacobian", nr)
        step = -a / den
        size = math.sqrt(max(problem.inner(step, step), 0.0))
        lam = min(1.0, max_step / size) if size > 0 else 1.0
        for _ in range(24):  # halve until the problem can evaluate the new state
            trial = u + lam * step
            if _evaluable(problem, trial, p):
                break
            lam *= 0.5
        else:
            return DeflatedResult(None, False, it, n_fact, "no evaluable step", nr)
        u = trial
        if math.sqrt(max(problem.inner(u, u), 0.0)) > max_norm:
            return DeflatedResult(None, False, it + 1, n_fact, "left max_norm", nr)
        e = u - u0
        if math.sqrt(max(problem.inner(e, e), 0.0)) > max_distance:
            return DeflatedResult(None, False, it + 1, n_fact, "left max_distance", nr)
    return DeflatedResult(None, False, maxit, n_fact, "iteration budget", nr)


def _evaluable(problem, u, p):
    """A finite residual at ``u`` that ``Problem.check`` accepts (e.g. no inverted element)."""
    try:
        return bool(np.all(np.isfinite(problem.residual(u, p)))) and not problem.check(u, p)
    except SolveError:
        return False


def all_solutions(problem: Problem, guesses, p: float, deflation: Deflation, max_new=20, **kw):
    """Every solution deflated Newton finds from ``guesses`` at ``p``: from each guess in
    turn, search, deflate what it found, search again from the same guess, until a search
    fails (or ``max_new`` solutions are new). Returns ``[DeflatedResult]`` of the new ones,
    in the order found; ``deflation`` ends up holding them too."""
    found = []
    for g in guesses:
        while len(found) < max_new:
            res = deflated_newton(problem, g, p, deflation, **kw)
            if not res.converged:
                break
            found.append(res)
            deflation.add(res.u)
    return found


@dataclass
class DeflatedState:
    """One solution of deflated continuation at ``p``: its inertia (``negative`` eigenvalues
    of ``J``; 0: stable), the branch it belongs to and how it was found there: ``"start"``,
    ``"continued"`` from the branch's state at the previous ``p``, or ``"deflation"`` (a new
    branch, found by a deflated search)."""

    p: float
    u: np.ndarray
    negative: int
    branch: int
    method: str
    residual: float
    dudp: np.ndarray | None = None  # the branch's slope -J^-1 dR/dp (None where singular)


@dataclass
class DeflatedContinuation:
    """Every state found, per parameter value (``steps[i]`` at ``p_values[i]``), and per
    branch (``branches[id]``: its states in order of ``p``)."""

    p_values: list
    steps: list
    factorisations: int = 0
    searches: int = 0
    ends: dict = field(default_factory=dict)  # branch -> (p, why its continuation failed)

    @property
    def branches(self) -> dict:
        out = {}
        for states in self.steps:
            for s in states:
                out.setdefault(s.branch, []).append(s)
        return out

    def stable_stretches(self) -> dict:
        """Per branch: ``(p_first, p_last)`` of its stable states, on the grid of ``p`` (the
        ends to within one grid step; a branch with none is left out)."""
        out = {}
        for b, states in self.branches.items():
            ps = [s.p for s in states if s.negative == 0]
            if ps:
                out[b] = (min(ps), max(ps))
        return out


def deflated_continuation(
    problem: Problem,
    p_values,
    starts,
    *,
    images=None,
    power: float = 2.0,
    shift: float = 1.0,
    guesses=None,
    max_new: int = 10,
    **newton,
) -> DeflatedContinuation:
    """Deflated continuation (Farrell, Beentjes & Birkisson 2016; ``defcon``) over the
    parameter values ``p_values``: every branch is followed from one value to the next by a
    Newton solve deflated of the solutions already found at the new value (so that two
    branches cannot land on one solution), then deflated searches from each previous state
    (and from ``guesses(p, states)``, e.g. perturbations along soft eigenvectors) look for
    new solutions at the new value: each one starts a new branch. ``starts``: initial
    guesses at ``p_values[0]``. ``images``: the symmetric copies of a state (its own first),
    which count as the same solution. Newton settings (``tol``, ``maxit``, ``max_step``,
    ``max_norm``) as :func:`deflated_newton`. A branch is continued from the tangent
    predictor ``u + dp du/dp`` (``du/dp = -J^-1 dR/dp`` from the factorisation that gives its
    inertia; the predictor's step capped at ``max_step``), else from its state at the
    previous value; one that no Newton solve continues ends (at a fold, or where it leaves
    the evaluable states).

    Cost: per value of ``p`` one deflated Newton per branch plus one search per previous
    state, each an iteration of one factorisation; the inertia of every state one more."""
    out = DeflatedContinuation(list(map(float, p_values)), [])
    next_id = 0
    prev: list[DeflatedState] = []

    cap = newton.get("max_step", math.inf)

    def inertia_and_slope(u, p):
        out.factorisations += 1
        fac = problem.factorise(problem.jacobian(u, p))
        dudp = None if fac.singular else -fac.solve(problem.dp(u, p))
        if dudp is not None and not np.all(np.isfinite(dudp)):
            dudp = None
        return fac.negative, dudp

    def predict(s, p):
        if s.dudp is None:
            return s.u
        step = (p - s.p) * s.dudp
        size = math.sqrt(max(problem.inner(step, step), 0.0))
        return s.u + (step if size <= cap else step * (cap / size))

    for i, p in enumerate(out.p_values):
        defl = Deflation(problem, power=power, shift=shift, images=images)
        states: list[DeflatedState] = []

        def keep(res, branch, method, p=p, defl=defl, states=states):
            defl.add(res.u)
            neg, dudp = inertia_and_slope(res.u, p)
            states.append(DeflatedState(p, res.u, neg, branch, method, res.residual, dudp))

        if i == 0:
            for u0 in starts:
                res = deflated_newton(problem, np.asarray(u0, float), p, defl, **newton)
                out.factorisations += res.factorisations
                if res.converged:
                    keep(res, next_id, "start")
                    next_id += 1
        else:
            for s in prev:  # continue every branch, deflating what is already found here
                guess = predict(s, p)
                res = deflated_newton(problem, guess, p, defl, **newton)
                out.factorisations += res.factorisations
                if not res.converged and guess is not s.u:  # (past a fold the slope misleads)
                    res = deflated_newton(problem, s.u, p, defl, **newton)
                    out.factorisations += res.factorisations
                if res.converged:
                    keep(res, s.branch, "continued")
                else:
                    out.ends[s.branch] = (p, res.reason)
        seeds = [s.u for s in (prev if i else states)]
        if guesses is not None:
            seeds += list(guesses(p, prev if i else states))
        for g in seeds:  # deflated searches for new branches
            for _ in range(max_new):
                if defl.known and defl.distance(g) == 0.0:
                    break  # the guess is a known solution: M is infinite there
                out.searches += 1
                res = deflated_newton(problem, g, p, defl, **newton)
                out.factorisations += res.factorisations
                if not res.converged:
                    break
                keep(res, next_id, "deflation")
                next_id += 1
        out.steps.append(states)
        prev = states
    return out


def soft_mode_guesses(problem: Problem, amplitude: float, modes: int = 1):
    """``guesses`` for :func:`deflated_continuation`: each state moved by ``+- amplitude``
    (arclength metric) along its ``modes`` softest eigenvectors (the factorisation's
    near-null space by inverse iteration). A deflated search from a symmetric state stays in
    its symmetry class; these seeds leave it along the modes that lose stability first."""

    def guesses(p, states):
        out = []
        for s in states:
            fac = problem.factorise(problem.jacobian(s.u, p))
            V = np.asarray(fac.nulls(modes, len(s.u)))
            for j in range(V.shape[1]):
                v = V[:, j]
                v = v / math.sqrt(max(problem.inner(v, v), 1e-300))
                out += [s.u + amplitude * v, s.u - amplitude * v]
        return out

    return guesses
