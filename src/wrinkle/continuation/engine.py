r"""Pseudo-arclength continuation with inertia-based detection, pinpointing and switching.

Step: predictor ``(u, p) + ds t``; corrector Newton on ``R(u, p) = 0`` and the arclength
condition ``t_u.(u - u_pred) + t_p (p - p_pred) = 0``, solved by block elimination with one
factorisation of ``J`` per iteration (two solves: ``J a = -R``, ``J b = R_p``). The step
length adapts to the predictor error (corrector displacement / step, aiming at
``corrector_ratio``), the Newton count and the angle between consecutive tangents; failed
steps, and steps whose corrector lands farther than ``max_corrector_ratio * ds`` from the
predictor (a jump onto another branch), are halved and retried.

Events: the number of negative eigenvalues of ``J`` (inertia of the symmetric factorisation)
is recorded at every accepted point, so several eigenvalues crossing in one step are not
missed. A change is a *limit point* if ``dp/ds`` changes sign, else a *bifurcation point*.
Pinpointing: Brent's method along the step on the smallest-magnitude
eigenvalue, signed by the inertia (see :func:`pinpoint`), to ``|dl| |dp/ds| <= pin_tol |p| /
10``. Branch switching predicts along the null vector ``phi`` (orthogonal to the old tangent)
and corrects with the constraint ``phi.(u - u*) = eps``; at a double or near-double point
the candidates ``phi1, phi2, (phi1 +- phi2)/sqrt 2`` (both signs) are tried and duplicates
(same point up to the sign of the amplitude) are dropped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from wrinkle.continuation.problem import Problem, SolveError, Stop

EPS = float(np.finfo(float).eps)  # the engine depends on numpy and scipy only


#: why a branch ended at the end of its parameter span (not its step budget or a failure)
PARAMETER_LIMIT = "parameter limit"


@dataclass
class Params:
    """Continuation settings (defaults suit O(1)-scaled problems)."""

    ds: float = 0.02  # initial step
    ds_min: float = 1e-7
    ds_max: float = 0.2
    newton_tol: float = 1e-10  # |R| relative to max(1, |R_p|), floored at the problem's
    # rounding level (Problem.residual_floor): the corrector's stop is reachable on any machine
    newton_maxit: int = 12
    max_refactorisations: int = 4  # more fresh factorisations in a corrector shrink the step
    corrector_ratio: float = 0.05  # target |corrector displacement| / ds (step-size control)
    max_corrector_ratio: float = 0.5  # above it the step is rejected (a jump to another branch)
    max_angle: float = 0.3  # rad between consecutive tangents
    max_steps: int = 400
    p_min: float = -np.inf
    p_max: float = np.inf
    pin_tol: float = 1e-10  # relative |dp| of pinpointed events
    detect: bool = True
    stop_at_instability: bool = False  # end the branch once a stable branch turns unstable
    stop_at_bifurcation: bool = False  # end the branch at its first bifurcation point that
    # adds a negative eigenvalue (where the count drops the branch restabilises: recorded only)
    chord_update: str = "broyden"  # "broyden": the previous point's factorisation with
    # Broyden's rank-one updates (one solve per iteration); "none": plain chord iterations
    broyden_maxit: int = 14  # quasi-Newton iterations before full Newton takes over
    broyden_growth: float = 10.0  # full Newton once |R| exceeds this times its best value
    # (Broyden's iterates are not monotone; the best one is where full Newton starts)

    def __post_init__(self):
        if self.chord_update not in ("broyden", "none"):
            raise ValueError(f"chord_update must be 'broyden' or 'none', not {self.chord_update!r}")


@dataclass
class Point:
    u: np.ndarray
    p: float
    negative: int  # negative eigenvalues of J
    tangent: np.ndarray = field(repr=False)
    rp: np.ndarray | None = field(repr=False, default=None)  # dR/dp at the point

    @property
    def stable(self):
        return self.negative == 0


@dataclass
class Event:
    kind: str  # "bifurcation" | "limit"
    p: float
    u: np.ndarray = field(repr=False)
    negative_before: int
    negative_after: int
    null_vectors: list = field(repr=False, default_factory=list)
    index: int = 0  # accepted-point index after which it lies
    old_tangent: np.ndarray | None = field(repr=False, default=None)

    @property
    def destabilising(self) -> bool:
        """Stability lost here: no negative eigenvalue before the event, some after."""
        return self.negative_before == 0 and self.negative_after > 0


@dataclass
class Branch:
    points: list
    events: list
    stop: str  # why the continuation ended
    stop_kind: str = ""  # the kind of a problem's stop criterion that ended it (Stop.kind)

    @property
    def p(self):
        return np.array([pt.p for pt in self.points])


def _norm(problem, u, p):
    return math.sqrt(problem.inner(u, u) + p * p)


def _near(problem, u, p, u_ref, p_ref, tol=1e-7):
    """``(u, p)`` within ``tol`` of ``(u_ref, p_ref)`` in the arclength metric and, relative
    to ``|u|``, in the Euclidean norm: a metric may not weigh every dof (a Bloch cell's weights
    are 0 on its X1-uniform functions), and a factorisation reused for a point must be of the
    same state in all of them."""
    du = u - u_ref
    return _norm(problem, du, p - p_ref) <= tol and float(np.linalg.norm(du)) <= tol * max(
        1.0, float(np.linalg.norm(u))
    )


def _tdot(problem, s, t):
    """Arclength inner product of two tangents ``(t_u, t_p)``."""
    return problem.inner(s[:-1], t[:-1]) + float(s[-1] * t[-1])


def tangent(problem: Problem, u, p, prev=None, fac=None, rp=None):
    """Unit tangent ``(t_u, t_p)`` of the branch at ``(u, p)``, oriented like ``prev``."""
    fac = fac or problem.factorise(problem.jacobian(u, p))
    b = fac.solve(problem.dp(u, p) if rp is None else rp)
    tu, tp = -b, 1.0
    n = _norm(problem, tu, tp)
    t = np.append(tu, tp) / n
    if prev is not None and _tdot(problem, t, prev) < 0:
        t = -t
    return t, fac


def correct(problem: Problem, u, p, t, prm: Params, anchor=None, fac0=None, rp0=None, reuse=True):
    """Corrector (see :func:`_correct`); a singular or failed factorisation (e.g. after an
    element inverted during the iteration) rejects the step instead of aborting."""
    try:
        return _correct(problem, u, p, t, prm, anchor, fac0, rp0, reuse)
    except (SolveError, FloatingPointError, np.linalg.LinAlgError):
        return None


def solve_at(problem: Problem, u, p, newton_maxit=25, newton_tol=Params.newton_tol):
    """Newton at fixed ``p`` from ``u`` (the corrector with the constraint ``dp = 0``):
    ``(u, p, iterations, factorisation, rp)`` as :func:`correct`, or None where it fails."""
    u = np.asarray(u, float)
    e_p = np.append(np.zeros(len(u)), 1.0)
    prm = Params(newton_maxit=newton_maxit, newton_tol=newton_tol)
    return correct(problem, u, p, e_p, prm)


def stop_tolerances(problem: Problem, u, p, r_tol, nr, floor=None, stalled=False):
    """The corrector's stop on ``|R|`` and on the arclength condition ``|N|``, neither below
    what the arithmetic resolves: ``|R| <= max(r_tol, 2 floor)`` with the problem's rounding
    level of ``R`` (asked for once ``|R|`` is within 1e4 of ``r_tol``, or once Newton has
    stalled, ``stalled``: its residual no longer halves, so that a tolerance far below the
    rounding level stops there instead of failing), and
    ``|N| <= max(1e-12, 16 eps (|u| + |p|))`` (the update ``u + a - dp b`` rounds each entry by
    ``eps |u|``). ``floor``: the rounding level if already known (one corrector's iterates
    lie within a fraction of a step of each other, so it asks once). A stalled Newton whose
    residual lies below the problem's worst-case bound of the rounding
    (:meth:`Problem.residual_bound`) has reached what the arithmetic resolves even where the
    floor estimate is lower: it stops there (``r_tol = |R|``). Returns ``(r_tol, n_tol,
    floor)``."""
    if r_tol < nr and (nr <= 1e4 * r_tol or stalled):
        if floor is None:
            floor = problem.residual_floor(u, p)
        r_tol = max(r_tol, 2.0 * floor)
        if stalled and nr > r_tol:
            bound = problem.residual_bound(u, p)
            if bound is not None and nr <= bound:
                r_tol = nr
    n_tol = max(1e-12, 16 * EPS * (math.sqrt(problem.inner(u, u)) + abs(p)))
    return r_tol, n_tol, floor


def _correct(problem: Problem, u, p, t, prm: Params, anchor=None, fac0=None, rp0=None, reuse=True):
    """Newton on ``R = 0`` and the arclength condition through ``anchor = (u_pred, p_pred)``
    with normal ``t``. Returns ``(u, p, iterations, factorisation)`` or ``None``.

    With ``fac0`` and ``rp0`` (factorisation and ``dR/dp`` at the previous point) the first
    iterations reuse both, one residual and one solve each: quasi-Newton iterations on the
    bordered system ``F = (R, N)`` whose inverse Jacobian starts from ``H_0``, the block
    elimination on ``fac0`` (the chord), and takes Broyden's rank-one update
    ``H_{k+1} = (I + w_k s_k^T) H_k``, ``w_k = (s_k - H_k y_k) / <s_k, H_k y_k>`` after each
    step ``s_k`` (``prm.chord_update = "broyden"``; in Kelley's product form, with
    ``H_k y_k = H_k F_{k+1} + s_k``, an iteration applies ``H_0`` once); ``"none"``: plain
    chord iterations. Inner products in the arclength metric. A wrinkled branch changes its
    stiffness mostly along one soft mode between steps, where the plain chord contracts
    poorly and the rank-one updates learn the change. When the observed contraction predicts
    convergence at the next iterate, the tangent is assembled there first (for a problem
    that caches evaluations, such as the FE bilayer, that one assembly also gives the
    residual and ``dR/dp``), so a step costs one tangent assembly and one factorisation, at
    the converged point, where they also give the inertia and the tangent. If the
    quasi-Newton iterations stall (plain chord: contraction above 0.5, or 6 iterations;
    Broyden: a residual above ``prm.broyden_growth`` times the best one,
    ``prm.broyden_maxit`` iterations, an update with ``|<s_k, H_k y_k>| < 0.1 |s_k|^2``, or an
    iterate the problem cannot evaluate), full Newton takes over from the best iterate; if
    the converged point lies within ``1e-7`` (arclength metric, and relative to ``|u|`` in
    the Euclidean norm) of the last factorisation's point, that factorisation is returned
    (``reuse``) instead of a new one: its inertia and tangent are those of the converged
    point up to an eigenvalue crossing in that distance, which the next step's inertia would
    reveal.
    Returns ``(u, p, fresh factorisations made, factorisation, dR/dp or None)``."""
    up, pp = (u.copy(), p) if anchor is None else anchor
    tu, tp = t[:-1], t[-1]
    u, p = u.copy(), float(p)
    chord = fac0 is not None
    broyden = chord and prm.chord_update == "broyden"
    fac = fac0
    b0 = den0 = None
    if chord:
        rp0 = problem.dp(u, p) if rp0 is None else rp0
        b0 = fac0.solve(rp0)
        den0 = tp - problem.inner(tu, b0)
        if den0 == 0 or not np.isfinite(den0):
            return None
    floor = None  # the problem's rounding level of R, asked once
    memory = []  # Broyden's (s_j, w_j)
    s_last = None
    prev = np.inf
    n_fact = 0  # fresh factorisations in this corrector (the step-size control counts them)
    u_ref = p_ref = None  # where the last fresh factorisation was made
    best = None  # the quasi-Newton iterate with the smallest residual (u, p, R, N, |R|)
    restart = False  # a quasi-Newton iterate could not be evaluated: Newton from the best
    last = None  # the previous iterate (u, p, R, N)
    budget = prm.newton_maxit + (max(6, prm.broyden_maxit) if broyden else 6)
    for it in range(budget):
        if not chord:
            J = problem.jacobian(u, p)  # first: R and dR/dp may come with it
        R = problem.residual(u, p)
        if not np.all(np.isfinite(R)):  # e.g. an element inverted: reject, never factorise NaN
            if not (broyden and best is not None):
                return None
            u, p, R = best[0], best[1], best[2]  # (a quasi-Newton iterate: Newton from the best)
            restart = True
        Rp = rp0 if chord else problem.dp(u, p)
        N = problem.inner(tu, u - up) + float(tp * (p - pp))
        scale = max(1.0, float(np.linalg.norm(Rp)))
        nr = float(np.linalg.norm(R))
        stalled = not chord and nr > 0.5 * prev  # full Newton no longer contracting
        r_tol, n_tol, floor = stop_tolerances(
            problem, u, p, prm.newton_tol * scale, nr, floor, stalled
        )
        if nr <= r_tol and abs(N) <= n_tol:
            if reuse and u_ref is not None and _near(problem, u, p, u_ref, p_ref):
                return u, p, n_fact, fac, rp0 if chord else Rp
            return u, p, n_fact, problem.factorise(problem.jacobian(u, p)), None
        step = None
        to_newton = False
        if broyden:
            if best is None or nr < best[4]:
                best = (u, p, R, N, nr)
            if not restart and nr <= prm.broyden_growth * best[4] and it < prm.broyden_maxit:
                step = _broyden_step(problem, fac0, b0, den0, tu, R, N, memory, s_last)
            if step is None:  # stalled or degenerate: full Newton from the best iterate
                u, p, R, N, nr = best
                prev = nr
                to_newton = True
        elif chord and (nr > 0.5 * prev or it >= 6):
            # slow chord contraction: full Newton from here on, from the previous iterate if
            # the chord step made things worse
            if nr > prev and last is not None:
                u, p, R, N = last
                nr = prev
            to_newton = True
        if to_newton:
            chord = broyden = False
            J = problem.jacobian(u, p)
            Rp = problem.dp(u, p)
        rho = nr / prev if np.isfinite(prev) else 0.1
        prev = nr
        last = (u, p, R, N)
        if step is not None:
            s_last = step
            u = u + step[:-1]
            p = p + float(step[-1])
        else:
            if chord:
                b = b0
            else:
                fac = problem.factorise(J)
                b = fac.solve(Rp)
                rp0, u_ref, p_ref = Rp, u, p
                n_fact += 1
            a = fac.solve(-R)
            den = tp - problem.inner(tu, b)
            if den == 0 or not np.isfinite(den):
                return None
            dp = (-N - problem.inner(tu, a)) / den
            u = u + a - dp * b
            p = p + dp
        if not (np.all(np.isfinite(u)) and np.isfinite(p)):
            if step is None or best is None:
                return None
            u, p = best[0], best[1]
            restart = True
        if chord and nr * min(rho, 0.5) <= r_tol:
            try:  # predicted to converge here: assemble everything once
                problem.jacobian(u, p)
            except SolveError:
                pass  # (an inverted element at this iterate: the next iterations decide)
    return None


def _broyden_step(problem, fac0, b0, den0, tu, R, N, memory, s_last):
    """The next quasi-Newton step ``s_{k+1} = -H_{k+1} F_{k+1}`` (see :func:`_correct`),
    appending ``w_k`` to ``memory``; ``None`` where the update degenerates.

    ``H_0 F`` by block elimination: ``a = J_0^-1 R``, ``z_p = (N - <t_u, a>) / (t_p - <t_u,
    b_0>)``, ``z_u = a - z_p b_0`` with ``b_0 = J_0^-1 R_p``. Then ``z = H_k F_{k+1}`` through
    the stored factors, ``w_k = -z / (<s_k, z> + |s_k|^2)`` and ``s_{k+1} = -z |s_k|^2 /
    (<s_k, z> + |s_k|^2)``."""
    a = fac0.solve(R)
    zp = (N - problem.inner(tu, a)) / den0
    z = np.append(a - zp * b0, zp)
    for s_j, w_j in memory:
        z += w_j * _tdot(problem, s_j, z)
    if s_last is None:
        return -z
    ss = _tdot(problem, s_last, s_last)
    den = _tdot(problem, s_last, z) + ss
    if not (abs(den) > 0.1 * ss and np.isfinite(den)):  # |<s_k, H_k y_k>| small: the
        return None  # update would blow the step up (a negative one is a valid update)
    memory.append((s_last, -z / den))
    return -z * (ss / den)


def _step(problem, pt: Point, ds, prm, fac0=None):
    up = pt.u + ds * pt.tangent[:-1]
    pp = pt.p + ds * pt.tangent[-1]
    out = correct(problem, up, pp, pt.tangent, prm, anchor=(up, pp), fac0=fac0, rp0=pt.rp)
    if out is None:
        return None
    u, p, it, fac, rp = out
    rp = problem.dp(u, p) if rp is None else rp
    t, _ = tangent(problem, u, p, pt.tangent, fac, rp)
    return Point(u=u, p=p, negative=fac.negative, tangent=t, rp=rp), it, fac


def _at(problem, a: Point, l, prm):
    """Equilibrium at arclength ``l`` from ``a`` on the hyperplane through the predictor
    ``(u_a, p_a) + l t_a`` normal to ``t_a``, as ``(l, u, p, factorisation)``. Full
    Newton from the predictor: near a bifurcation point the factorisation of a neighbouring
    point is nearly singular (chord iterations on it amplify the null-vector component), and
    a neighbouring solution as the start carries its own error along the null vector."""
    up = a.u + l * a.tangent[:-1]
    pp = a.p + l * a.tangent[-1]
    out = correct(problem, up, pp, a.tangent, prm, anchor=(up, pp), reuse=False)
    if out is None:
        raise RuntimeError("corrector failed while pinpointing")
    u, p, _, fac, _ = out
    return l, u, p, fac


def _solved(problem, l, pt: Point, fac):
    """``pt`` (at arclength ``l`` on the step) as an ``_at`` tuple, factorised if needed."""
    return (
        l,
        pt.u,
        pt.p,
        fac if fac is not None else problem.factorise(problem.jacobian(pt.u, pt.p)),
    )


def pinpoint_all(problem, a: Point, b: Point, ds, prm: Params, until=None, facs=(None, None)):
    """Every inertia change between accepted points ``a`` and ``b`` (arclength ``ds``): a
    step that crossed several eigenvalues at different ``p`` gives one event per crossing,
    each with as many null vectors as eigenvalues cross there (up to the first event for
    which ``until(event)`` is true). ``facs``: the factorisations at ``a`` and ``b`` if known."""
    lo = _solved(problem, 0.0, a, facs[0])
    hi = _solved(problem, ds, b, facs[1])
    events, located = [], []
    while lo[3].negative != b.negative and len(events) < 50:
        deflate = np.linalg.qr(np.column_stack(located))[0] if located else None
        ev, lo = pinpoint(problem, a, b, prm, lo, hi, deflate)
        located.extend(ev.null_vectors)
        events.append(ev)
        if until is not None and until(ev):
            break
    return events


def _destabilising(e):
    return e.kind == "bifurcation" and e.negative_after > e.negative_before


def _ends(prm):
    def until(e):
        if prm.stop_at_instability and e.destabilising:
            return True
        return prm.stop_at_bifurcation and _destabilising(e)

    return until


def _smallest_eigenvalue(fac, c, iterations, deflate=None):
    """Signed eigenvalue of smallest magnitude and its vector by inverse iteration from
    unit ``c`` (``lambda ~ 1 / (c^T J^{-1} c)``), orthogonal to the orthonormal columns of
    ``deflate`` (eigenvectors of eigenvalues already located)."""
    lam = 0.0
    for _ in range(iterations):
        w = fac.solve(c)
        if deflate is not None:
            w -= deflate @ (deflate.T @ w)
        cw = float(c @ w)
        lam = 1.0 / cw if cw != 0.0 else 0.0
        c = w / np.linalg.norm(w)
    return lam, c


@dataclass(frozen=True)
class _Inertia:
    """A pinpointing iterate's factorisation reduced to its inertia (memory: a PARDISO
    factorisation of a p = 5 tangent at 60k dofs holds ~0.2 GB)."""

    negative: int
    singular: bool = False


#: pinpointing iterates that keep their factorisation: the nearest to the latest one
KEEP_FACTORISATIONS = 3


def _keep_nearest_factorisations(solved, l_latest):
    """Reduce the factorisations of all but the :data:`KEEP_FACTORISATIONS` iterates nearest
    to ``l_latest`` (Brent's latest estimate) to their inertia, in place; an event taken at a
    reduced one is solved again (:func:`_at`: full Newton from the same predictor, the same
    state to the corrector's tolerance)."""
    if len(solved) <= KEEP_FACTORISATIONS:
        return
    order = sorted(range(len(solved)), key=lambda j: abs(solved[j][0] - l_latest))
    for j in order[KEEP_FACTORISATIONS:]:
        fac = solved[j][3]
        if not isinstance(fac, _Inertia):
            solved[j] = (*solved[j][:3], _Inertia(fac.negative, bool(fac.singular)))


def pinpoint(problem, a: Point, b: Point, prm: Params, lo, hi, deflate=None):
    """Locate the first inertia change on the step from ``a`` to ``b`` between the solved
    points ``lo`` and ``hi`` (:func:`_at` tuples). Returns ``(event, after)``, ``after`` the
    solved point just beyond the event (where the search for the next one starts).

    Test function: ``f(l) = s(l) |lambda(l)|`` with ``s = +1`` where the inertia is that of
    ``lo``, ``-1`` elsewhere, and ``lambda`` the eigenvalue of ``J`` of smallest magnitude
    (inverse iteration on each iterate's factorisation, started from the previous iterate's
    vector, orthogonal to ``deflate``: the null vectors of events already located on this
    step). ``f`` changes sign only at the first crossing after ``lo`` and is linear there
    (also when several eigenvalues cross together). Brent's method on ``f`` keeps the
    bracket and stops at a width of ``pin_tol |p|`` (arclength scaled by ``|dp/ds|``).
    Eigenvalues that cross within ``1e-6 |p|`` beyond the located point belong to the same
    event (its null space has as many vectors); crossings further apart are separate events.
    An iterate costs one corrector and two solves."""
    n_lo = lo[3].negative
    scale = abs(a.tangent[-1]) + 1e-3  # |dp| per unit arclength (floored at a fold)
    c = np.random.default_rng(1).standard_normal(a.u.size)
    if deflate is not None:
        c -= deflate @ (deflate.T @ c)
    state = {"c": c / np.linalg.norm(c), "solved": []}

    def value(e, iterations=2):
        if e[3].singular:
            return 0.0
        lam, state["c"] = _smallest_eigenvalue(e[3], state["c"], iterations, deflate)
        return (1.0 if e[3].negative == n_lo else -1.0) * abs(lam)

    ends = {lo[0]: value(lo, 4), hi[0]: value(hi, 3)}

    def f(l):
        if l in ends:
            return ends[l]
        e = _at(problem, a, l, prm)
        state["solved"].append(e)
        _keep_nearest_factorisations(state["solved"], l)
        return value(e)

    tol = 0.1 * prm.pin_tol * max(1.0, abs(a.p)) / scale
    l_root = brentq(f, lo[0], hi[0], xtol=tol, rtol=4 * EPS, maxiter=100)
    best = min(state["solved"] or [hi], key=lambda e: abs(e[0] - l_root))
    if isinstance(best[3], _Inertia):  # solved again from the same predictor
        best = _at(problem, a, best[0], prm)
    l_star, u, p, fac = best
    dl = 1e-6 * max(1e-3, abs(p)) / scale
    # eigenvalues crossing up to dl beyond the located one belong to this event: its inertia
    # after is that at l* + dl (a solved point there or beyond, else solved for)
    # (at the end of the step: the end's inertia; crossings beyond are the next step's)
    beyond = [e for e in state["solved"] + [hi] if e[0] >= l_star + dl]
    after = min(beyond, key=lambda e: e[0]) if beyond else hi
    if after[0] > l_star + dl:
        e = _at(problem, a, l_star + dl, prm)
        if e[3].negative != n_lo:
            after = e
    if isinstance(after[3], _Inertia):  # the next search starts from it: its factorisation
        after = _at(problem, a, after[0], prm)
    n_hi = after[3].negative
    # brentq's wrapper of f is a self-referencing closure: f, and the iterates' factorisations
    # it reaches, live until the cyclic GC runs, and each holds a PARDISO handle (pooled for
    # reuse with its memory: 18 handles, 4 GB at 62k dofs, after B1). Drop them now.
    state["solved"].clear()
    k = max(1, abs(n_hi - n_lo))
    X = fac.nulls(k, u.size)
    vecs = [X[:, j] / math.sqrt(problem.inner(X[:, j], X[:, j])) for j in range(k)]
    kind = "limit" if a.tangent[-1] * b.tangent[-1] < 0 else "bifurcation"
    ev = Event(
        kind=kind,
        p=float(p),
        u=u,
        negative_before=n_lo,
        negative_after=n_hi,
        null_vectors=vecs,
        old_tangent=a.tangent,
    )
    return ev, after


def continuation(
    problem: Problem, u0, p0, prm: Params | None = None, direction=1.0, t0=None, progress=None
):
    """Follow the branch through ``(u0, p0)`` (corrected first) in ``direction`` of ``p``."""
    prm = prm or Params()
    if t0 is not None:  # a converged point with a known direction (e.g. after switching):
        # re-correcting at fixed p could fall back onto another branch at the same p
        u, p = np.asarray(u0, float), float(p0)
        fac = problem.factorise(problem.jacobian(u, p))
        t = t0 / math.sqrt(_tdot(problem, t0, t0))
    else:
        out = correct(problem, np.asarray(u0, float), p0, np.append(np.zeros(len(u0)), 1.0), prm)
        if out is None:
            raise RuntimeError("no equilibrium at the starting point")
        u, p, _, fac, _ = out
        t, _ = tangent(problem, u, p, fac=fac)
        if t[-1] * direction < 0:
            t = -t
    pts = [Point(u=u, p=p, negative=fac.negative, tangent=t)]
    last_fac = fac
    events = []
    ds = prm.ds
    stop, stop_kind = "step budget", ""
    attempts = 0
    while len(pts) - 1 < prm.max_steps:
        attempts += 1
        if attempts > 3 * prm.max_steps:
            stop = "step budget (rejected steps)"
            break
        msg = problem.check(pts[-1].u, pts[-1].p)
        if msg:
            stop, stop_kind = (msg.message, msg.kind) if isinstance(msg, Stop) else (msg, "check")
            break
        res = _step(problem, pts[-1], ds, prm, last_fac)
        ratio = np.inf
        if res is not None:
            pred_u = pts[-1].u + ds * pts[-1].tangent[:-1]
            pred_p = pts[-1].p + ds * pts[-1].tangent[-1]
            ratio = _norm(problem, res[0].u - pred_u, res[0].p - pred_p) / ds
        if (
            res is None
            or ratio > prm.max_corrector_ratio
            or math.acos(min(1.0, max(-1.0, _tdot(problem, res[0].tangent, pts[-1].tangent))))
            > prm.max_angle
        ):
            ds *= 0.5
            if ds < prm.ds_min:
                stop = "step size underflow"
                break
            continue
        new, it, new_fac = res
        new_events = []
        if prm.detect and new.negative != pts[-1].negative:
            # a branch that ends at an event needs nothing beyond it pinpointed
            try:
                new_events = pinpoint_all(
                    problem, pts[-1], new, ds, prm, _ends(prm), (last_fac, new_fac)
                )
            except RuntimeError:  # a corrector inside the step failed: retry a shorter step
                ds *= 0.5
                if ds < prm.ds_min:
                    stop = "step size underflow (pinpointing)"
                    break
                continue
            for ev in new_events:
                ev.index = len(pts) - 1
            events.extend(new_events)
        pts.append(new)
        last_fac = new_fac
        if prm.stop_at_instability and any(e.destabilising for e in new_events):
            stop = "stability lost"
            break
        if prm.stop_at_bifurcation and any(_destabilising(e) for e in new_events):
            stop = "bifurcation point"
            break
        if progress is not None:
            progress(len(pts) - 1, new)
        if not (prm.p_min <= new.p <= prm.p_max):
            stop = PARAMETER_LIMIT
            break
        # predictor-error control: the corrector displacement grows like ds^2 (curvature),
        # so ds * sqrt(target/ratio) aims at |displacement| = target * ds; the Newton count
        # (inflated by chord iterations) only caps it
        f = min(2.0, max(0.5, math.sqrt(prm.corrector_ratio / max(ratio, 1e-12))))
        if it > prm.max_refactorisations:  # the chord iterations kept stalling: shorter steps
            f = min(f, 0.7)
        ds = min(prm.ds_max, ds * f)
    return Branch(points=pts, events=events, stop=stop, stop_kind=stop_kind)


def same_state(problem: Problem, u, v, tol=1e-6):
    """``"identical"``, ``"mirror"`` (``u`` is the problem's mirror image of ``v``) or ``None``."""
    scale = tol * max(1.0, float(np.linalg.norm(u)))
    if np.linalg.norm(u - v) < scale:
        return "identical"
    if problem.mirror is not None and np.linalg.norm(problem.mirror(u) - v) < scale:
        return "mirror"
    return None


def _rounding_part(problem: Problem, t) -> float:
    """The squared metric norm below which the u-part of a unit tangent ``t`` is rounding:
    ``1e-12 max(1, w_max |t_u|^2)``. A tangent that lives on dofs the metric weighs little
    or not at all (``w_max |t_u|^2 >> 1``) leaks a relative error of its solve (rounding,
    or a factorisation reused from a point 1e-7 away) into the weighted dofs in proportion
    to its Euclidean size."""
    w = problem.weights
    w_max = 1.0 if w is None else float(np.max(w))
    return 1e-12 * max(1.0, w_max * float(t[:-1] @ t[:-1]))


def switch(
    problem: Problem,
    ev: Event,
    prm: Params | None = None,
    eps=None,
    max_steps=50,
    progress=None,
    first_only=False,
    energy=None,
):
    """Branches emanating from a bifurcation event: a list of :class:`Branch` (one per
    distinct direction ``+-phi``), each continued for ``max_steps``.

    A direction whose first corrected point is the same state as a kept one, or its mirror
    image (``problem.mirror``), or - with ``energy(u, p)`` given - has the same growth and
    energy to 1e-9 (a symmetric copy, e.g. the half-period shift of a period-doubled
    pattern) is not traced again; ``Branch.stop`` of the kept one does not change, the
    duplicates are listed in ``switch.skipped`` (attribute of the returned list)."""
    prm = prm or Params()
    eps = eps or 10 * prm.ds
    cands = list(ev.null_vectors)
    told = ev.old_tangent
    if told is not None and problem.inner(told[:-1], told[:-1]) > _rounding_part(problem, told):
        # predictor orthogonal (arclength metric) to the old branch's tangent (unless its
        # u-part in the metric is rounding, e.g. a flat path whose growth displacement the
        # metric does not weigh)
        tu = told[:-1] / math.sqrt(problem.inner(told[:-1], told[:-1]))
        out = []
        for c in cands:
            d = c - problem.inner(c, tu) * tu
            # a candidate mostly along the old tangent's u-part keeps its direction: that
            # u-part is then rounding amplified along the null vector (a flat path whose
            # displacement the metric does not weigh, next to the singular point), not a
            # direction of the old branch
            out.append(c if problem.inner(d, d) < 0.25 * problem.inner(c, c) else d)
        cands = [c / math.sqrt(problem.inner(c, c)) for c in out]
    for j in range(1, len(cands)):  # orthonormal in the arclength metric
        for i in range(j):
            cands[j] = cands[j] - problem.inner(cands[j], cands[i]) * cands[i]
        cands[j] = cands[j] / math.sqrt(problem.inner(cands[j], cands[j]))
    if len(cands) >= 2:
        p1, p2 = cands[0], cands[1]
        cands += [(p1 + p2) / math.sqrt(2), (p1 - p2) / math.sqrt(2)]
    out = _Children()
    starts = []  # (u, p, E) of the kept branches' first points
    for phi in cands:
        for sgn in (1.0, -1.0):
            t = np.append(sgn * phi, 0.0)
            up = ev.u + sgn * eps * phi
            res = correct(problem, up, ev.p, t, prm, anchor=(up, ev.p))
            if res is None:
                continue
            u, p, _, fac, _ = res
            E = energy(u, p) if energy is not None else None
            why = None
            for u0, p0, E0 in starts:
                why = same_state(problem, u, u0)
                if why is None and E is not None:
                    if abs(p - p0) <= 1e-9 * max(1, abs(p)) and abs(E - E0) <= 1e-9 * max(
                        1, abs(E)
                    ):
                        why = "symmetric copy (same growth and energy)"
                if why:
                    break
            if why:
                out.skipped.append(why)
                continue
            starts.append((u, p, E))
            tt, _ = tangent(problem, u, p, fac=fac)
            if problem.inner(tt[:-1], u - ev.u) < 0:
                tt = -tt
            sub = Params(**{**prm.__dict__, "max_steps": max_steps})
            br = continuation(problem, u, p, sub, t0=tt, progress=progress)
            out.append(br)
            if first_only:
                return out
    return out


class _Children(list):
    """List of child branches, with the reasons duplicates were skipped."""

    def __init__(self):
        super().__init__()
        self.skipped = []
